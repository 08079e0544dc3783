// The Pade writers (locus/io/pade_io.hpp) against closed forms: [1/1] of exp(-0.5 s) is
// (1 - 0.25 s)/(1 + 0.25 s), pole -4, zero +4; [2/2] of exp(-s T) is
// (1 - sT/2 + (sT)^2/12)/(1 + sT/2 + (sT)^2/12); T = 0 is 1 with an unbounded band.
#include "locus/io/pade_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "locus/io/io.hpp"

namespace locus {
namespace {

TEST(PadeIo, FirstOrderJsonIsTheClosedForm) {
  const PadeApproximant p = Pade(0.5, 1);
  const nlohmann::json j = io::PadeToJson(p);
  EXPECT_EQ(j.at("delay_s").get<double>(), 0.5);
  EXPECT_EQ(j.at("order"), 1);
  EXPECT_EQ(j.at("num_order"), 1);
  // Descending powers of s: N(s) = -0.25 s + 1, D(s) = 0.25 s + 1 (exact in binary).
  EXPECT_EQ(j.at("num").get<std::vector<double>>(), (std::vector<double>{-0.25, 1.0}));
  EXPECT_EQ(j.at("den").get<std::vector<double>>(), (std::vector<double>{0.25, 1.0}));
  ASSERT_EQ(j.at("poles").size(), 1u);
  EXPECT_NEAR(j.at("poles")[0].at("re").get<double>(), -4.0, 4e-15);
  EXPECT_EQ(j.at("poles")[0].at("im").get<double>(), 0.0);
  ASSERT_EQ(j.at("zeros").size(), 1u);
  EXPECT_NEAR(j.at("zeros")[0].at("re").get<double>(), 4.0, 4e-15);
  EXPECT_EQ(j.at("phase_error_deg").get<double>(), 1.0);
  // arg R(j w) = -2 atan(w T/2): the band's edge x = w T solves x - 2 atan(x/2) = 1 deg.
  const double x = j.at("band_rad_s").get<double>() * 0.5;
  EXPECT_NEAR(x - 2.0 * std::atan(x / 2.0), std::numbers::pi / 180.0, 1e-9);
  EXPECT_EQ(j.size(), 9u);
}

TEST(PadeIo, SecondOrderCoefficientsDescend) {
  const nlohmann::json j = io::PadeToJson(Pade(0.5, 2));
  const auto num = j.at("num").get<std::vector<double>>();
  const auto den = j.at("den").get<std::vector<double>>();
  ASSERT_EQ(num.size(), 3u);
  ASSERT_EQ(den.size(), 3u);
  // T^2/12 = 1/48, T/2 = 1/4, 1.
  EXPECT_DOUBLE_EQ(num[0], 1.0 / 48.0);
  EXPECT_DOUBLE_EQ(num[1], -0.25);
  EXPECT_DOUBLE_EQ(num[2], 1.0);
  EXPECT_DOUBLE_EQ(den[0], 1.0 / 48.0);
  EXPECT_DOUBLE_EQ(den[1], 0.25);
  EXPECT_DOUBLE_EQ(den[2], 1.0);
  // Poles of s^2/48 + s/4 + 1: s = -6 +- j 2 sqrt(3).
  ASSERT_EQ(j.at("poles").size(), 2u);
  for (const auto& z : j.at("poles")) {
    EXPECT_NEAR(z.at("re").get<double>(), -6.0, 1e-13);
    EXPECT_NEAR(std::abs(z.at("im").get<double>()), 2.0 * std::sqrt(3.0), 1e-13);
  }
}

TEST(PadeIo, ZeroDelayHasAnUnboundedBand) {
  const nlohmann::json j = io::PadeToJson(Pade(0.0, 3));
  EXPECT_EQ(j.at("num").get<std::vector<double>>(), std::vector<double>{1.0});
  EXPECT_EQ(j.at("den").get<std::vector<double>>(), std::vector<double>{1.0});
  EXPECT_TRUE(j.at("poles").empty());
  EXPECT_TRUE(j.at("zeros").empty());
  EXPECT_TRUE(j.at("band_rad_s").is_null());
}

TEST(PadeIo, CsvListsDescendingCoefficientsThenRoots) {
  PadeApproximant p;
  p.delay_s = 0.5;
  p.num_order = 1;
  p.den_order = 1;
  p.num = Polynomial::FromDescending(std::vector<double>{-0.25, 1.0});
  p.den = Polynomial::FromDescending(std::vector<double>{0.25, 1.0});
  p.poles = {{-4.0, 0.0}};
  p.zeros = {{4.0, 0.0}};
  EXPECT_EQ(io::PadeCsv(p),
            "part,power_of_s,coefficient,re_rad_s,im_rad_s\n"
            "num,1,-0.25,,\n"
            "num,0,1,,\n"
            "den,1,0.25,,\n"
            "den,0,1,,\n"
            "pole,,,-4,0\n"
            "zero,,,4,0\n");
  // The computed approximant has the same coefficient rows.
  const std::string csv = io::PadeCsv(Pade(0.5, 1));
  EXPECT_EQ(csv.substr(0, csv.find("pole")),
            "part,power_of_s,coefficient,re_rad_s,im_rad_s\n"
            "num,1,-0.25,,\n"
            "num,0,1,,\n"
            "den,1,0.25,,\n"
            "den,0,1,,\n");
}

TEST(PadeIo, ShortestNumbersReadBack) {
  EXPECT_EQ(io::Shortest(0.025), "0.025");
  EXPECT_EQ(io::Shortest(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(io::Shortest(-4.0), "-4");
  EXPECT_EQ(io::Shortest(1e300), "1e+300");
  EXPECT_EQ(io::Shortest(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(std::stod(io::Shortest(0.1 + 0.2)), 0.1 + 0.2);
}

}  // namespace
}  // namespace locus
