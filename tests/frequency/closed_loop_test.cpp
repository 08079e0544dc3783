// Closed-loop frequency quantities (closed_loop.hpp) and disk margins (disk_margins.hpp) against
// closed forms derived below, 50-digit mpmath values of delay loops, and python-control's values.
//
// python-control reference (the snapshot in ../shared/peers/python-control, "dev"), recorded by
//   PYTHONPATH=../shared/peers/python-control /usr/bin/python3 -c '
//   import numpy as np, control as ct; s = ct.tf("s"); w = np.logspace(-3, 3, 200001)
//   for L in (2/(s*(s+1)), 6/(s+1)**3, 25/(s*(s+2)*(s+5))):
//     for skew in (0.0, 1.0, -1.0): print(ct.disk_margins(L, w, skew=skew))
//     print(ct.stability_margins(L)); print(ct.bandwidth(ct.feedback(L, 1)))'
// Its disk margins are minima over that grid (log spacing 6.9e-5 relative), hence the tolerances.
#include "locus/frequency/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/frequency/disk_margins.hpp"
#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::ExpectRel;
using testing::Tf;

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// L = 2/(s (s+1)), T = 2/(s^2 + s + 2) (wn = sqrt 2, zeta = 1/(2 sqrt 2)).
//  Mt = 1/(2 zeta sqrt(1 - zeta^2)) at wn sqrt(1 - 2 zeta^2) = sqrt(3/2).
//  |S|^2 = x (x + 1)/(x^2 - 3x + 4), x = w^2: stationary where x^2 - 2x - 1 = 0, x = 1 + sqrt 2.
//  Bandwidth: 4/((2 - x)^2 + x) = 10^(-3/10): x^2 - 3x + 4 - 4 10^(3/10) = 0.
//  Balanced disk: |S - 1/2|^2 = (x^2 + 5x + 4)/(4 (x^2 - 3x + 4)), largest at x = 2: 9/4, so
//  alpha = 2/3 at sqrt 2; gain margin [(2 - a)/(2 + a), (2 + a)/(2 - a)] = [1/2, 2],
//  phase margin 2 atan(1/3).
TEST(ClosedLoopFrequency, SecondOrderClosedForms) {
  const TransferFunction loop = Tf({2.0}, {1.0, 1.0, 0.0});
  ClosedLoopOptions o;
  o.closed_loop_stable = true;
  const ClosedLoopFrequencyReport r = ClosedLoopFrequency(loop, o);
  const double zeta = 1.0 / (2.0 * std::sqrt(2.0));
  ExpectRel(r.complementary.value, 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta)), 1e-14, "Mt");
  ExpectRel(r.complementary.omega_rad_s, std::sqrt(1.5), 1e-10, "w_Mt");
  EXPECT_EQ(r.complementary.where, "interior");
  EXPECT_TRUE(r.complementary.converged);
  const double x = 1.0 + std::sqrt(2.0);
  ExpectRel(r.sensitivity.value, std::sqrt(x * (x + 1.0) / (x * x - 3.0 * x + 4.0)), 1e-14, "Ms");
  ExpectRel(r.sensitivity.omega_rad_s, std::sqrt(x), 1e-10, "w_Ms");
  ExpectRel(r.stability_margin, 1.0 / r.sensitivity.value, 1e-15, "sm");
  EXPECT_EQ(r.stability_margin_omega_rad_s, r.sensitivity.omega_rad_s);
  const double xb = (3.0 + std::sqrt(9.0 - 16.0 + 16.0 * std::pow(10.0, 0.3))) / 2.0;
  ExpectRel(r.bandwidth_rad_s, std::sqrt(xb), 1e-12, "bandwidth");
  EXPECT_EQ(r.dc_gain_open_loop, kInf);
  EXPECT_EQ(r.dc_gain_closed_loop, 1.0);

  DiskMarginOptions d;
  d.closed_loop_stable = true;
  const DiskMarginReport dm = DiskMargins(loop, d);
  ExpectRel(dm.margin.alpha, 2.0 / 3.0, 1e-14, "alpha");
  ExpectRel(dm.omega_rad_s, std::sqrt(2.0), 1e-10, "w_alpha");
  ExpectRel(dm.margin.gain_lo, 0.5, 1e-14, "gm lo");
  ExpectRel(dm.margin.gain_hi, 2.0, 1e-14, "gm hi");
  ExpectRel(dm.margin.gain_hi_db, 20.0 * std::log10(2.0), 1e-13, "gm hi dB");
  ExpectRel(dm.margin.phase_deg, 2.0 * std::atan(1.0 / 3.0) * kDeg, 1e-13, "pm");
  EXPECT_FALSE(dm.curve.empty());
  EXPECT_EQ(dm.curve.size(), dm.curve_omega_rad_s.size());
}

// python-control's disk_margins (DM, DGM = min(1/lo, hi) in dB, DPM) and stability_margins (sm,
// wms) and bandwidth on three loops, skews 0, +1, -1 (see the file comment for the command).
struct PeerCase {
  std::vector<double> num, den;
  double sm, wms, bandwidth, dc_closed;
  double dm[3], dgm_db[3], dpm_deg[3], w[3];  // skew 0, +1, -1
};

TEST(DiskMargins, PythonControlValues) {
  const PeerCase cases[] = {
      {{2.0},
       {1.0, 1.0, 0.0},
       0.560096865716,
       1.55377397403,
       1.99905151874,
       1.0,
       {0.666666667, 0.5600968671, 0.6614378279},
       {6.020599916, 3.863031294, 4.409681887},
       {36.86989766, 32.52619079, 38.62483288},
       {1.4141973, 1.5538175, 1.2247572}},
      {{6.0},
       {1.0, 3.0, 3.0, 1.0},
       0.142857142857,
       1.58113883008,
       2.27657263619,
       0.857142857143,
       {0.1491232598, 0.142857154, 0.1547005521},
       {1.297676536, 1.159839024, 1.249387469},
       {8.5283525, 8.192088156, 8.872551278},
       {1.5758686, 1.5811024, 1.5697844}},
      {{25.0},
       {1.0, 7.0, 10.0, 0.0},
       0.397387634878,
       2.10425438499,
       2.92935846853,
       1.0,
       {0.4546734953, 0.3973876349, 0.4857360858},
       {4.019469596, 2.90633792, 3.438833434},
       {25.61550791, 22.92117485, 28.11175325},
       {2.024557, 2.1042629, 1.905022}},
  };
  const double skews[3] = {0.0, 1.0, -1.0};
  for (const PeerCase& c : cases) {
    const TransferFunction loop = Tf(c.num, c.den);
    SCOPED_TRACE(loop.ToString());
    ClosedLoopOptions o;
    o.closed_loop_stable = true;
    const ClosedLoopFrequencyReport r = ClosedLoopFrequency(loop, o);
    // python-control's sm and wms are refined by its own optimiser, to about 1e-9.
    ExpectRel(r.stability_margin, c.sm, 1e-10, "sm");
    ExpectRel(r.stability_margin_omega_rad_s, c.wms, 1e-6, "wms");
    ExpectRel(r.bandwidth_rad_s, c.bandwidth, 1e-10, "bandwidth");
    ExpectRel(r.dc_gain_closed_loop, c.dc_closed, 1e-11, "dcgain(T)");
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE("skew " + std::to_string(skews[k]));
      DiskMarginOptions d;
      d.skew = skews[k];
      d.closed_loop_stable = true;
      const DiskMarginReport dm = DiskMargins(loop, d);
      // A grid minimum is at most (w spacing)^2 curvature above the true minimum.
      EXPECT_LE(dm.margin.alpha, c.dm[k] * (1.0 + 1e-9));
      ExpectRel(dm.margin.alpha, c.dm[k], 2e-7, "alpha");
      ExpectRel(dm.omega_rad_s, c.w[k], 1e-4, "omega");
      const double dgm = 20.0 * std::log10(std::min(1.0 / dm.margin.gain_lo, dm.margin.gain_hi));
      EXPECT_NEAR(dgm, c.dgm_db[k], 2e-6);
      EXPECT_NEAR(dm.margin.phase_deg, c.dpm_deg[k], 2e-5);
    }
    // Skew 1 is the S-based disk: alpha = 1/Ms exactly; skew -1 the T-based: alpha = 1/Mt.
    DiskMarginOptions d1;
    d1.skew = 1.0;
    ExpectRel(DiskMargins(loop, d1).margin.alpha, 1.0 / r.sensitivity.value, 1e-14, "1/Ms");
    d1.skew = -1.0;
    ExpectRel(DiskMargins(loop, d1).margin.alpha, 1.0 / r.complementary.value, 1e-14, "1/Mt");
  }
}

// 2 e^(-0.1 s)/(s (s+1)) with the exact delay, against 50-digit mpmath: the peaks are roots of
// mpmath.diff(|F|^2) by mpmath.findroot started at the best of 4001 log-spaced points over
// [1e-3, 1e2], the bandwidth a root of |T| - 10^(-3/20) (script: F(w, c) = |1/(1 + L(jw)) + c|).
TEST(ClosedLoopFrequency, DelayLoopAgainstMpmath) {
  const TransferFunction loop = Tf({2.0}, {1.0, 1.0, 0.0}).WithDelay(0.1);
  ClosedLoopOptions o;
  o.closed_loop_stable = true;
  const ClosedLoopFrequencyReport r = ClosedLoopFrequency(loop, o);
  ExpectRel(r.sensitivity.value, 2.1961954850931979, 1e-14, "Ms");
  ExpectRel(r.sensitivity.omega_rad_s, 1.48921431249389, 1e-10, "w_Ms");
  ExpectRel(r.complementary.value, 1.8502355070561365, 1e-14, "Mt");
  ExpectRel(r.complementary.omega_rad_s, 1.2905995958370885, 1e-10, "w_Mt");
  ExpectRel(r.bandwidth_rad_s, 2.0613946492850462, 1e-12, "bandwidth");
  DiskMarginOptions d;
  d.closed_loop_stable = true;
  const DiskMarginReport dm = DiskMargins(loop, d);
  ExpectRel(dm.margin.alpha, 0.52342357728302929, 1e-14, "alpha");
  ExpectRel(dm.omega_rad_s, 1.4059807269399764, 1e-10, "w_alpha");
}

// L = k/(s + a), k, a > 0: |S|^2 = (w^2 + a^2)/(w^2 + (a + k)^2) rises to 1 as w -> inf, so Ms = 1
// "at infinity"; |T| = k/|s + a + k| is largest at DC, Mt = k/(a + k) = T(0); the bandwidth is
// (a + k) sqrt(10^(3/10) - 1). Skew -1 (T-based) alpha = (a + k)/k, a = 0 in the disk's formula
// (b = 0): gain margin [1 - alpha, 1 + alpha] clipped at 0.
TEST(ClosedLoopFrequency, FirstOrderLoopEnds) {
  const double k = 3.0, a = 1.0;
  const TransferFunction loop = Tf({k}, {1.0, a});
  const ClosedLoopFrequencyReport r = ClosedLoopFrequency(loop);
  EXPECT_EQ(r.sensitivity.where, "infinity");
  EXPECT_EQ(r.sensitivity.omega_rad_s, kInf);
  EXPECT_EQ(r.sensitivity.value, 1.0);
  EXPECT_EQ(r.complementary.where, "dc");
  EXPECT_EQ(r.complementary.omega_rad_s, 0.0);
  ExpectRel(r.complementary.value, k / (a + k), 1e-15, "Mt");
  ExpectRel(r.dc_gain_open_loop, k / a, 1e-15, "L(0)");
  ExpectRel(r.dc_gain_closed_loop, k / (a + k), 1e-15, "T(0)");
  ExpectRel(r.bandwidth_rad_s, (a + k) * std::sqrt(std::pow(10.0, 0.3) - 1.0), 1e-12, "bw");
  DiskMarginOptions d;
  d.skew = -1.0;
  const DiskMarginReport dm = DiskMargins(loop, d);
  ExpectRel(dm.margin.alpha, (a + k) / k, 1e-15, "alpha");
  EXPECT_EQ(dm.margin.gain_lo, 0.0);  // a alpha = 4/3 >= 1
  ExpectRel(dm.margin.gain_hi, 1.0 + (a + k) / k, 1e-15, "gm hi");
  bool undecided_note = false;
  for (const std::string& n : r.notes) undecided_note |= n.find("undecided") != std::string::npos;
  EXPECT_TRUE(undecided_note);
}

// The closed forms of DiskMarginFromAlpha: the balanced disk (lo = (2 - a)/(2 + a), hi = 1/lo,
// theta = 2 atan(alpha/2)); skew 1 (lo = 1/(1 + alpha), hi = 1/(1 - alpha), cos theta =
// 1 - alpha^2/2); alpha |skew| >= 2 covers the whole unit circle.
TEST(DiskMargins, FromAlphaClosedForms) {
  for (double alpha : {0.1, 0.5, 1.0, 1.9}) {
    const DiskMarginValues b = DiskMarginFromAlpha(alpha, 0.0);
    ExpectRel(b.gain_lo, (2.0 - alpha) / (2.0 + alpha), 1e-15, "lo");
    ExpectRel(b.gain_hi, (2.0 + alpha) / (2.0 - alpha), 1e-15, "hi");
    ExpectRel(b.phase_deg, 2.0 * std::atan(alpha / 2.0) * kDeg, 1e-13, "pm");
    ExpectRel(b.gain_lo_db, -b.gain_hi_db, 1e-14, "symmetric dB");
  }
  const DiskMarginValues s = DiskMarginFromAlpha(0.5, 1.0);
  ExpectRel(s.gain_lo, 1.0 / 1.5, 1e-15, "lo");
  ExpectRel(s.gain_hi, 2.0, 1e-15, "hi");
  ExpectRel(s.phase_deg, std::acos(1.0 - 0.125) * kDeg, 1e-13, "pm");
  EXPECT_EQ(DiskMarginFromAlpha(1.0, 1.0).gain_hi, kInf);
  EXPECT_EQ(DiskMarginFromAlpha(2.0, 1.0).phase_deg, 180.0);
  EXPECT_EQ(DiskMarginFromAlpha(2.5, 0.0).gain_lo, 0.0);
  EXPECT_EQ(DiskMarginFromAlpha(2.5, 0.0).gain_lo_db, -kInf);
  EXPECT_EQ(DiskMarginFromAlpha(0.0, 0.3).phase_deg, 0.0);
}

// An unstable closed loop: 10/(s (s+1) (s+2)) (Routh: unstable for K > 6). The disk margin is 0
// as MATLAB's diskmargin; Ms is still the axis peak, with the note.
TEST(DiskMargins, UnstableClosedLoop) {
  const TransferFunction loop = Tf({10.0}, {1.0, 3.0, 2.0, 0.0});
  DiskMarginOptions d;
  d.closed_loop_stable = false;
  const DiskMarginReport dm = DiskMargins(loop, d);
  EXPECT_EQ(dm.margin.alpha, 0.0);
  EXPECT_EQ(dm.margin.gain_lo, 1.0);
  EXPECT_EQ(dm.margin.gain_hi, 1.0);
  EXPECT_EQ(dm.margin.phase_deg, 0.0);
  EXPECT_TRUE(std::isnan(dm.omega_rad_s));
  ClosedLoopOptions o;
  o.closed_loop_stable = false;
  const ClosedLoopFrequencyReport r = ClosedLoopFrequency(loop, o);
  EXPECT_TRUE(std::isfinite(r.sensitivity.value));
  bool note = false;
  for (const std::string& n : r.notes) note |= n.find("not H-infinity norms") != std::string::npos;
  EXPECT_TRUE(note);
}

// The response-function path (no derivative: central differences) on the same loop as a
// TransferFunction wrapped in a ResponseFunction: the same peaks.
class WrappedLoop : public ResponseFunction {
 public:
  explicit WrappedLoop(TransferFunction l) : loop_(std::move(l)) {}
  std::vector<Complex> Evaluate(const std::vector<double>& w) const override {
    std::vector<Complex> out;
    for (double x : w) out.push_back(loop_.FrequencyResponse(x));
    return out;
  }
  FrequencyRange DefaultRange() const override { return DefaultFrequencyRange(loop_); }
  double MagnitudeBoundAbove(double) const override { return kInf; }
  double HighFrequencyGain() const override { return 0.0; }
  double Delay() const override { return loop_.Delay(); }
  PoleFacts OpenLoopPoles() const override { return {}; }
  std::string Description() const override { return "wrapped"; }

 private:
  TransferFunction loop_;
};

TEST(ClosedLoopFrequency, ResponseFunctionPath) {
  const TransferFunction loop = Tf({6.0}, {1.0, 3.0, 3.0, 1.0}).WithDelay(0.05);
  const ClosedLoopFrequencyReport exact = ClosedLoopFrequency(loop);
  const ClosedLoopFrequencyReport wrapped = ClosedLoopFrequency(WrappedLoop(loop));
  ExpectRel(wrapped.sensitivity.value, exact.sensitivity.value, 1e-12, "Ms");
  ExpectRel(wrapped.sensitivity.omega_rad_s, exact.sensitivity.omega_rad_s, 1e-8, "w_Ms");
  ExpectRel(wrapped.complementary.value, exact.complementary.value, 1e-12, "Mt");
  ExpectRel(wrapped.bandwidth_rad_s, exact.bandwidth_rad_s, 1e-12, "bw");
  ExpectRel(wrapped.dc_gain_closed_loop, 6.0 / 7.0, 1e-15, "T(0)");
}

TEST(ClosedLoopFrequency, BadOptions) {
  ClosedLoopOptions o;
  o.omega_min_rad_s = 2.0;
  o.omega_max_rad_s = 1.0;
  EXPECT_THROW(ClosedLoopFrequency(Tf({1.0}, {1.0, 1.0}), o), InputError);
  DiskMarginOptions d;
  d.skew = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DiskMargins(Tf({1.0}, {1.0, 1.0}), d), InputError);
}

// T and S as response functions: T + S = 1 at every frequency, with the delay inside.
TEST(ClosedLoopResponse, SumsToOneWithDelay) {
  const TransferFunction loop = Tf({2.0}, {1.0, 1.0, 0.0}).WithDelay(0.3);
  const auto t = ClosedLoopResponse(loop, ClosedLoopKind::kComplementary);
  const auto s = ClosedLoopResponse(loop, ClosedLoopKind::kSensitivity);
  const std::vector<double> w = {0.01, 0.7, 1.3, 5.0, 40.0};
  const std::vector<Complex> tv = t->Evaluate(w);
  const std::vector<Complex> sv = s->Evaluate(w);
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(std::abs(tv[i] + sv[i] - 1.0), 0.0, 1e-15);
    const Complex l =
        2.0 * std::exp(Complex(0.0, -0.3 * w[i])) / (Complex(0.0, w[i]) * Complex(1.0, w[i]));
    EXPECT_LE(std::abs(sv[i] - 1.0 / (1.0 + l)), 1e-14 * std::abs(sv[i]));
  }
}

}  // namespace
}  // namespace locus
