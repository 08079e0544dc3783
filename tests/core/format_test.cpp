// Format (lib/core/src/format.cpp) prints what printf's %.*g prints: its fixed-notation fast path
// (digits <= 15, decimal exponent -4 .. digits - 1) against snprintf on random values, short
// decimals, exact and near ties of the rounding digit, and the neighbours of powers of ten (where
// the rounded value gains a digit), for every precision 0 .. 17.
#include "locus/core/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace {

std::string Printf(double x, int digits) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

TEST(Format, MatchesPrintfG) {
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> exponent(-7.0, 17.0);
  long mismatches = 0;
  long checked = 0;
  auto check = [&](double x, int digits) {
    ++checked;
    const std::string got = locus::Format(x, digits);
    const std::string want = Printf(x, digits);
    if (got != want && ++mismatches <= 10) {
      ADD_FAILURE() << "x = " << Printf(x, 17) << ", digits " << digits << ": " << got
                    << " instead of " << want;
    }
  };
  for (int i = 0; i < 20000; ++i) {
    const int digits = static_cast<int>(rng() % 18);
    const double x = (rng() & 1 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng));
    check(x, digits);
    // A short decimal, and one half a unit of the last digit printed away from it.
    const double shift = std::pow(10.0, static_cast<int>(rng() % 12));
    const double y = static_cast<double>(rng() % 2000000) / shift;
    check(y, digits);
    check(y + 0.5 / std::pow(10.0, digits), digits);
    // Ties of the rounding digit (exact where the binary value is) and their neighbours.
    const double tie =
        (static_cast<double>(rng() % 100000) + 0.5) / std::pow(10.0, static_cast<int>(rng() % 8));
    check(tie, digits);
    check(std::nextafter(tie, 0.0), digits);
    check(std::nextafter(tie, INFINITY), digits);
    // Powers of ten, their neighbours, and values that round up to one.
    const double power = std::pow(10.0, static_cast<int>(rng() % 22) - 6);
    check(power, digits);
    check(std::nextafter(power, 0.0), digits);
    check(std::nextafter(power, INFINITY), digits);
    check(power * (1.0 - std::pow(10.0, -digits)), digits);
    check(power * (1.0 - 0.5 * std::pow(10.0, -digits)), digits);
  }
  for (const double x : {0.0, -0.0, 1.0, 0.5, 500.0, 1e-5, 9.99995e-5, 1e-4, 99999.5, 1e15,
                         123456789012345.0, 0.4300506402, 34.09770922, 69.11503838,
                         std::numeric_limits<double>::min(), std::numeric_limits<double>::max()}) {
    for (int digits = 0; digits <= 17; ++digits) check(x, digits);
  }
  EXPECT_EQ(mismatches, 0) << "of " << checked;
}

TEST(Format, SpecialValues) {
  EXPECT_EQ(locus::Format(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(locus::Format(INFINITY), "inf");
  EXPECT_EQ(locus::Format(-INFINITY), "-inf");
  EXPECT_EQ(locus::Format(1.0), "1");
  EXPECT_EQ(locus::Format(0.1), "0.1");
  EXPECT_EQ(locus::Format(1e-5), "1e-05");
  EXPECT_EQ(locus::Format(12345678901.0), "1.23456789e+10");
}

}  // namespace
