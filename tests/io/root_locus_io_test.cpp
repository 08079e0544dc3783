// The root-locus writers (locus/io/root_locus_io.hpp) on the locus of K/(s(s + 2)): poles 0 and -2,
// no zero, asymptotes at -1 and +-90 deg, the breakaway at s = -1 with K = 1 (K = -s(s + 2)),
// closed-loop poles -1 +- j at K = 2 (s^2 + 2 s + 2), no j omega crossing; and the CSV text of
// hand-made branches.
#include "locus/io/root_locus_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::Tf;

// L = 2/(s(s + 2)) at its nominal gain K = 2; G = L/2 is traced.
struct Fixture {
  ModelSource model;
  TransferFunction traced;
  RootLocusResult result;
};

Fixture DoubleIntegratorLike() {
  Fixture f;
  f.model.loop = Tf({2}, {1, 2, 0});
  f.model.kind = "expression";
  f.model.name = "2/(s*(s+2))";
  f.model.gain_name = "K";
  f.model.nominal_gain = 2.0;
  f.model.assumptions = {"a test assumption"};
  f.traced = f.model.loop.Scaled(0.5);
  RootLocusOptions o;
  o.at_gain = 2.0;
  f.result = RootLocus(f.traced, o);
  return f;
}

double Re(const nlohmann::json& z) {
  return z.at("re").get<double>();
}
double Im(const nlohmann::json& z) {
  return z.at("im").get<double>();
}

TEST(RootLocusIo, JsonHasTheClosedFormSpecialPoints) {
  const Fixture f = DoubleIntegratorLike();
  ASSERT_TRUE(f.result.diagnostics.traced) << f.result.diagnostics.why_not_traced;
  const nlohmann::json j = io::RootLocusToJson(f.result, f.model, f.traced);

  EXPECT_EQ(j.at("model"), "2/(s*(s+2))");
  EXPECT_EQ(j.at("gain_name"), "K");
  EXPECT_EQ(j.at("nominal_gain").get<double>(), 2.0);
  EXPECT_EQ(j.at("loop"), f.traced.ToString());
  EXPECT_EQ(j.at("delay_s").get<double>(), 0.0);
  EXPECT_TRUE(j.at("pade_order").is_null());
  EXPECT_EQ(j.at("negative"), false);
  EXPECT_FALSE(j.contains("exact_delay_jw_crossings"));
  EXPECT_FALSE(j.contains("at_point"));
  EXPECT_EQ(j.at("assumptions"), nlohmann::json::array({"a test assumption"}));

  // Open-loop poles 0 and -2 (in any order), no zeros.
  const nlohmann::json& poles = j.at("poles");
  ASSERT_EQ(poles.size(), 2u);
  const double p0 = Re(poles[0]), p1 = Re(poles[1]);
  EXPECT_NEAR(std::min(p0, p1), -2.0, 1e-14);
  EXPECT_NEAR(std::max(p0, p1), 0.0, 1e-14);
  EXPECT_EQ(Im(poles[0]), 0.0);
  EXPECT_EQ(Im(poles[1]), 0.0);
  EXPECT_TRUE(j.at("zeros").is_array());
  EXPECT_TRUE(j.at("zeros").empty());

  // Asymptotes: centroid (0 + -2)/2 = -1, angles +-90 deg.
  EXPECT_NEAR(j.at("asymptotes").at("centroid").get<double>(), -1.0, 1e-14);
  const auto angles = j.at("asymptotes").at("angles_deg").get<std::vector<double>>();
  ASSERT_EQ(angles.size(), 2u);
  EXPECT_NEAR(angles[0], -90.0, 1e-12);
  EXPECT_NEAR(angles[1], 90.0, 1e-12);

  // dK/ds = -(2 s + 2) = 0 at s = -1, K = -(-1)(1) = 1; two branches meet.
  ASSERT_EQ(j.at("breakaway").size(), 1u);
  const nlohmann::json& b = j.at("breakaway")[0];
  EXPECT_NEAR(Re(b.at("s")), -1.0, 1e-12);
  EXPECT_NEAR(Im(b.at("s")), 0.0, 1e-12);
  EXPECT_NEAR(b.at("gain").get<double>(), 1.0, 1e-12);
  EXPECT_EQ(b.at("multiplicity"), 2);

  // s^2 + 2 s + K has no root on the j omega axis for K > 0.
  EXPECT_TRUE(j.at("jw_crossings").is_array());
  EXPECT_TRUE(j.at("jw_crossings").empty());

  // At K = 2: s = -1 +- j.
  const nlohmann::json& at = j.at("at_gain");
  EXPECT_EQ(at.at("gain").get<double>(), 2.0);
  ASSERT_EQ(at.at("poles").size(), 2u);
  for (const auto& p : at.at("poles")) {
    EXPECT_NEAR(Re(p), -1.0, 1e-12);
    EXPECT_NEAR(std::abs(Im(p)), 1.0, 1e-12);
  }

  // Both branches end on the asymptotes.
  ASSERT_EQ(j.at("branch_ends").size(), 2u);
  for (const auto& e : j.at("branch_ends")) {
    EXPECT_EQ(e.at("kind"), "asymptote");
    EXPECT_NEAR(std::abs(e.at("angle_deg").get<double>()), 90.0, 1e-9);
    EXPECT_FALSE(e.contains("at"));
  }

  // Every point of each branch as {"gain", "re", "im"} on s^2 + 2 s + K = 0.
  const nlohmann::json& branches = j.at("branches");
  ASSERT_EQ(branches.size(), 2u);
  for (const auto& branch : branches) {
    ASSERT_FALSE(branch.empty());
    EXPECT_EQ(branch[0].at("gain").get<double>(), 0.0);
    for (const auto& p : branch) {
      const std::complex<double> s(p.at("re").get<double>(), p.at("im").get<double>());
      const double k = p.at("gain").get<double>();
      EXPECT_LE(std::abs(s * (s + 2.0) + k), 1e-9 * (1.0 + std::abs(s) * std::abs(s) + k));
    }
  }
  EXPECT_EQ(j.at("gain_marks").size(), 2u);

  const nlohmann::json& range = j.at("gain_range");
  EXPECT_EQ(range.at("min").get<double>(), 0.0);
  EXPECT_EQ(range.at("automatic"), true);
  EXPECT_GT(range.at("max").get<double>(), 1.0);

  const nlohmann::json& d = j.at("diagnostics");
  EXPECT_EQ(d.at("traced"), true);
  EXPECT_EQ(d.at("complete"), true);
  EXPECT_EQ(d.at("points").get<int>(), f.result.diagnostics.points);
  for (const char* key :
       {"why_not_traced", "why_incomplete", "work", "collinear_dropped", "steps_accepted",
        "steps_rejected", "checkpoints", "certified", "resolves", "jumps_detected",
        "jumps_repaired", "discontinuities", "max_match_distance", "max_residual",
        "rounding_limited", "cancelled", "notes"})
    EXPECT_TRUE(d.contains(key)) << key;
}

TEST(RootLocusIo, JsonCarriesTheCommandLineFacts) {
  const Fixture f = DoubleIntegratorLike();
  const std::vector<JwCrossing> exact = {{1.5, 2.25},
                                         {3.0, std::numeric_limits<double>::infinity()}};
  GainAtPoint point;
  point.s = {-1.0, 1.0};
  point.gain = 2.0;
  point.gain_imag = -0.0;
  point.on_locus = true;
  const nlohmann::json j = io::RootLocusToJson(f.result, f.model, f.traced, 3, exact, point);
  EXPECT_EQ(j.at("pade_order"), 3);
  ASSERT_EQ(j.at("exact_delay_jw_crossings").size(), 2u);
  EXPECT_EQ(j.at("exact_delay_jw_crossings")[0].at("omega_rad_s").get<double>(), 1.5);
  EXPECT_EQ(j.at("exact_delay_jw_crossings")[0].at("gain").get<double>(), 2.25);
  EXPECT_TRUE(j.at("exact_delay_jw_crossings")[1].at("gain").is_null());  // not finite
  const nlohmann::json& at = j.at("at_point");
  EXPECT_EQ(Re(at.at("s")), -1.0);
  EXPECT_EQ(Im(at.at("s")), 1.0);
  EXPECT_EQ(at.at("gain").get<double>(), 2.0);
  EXPECT_EQ(at.at("on_locus"), true);
  // -0 + 0 = +0: the sign of a zero imaginary part is not printed.
  EXPECT_EQ(at.at("gain_imag").dump(), "0.0");
}

TEST(RootLocusIo, CrossingsAndPointsJson) {
  EXPECT_EQ(io::JwCrossingsToJson({{2.0, 0.5}}).dump(), R"([{"gain":0.5,"omega_rad_s":2.0}])");
  EXPECT_EQ(io::LocusPointsToJson({{{0.0, {-2.0, 0.0}}, {1.0, {-1.0, 0.0}}}, {}}).dump(),
            R"([[{"gain":0.0,"im":0.0,"re":-2.0},{"gain":1.0,"im":0.0,"re":-1.0}],[]])");
}

TEST(RootLocusIo, CsvIsOneRowPerPointWithRoundTripNumbers) {
  RootLocusResult r;
  r.branches = {{{0.0, {0.0, 0.0}}, {0.75, {-0.5, 0.0}}, {1.0, {-1.0, 0.0}}},
                {{0.0, {-2.0, 0.0}}, {2.0, {-1.0, -1.0}}, {0.1, {-1.0, 1.0 / 3.0}}}};
  EXPECT_EQ(io::RootLocusCsv(r),
            "branch,gain,re,im\n"
            "0,0,0,0\n"
            "0,0.75,-0.5,0\n"
            "0,1,-1,0\n"
            "1,0,-2,0\n"
            "1,2,-1,-1\n"
            "1,0.10000000000000001,-1,0.33333333333333331\n");
  EXPECT_EQ(io::RootLocusCsv(RootLocusResult{}), "branch,gain,re,im\n");
}

// The CSV of the traced locus reads back into points on s^2 + 2 s + K = 0, branch by branch.
TEST(RootLocusIo, CsvOfTheTracedLocusIsOnTheLocus) {
  const Fixture f = DoubleIntegratorLike();
  std::istringstream in(io::RootLocusCsv(f.result));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "branch,gain,re,im");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::size_t branch = 0;
    double k = 0.0, re = 0.0, im = 0.0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%zu,%lf,%lf,%lf", &branch, &k, &re, &im), 4) << line;
    ASSERT_LT(branch, 2u);
    const std::complex<double> s(re, im);
    EXPECT_LE(std::abs(s * (s + 2.0) + k), 1e-9 * (1.0 + std::norm(s) + k)) << line;
    ++rows;
  }
  EXPECT_EQ(rows, f.result.branches[0].size() + f.result.branches[1].size());
}

}  // namespace
}  // namespace locus
