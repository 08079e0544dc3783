// The frequency-response inner loops' elementary functions (lib/core/src/vector_math): the four-
// and two-at-a-time logarithm and arctangent against std::log and std::atan (glibc documents at
// most 4 ulp for its vector variants), and the phase reduction against a long-double reference.
#include "locus/core/detail/vector_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace {

// |a - b| in units of the spacing of doubles at b.
double Ulps(double a, double b) {
  if (a == b) return 0.0;
  const double spacing = std::nextafter(std::abs(b), INFINITY) - std::abs(b);
  return std::abs(a - b) / spacing;
}

std::vector<double> Samples() {
  std::vector<double> x;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> e(-300.0, 300.0);
  for (int i = 0; i < 4001; ++i) x.push_back(std::pow(10.0, e(rng)));  // odd count: a tail
  for (double v : {1.0, 2.0, 0.5, 1.0 + 1e-15, 1.0 - 1e-16, 1e-310, 1.7e308}) x.push_back(v);
  return x;
}

TEST(VectorMath, LogWithinFourUlpOfStdLog) {
  const std::vector<double> x = Samples();
  std::vector<double> y = x;
  locus::detail::LogInPlace(y);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double want = std::log(x[i]);
    // Near x = 1 the logarithm is small: an absolute error of 4 ulp of 1 is what is promised.
    worst = std::max(worst, std::min(Ulps(y[i], want), Ulps(1.0 + (y[i] - want), 1.0)));
  }
  EXPECT_LE(worst, 4.0) << (locus::detail::VectorMathFromLibmvec() ? "libmvec" : "libm")
                        << ", width " << locus::detail::VectorMathWidth();
  std::vector<double> special = {0.0, INFINITY, -1.0, NAN, 1.0};
  locus::detail::LogInPlace(special);
  EXPECT_EQ(special[0], -INFINITY);
  EXPECT_EQ(special[1], INFINITY);
  EXPECT_TRUE(std::isnan(special[2]));
  EXPECT_TRUE(std::isnan(special[3]));
  EXPECT_EQ(special[4], 0.0);
}

TEST(VectorMath, AtanWithinFourUlpOfStdAtan) {
  std::vector<double> x = Samples();
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) x.push_back(-x[i]);
  std::vector<double> y = x;
  locus::detail::AtanInPlace(y);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, Ulps(y[i], std::atan(x[i])));
  EXPECT_LE(worst, 4.0);
  std::vector<double> special = {INFINITY, -INFINITY, 0.0};
  locus::detail::AtanInPlace(special);
  EXPECT_EQ(special[0], 0.5 * std::numbers::pi);
  EXPECT_EQ(special[1], -0.5 * std::numbers::pi);
  EXPECT_EQ(special[2], 0.0);
}

// Every length from 1 to 11: the four-at-a-time, two-at-a-time and one-at-a-time parts of a
// span (in that order) each give the same function, at every position.
TEST(VectorMath, EveryLengthAndPositionAgrees) {
  const int width = locus::detail::VectorMathWidth();
  EXPECT_TRUE(width == 1 || width == 2 || width == 4);
  EXPECT_EQ(width > 1, locus::detail::VectorMathFromLibmvec());
  const std::vector<double> all = Samples();
  for (std::size_t n = 1; n <= 11; ++n) {
    std::vector<double> x(all.begin() + 7 * n, all.begin() + 8 * n);
    std::vector<double> lg = x;
    std::vector<double> at = x;
    locus::detail::LogInPlace(lg);
    locus::detail::AtanInPlace(at);
    for (std::size_t i = 0; i < n; ++i) {
      const double want = std::log(x[i]);
      EXPECT_LE(std::min(Ulps(lg[i], want), Ulps(1.0 + (lg[i] - want), 1.0)), 4.0)
          << "log, length " << n << ", position " << i;
      EXPECT_LE(Ulps(at[i], std::atan(x[i])), 4.0) << "atan, length " << n << ", position " << i;
    }
  }
}

TEST(VectorMath, Remainder2PiReducesByTheTrue2Pi) {
  // Reference in long double (64-bit mantissa) with 2 pi in two parts (mpmath: 2 pi = hi + lo,
  // hi the long double nearest). std::remainder(x, 2 pi) reduces by the double nearest 2 pi,
  // 2.4e-16 short of it: n turns off by n times that.
  const long double two_pi = 6.283185307179586477025617918812372408865L;
  const long double two_pi_lo = -1.003311522533666404711465e-19L;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2e5, 2e5);
  double worst = 0.0;  // absolute, in units of eps: the result is a phase in [-pi, pi]
  double widest = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = i < 50000 ? u(rng) : u(rng) * 1e-4;
    const long double n = std::nearbyint(static_cast<long double>(x) / two_pi);
    const long double want = std::fma(-n, two_pi, static_cast<long double>(x)) - n * two_pi_lo;
    const double got = locus::detail::Remainder2Pi(x);
    worst = std::max(worst, static_cast<double>(std::fabs(static_cast<long double>(got) - want)) /
                                std::numeric_limits<double>::epsilon());
    widest = std::max(widest, std::abs(got));
  }
  EXPECT_LE(worst, 4.0);
  EXPECT_LE(widest, std::numbers::pi + 4.0 * std::numeric_limits<double>::epsilon());
  // Beyond 1e6 and for non-finite x, std::remainder itself.
  EXPECT_EQ(locus::detail::Remainder2Pi(0.0), 0.0);
  EXPECT_EQ(locus::detail::Remainder2Pi(3e7), std::remainder(3e7, 2.0 * std::numbers::pi));
  EXPECT_TRUE(std::isnan(locus::detail::Remainder2Pi(INFINITY)));
}

}  // namespace
