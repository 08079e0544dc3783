// Margins against recorded independent references in tests/data:
//  * margin_references.json, from tests/data/make_margin_references.py (mpmath, 60 digits, the
//    factored forms): the order-32 loop with modes from 10 to 1e4 rad/s and the Hess (1983)
//    Table 1 row 6 outer loop with the K/s vehicle (paper NOTES.md);
//  * octave_margins.txt, from tests/data/make_octave_margins.m (Octave control package
//    `margin`), for loops whose closed forms are checked here too.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "locus/frequency/margins.hpp"
#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::ExpectRel;
using testing::Tf;

nlohmann::json References() {
  std::ifstream in(std::string(LOCUS_TEST_DATA_DIR) + "/margin_references.json");
  EXPECT_TRUE(in.good());
  return nlohmann::json::parse(in);
}

void ExpectMatches(const MarginReport& r, const nlohmann::json& ref, double lo, double hi) {
  std::vector<const GainCrossover*> gains;
  for (const auto& g : r.gain_crossovers) {
    if (g.omega_rad_s >= lo && g.omega_rad_s <= hi) gains.push_back(&g);
  }
  ASSERT_EQ(gains.size(), ref["gain_crossovers"].size());
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const auto& e = ref["gain_crossovers"][i];
    ExpectRel(gains[i]->omega_rad_s, e["omega_rad_s"], 1e-11, "w_gc");
    EXPECT_NEAR(gains[i]->phase_margin_deg, e["phase_margin_deg"].get<double>(), 1e-8);
    ExpectRel(gains[i]->delay_margin_s, e["delay_margin_s"], 1e-9, "DM");
  }
  std::vector<const PhaseCrossover*> phases;
  for (const auto& p : r.phase_crossovers) {
    if (p.omega_rad_s >= lo && p.omega_rad_s <= hi) phases.push_back(&p);
  }
  ASSERT_EQ(phases.size(), ref["phase_crossovers"].size());
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const auto& e = ref["phase_crossovers"][i];
    ExpectRel(phases[i]->omega_rad_s, e["omega_rad_s"], 1e-11, "w_pc");
    ExpectRel(phases[i]->gain_margin, e["gain_margin"], 1e-9, "GM");
    EXPECT_NEAR(phases[i]->phase_deg, e["phase_deg"].get<double>(), 1e-9);
  }
}

// 3 prod_{i} w_i^2/(s^2 + 0.1 w_i s + w_i^2), 16 modes from 10 to 1e4 rad/s (order 32): the
// loop python-control's margin() fails on. Every crossover matches the mpmath reference, and
// both verdicts find the reference's 2 closed-loop RHP poles.
TEST(MarginsReference, Order32ModesOverSixDecades) {
  const nlohmann::json ref = References()["modes32"];
  Polynomial den = Polynomial::Constant(1.0);
  double num = 3.0;
  for (int i = 0; i < 16; ++i) {
    const double w = 10.0 * std::pow(1000.0, i / 15.0);
    den *= Polynomial::FromAscending({w * w, 0.1 * w, 1.0});
    num *= w * w;
  }
  const TransferFunction loop(Polynomial::Constant(num), den);
  ASSERT_EQ(loop.Den().Degree(), 32);
  const MarginReport r = Margins(loop);
  ExpectMatches(r, ref, ref["scan_rad_s"][0], ref["scan_rad_s"][1]);
  ASSERT_TRUE(r.nyquist.stable.has_value());
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, ref["closed_loop"]["rhp_poles"].get<int>());
  EXPECT_EQ(r.closed_loop_poles.rhp, ref["closed_loop"]["rhp_poles"].get<int>());
  EXPECT_FALSE(*r.closed_loop_stable);
}

// Hess 1983 Table 1 row 6 (displacement control, k = 1) with the plain K/s vehicle, K = 1:
//   L = 0.77 e^(-0.5 s) 100 (s + 5) / (s ((s^2 + 14.14 s + 100)(s + 5) + 1000 s)).
// The phase crossover (where the outer-loop root locus in K crosses the j omega axis) is
// independent of K; NOTES.md says "near 1.13 rad/s" with the K/s idealisation.
TEST(MarginsReference, HessRow6OuterLoop) {
  const nlohmann::json ref = References()["hess_row6"];
  const Polynomial s = Polynomial::S();
  const Polynomial ypn_den = Polynomial::FromAscending({100.0, 2.0 * 0.707 * 10.0, 1.0});
  const Polynomial inner = ypn_den * Polynomial::FromAscending({5.0, 1.0}) + 1000.0 * s;
  const TransferFunction loop(0.77 * 100.0 * Polynomial::FromAscending({5.0, 1.0}), s * inner, 0.5);
  const MarginReport r = Margins(loop);
  ExpectMatches(r, ref, ref["scan_rad_s"][0], ref["scan_rad_s"][1]);
  ASSERT_FALSE(r.phase_crossovers.empty());
  EXPECT_NEAR(r.phase_crossovers[0].omega_rad_s, 1.13, 0.01);
  EXPECT_TRUE(*r.closed_loop_stable);  // GM = 4.05 > 1 and PM = 31.4 deg at nominal K
}

struct OctaveRow {
  double gm;
  double pm;
  double wg;
  double wp;
};

std::map<std::string, OctaveRow> OctaveRows() {
  std::ifstream in(std::string(LOCUS_TEST_DATA_DIR) + "/octave_margins.txt");
  EXPECT_TRUE(in.good());
  std::map<std::string, OctaveRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream ls(line);
    std::string name;
    std::string f[4];
    ls >> name >> f[0] >> f[1] >> f[2] >> f[3];
    auto num = [](const std::string& t) {
      if (t == "Inf") return std::numeric_limits<double>::infinity();
      if (t == "NaN") return std::numeric_limits<double>::quiet_NaN();
      return std::stod(t);
    };
    rows[name] = {num(f[0]), num(f[1]), num(f[2]), num(f[3])};
  }
  return rows;
}

// Octave's margin on loops with closed forms: the recorded values agree with the closed form
// (checked here first), and locus agrees with both.
TEST(MarginsReference, OctaveControlPackage) {
  const auto rows = OctaveRows();
  constexpr double kDeg = 180.0 / std::numbers::pi;
  {
    const OctaveRow o = rows.at("third_k2");
    ExpectRel(o.gm, 3.0, 1e-14, "octave GM");
    ExpectRel(o.wg, std::sqrt(2.0), 1e-14, "octave wg");
    const MarginReport r = Margins(Tf({2.0}, {1, 3, 2, 0}));
    ExpectRel(r.gain_margin, o.gm, 1e-12, "GM");
    ExpectRel(r.gain_margin_omega_rad_s, o.wg, 1e-12, "wg");
    EXPECT_NEAR(r.phase_margin_deg, o.pm, 1e-10);
    ExpectRel(r.phase_margin_omega_rad_s, o.wp, 1e-12, "wp");
  }
  {
    // Octave reports the phase margin -13.0 deg as 347.0 deg (wrapped to [0, 360)); the same
    // angle modulo 360.
    const OctaveRow o = rows.at("third_k10");
    ExpectRel(o.gm, 0.6, 1e-14, "octave GM");
    const MarginReport r = Margins(Tf({10.0}, {1, 3, 2, 0}));
    ExpectRel(r.gain_margin, o.gm, 1e-12, "GM");
    EXPECT_NEAR(r.phase_margin_deg + 360.0, o.pm, 1e-10);
    EXPECT_LT(r.phase_margin_deg, 0.0);
    ExpectRel(r.phase_margin_omega_rad_s, o.wp, 1e-12, "wp");
  }
  {
    const OctaveRow o = rows.at("nmp_k05");
    EXPECT_NEAR(o.pm, 90.0 - 2.0 * kDeg * std::atan(0.5), 1e-12);
    const MarginReport r = Margins(Tf({-0.5, 0.5}, {1, 1, 0}));
    ExpectRel(r.gain_margin, o.gm, 1e-12, "GM");
    ExpectRel(r.gain_margin_omega_rad_s, o.wg, 1e-12, "wg");
    EXPECT_NEAR(r.phase_margin_deg, o.pm, 1e-10);
    ExpectRel(r.phase_margin_omega_rad_s, o.wp, 1e-12, "wp");
  }
  {
    const OctaveRow o = rows.at("res_k01");
    ExpectRel(o.gm, 2.0, 1e-14, "octave GM");
    const MarginReport r = Margins(Tf({0.1}, {1, 2e-3, 100, 0}));
    ExpectRel(r.gain_margin, o.gm, 1e-12, "GM");
    ExpectRel(r.gain_margin_omega_rad_s, o.wg, 1e-12, "wg");
    EXPECT_NEAR(r.phase_margin_deg, o.pm, 1e-9);
  }
  {
    const OctaveRow o = rows.at("lead_dint");
    EXPECT_TRUE(std::isinf(o.gm));
    const MarginReport r = Margins(Tf({5.0, 5.0}, {1, 10, 0, 0}));
    EXPECT_TRUE(std::isinf(r.gain_margin));
    EXPECT_NEAR(r.phase_margin_deg, o.pm, 1e-10);
    ExpectRel(r.phase_margin_omega_rad_s, o.wp, 1e-12, "wp");
  }
}

}  // namespace
}  // namespace locus
