// The structural pilot model (locus/pilot/structural_model.hpp): elements and loops against the
// paper's equations written out by hand, the Fig. 11 inner loop against an independent cubic
// solve, the Table 2 behaviour of Y_p against asymptotes derived from the model equations, the
// Pade forms of the outer loop against high-precision Pade errors, and input validation.
#include "locus/pilot/structural_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/pilot/scenarios.hpp"

namespace locus::pilot {
namespace {

using C = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// --- Independent evaluation of the model from its equations (NOTES.md), no library code ----

struct Params {
  int k;
  double K_e, K_edot, K2, P1, T1, T2, K1, tau0, tau1, zeta_n, omega_n;
};
// Table 1 typed again from the paper's table (NOTES.md), independently of the library's copy.
constexpr Params kRow1{0, 11.1, 2.13, 2.0, 0.05, 5.0, 5.0, 1.0, 0.14, 0.2, 0.707, 10.0};
constexpr Params kRow2{1, 22.2, 3.42, 2.0, 0.05, 5.0, 0.0, 1.0, 0.14, 0.2, 0.707, 10.0};
constexpr Params kRow3{2, 26.2, 10.50, 10.0, 0.20, 2.5, 2.5, 1.0, 0.14, 0.2, 0.707, 10.0};
constexpr Params kRow4{0, 0.0, 87.50, 50.0, 1.00, 2.0, 0.5, 1.0, 0.20, 0.0, 0.707, 10.0};
constexpr Params kRow6{1, 0.77, 0.0, 10.0, 0.00, 0.2, 0.0, 1.0, 0.50, 0.0, 0.707, 10.0};

C DirectYpn(const Params& p, C s) {
  return p.omega_n * p.omega_n / (s * s + 2.0 * p.zeta_n * p.omega_n * s + p.omega_n * p.omega_n);
}
C DirectYfYm(const Params& p, C s) {
  const C yf = p.K1 * s / (s + 1.0 / p.T1);
  const C ym = p.k == 0 ? p.K2 * (s + 1.0 / p.T2) : p.k == 1 ? C(p.K2) : p.K2 / (s + 1.0 / p.T2);
  return yf * ym;
}
C DirectYp(const Params& p, C s) {
  const C yv = (1.0 - p.P1) * p.K_e + p.P1 * p.K_edot * s * std::exp(-p.tau1 * s);
  const C ypn = DirectYpn(p, s);
  return yv * std::exp(-p.tau0 * s) * ypn / (1.0 + ypn * DirectYfYm(p, s));
}
C DirectAp1(C s) {
  const auto quad = [s](double zeta, double w) { return s * s + 2.0 * zeta * w * s + w * w; };
  const C delta = (s + 0.25) * (s + 0.36) * (s + 0.67) * (s + 8.32) * quad(0.5, 0.33);
  const C n = 0.167 * (s + 0.475) * (s + 1.75) * (s + 8.3) * quad(0.99, 0.163);
  return n / (s * delta);
}

double RelErr(C got, C want) {
  return std::abs(got - want) / std::abs(want);
}

// Real root of a monic cubic s^3 + a s^2 + b s + c in [lo, hi] by bisection (sign change
// required), to the last bit.
double BisectCubic(double a, double b, double c, double lo, double hi) {
  const auto f = [&](double s) { return ((s + a) * s + b) * s + c; };
  EXPECT_LT(f(lo) * f(hi), 0.0);
  for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (f(mid) < 0.0) == (f(lo) < 0.0) ? lo = mid : hi = mid;
  }
  return 0.5 * (lo + hi);
}

void ExpectMonicCoefficients(const Polynomial& p, const std::vector<double>& descending,
                             double tol) {
  ASSERT_EQ(p.Degree() + 1, static_cast<int>(descending.size())) << p.ToString();
  const auto got = p.Descending();
  for (std::size_t i = 0; i < descending.size(); ++i) {
    EXPECT_NEAR(got[i] / got[0], descending[i], tol * std::max(1.0, std::abs(descending[i])))
        << "power " << descending.size() - 1 - i << " of " << p.ToString();
  }
}

std::vector<C> SortedRoots(const Polynomial& p) {
  std::vector<C> r = p.Roots().All();
  std::sort(r.begin(), r.end(), [](C a, C b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return r;
}

// --- Elements -------------------------------------------------------------------------------

TEST(PilotElements, MatchTheEquationsForEachK) {
  for (int row : {1, 2, 3}) {
    const StructuralModel m = HessTable1Model(row);
    const Params& p = row == 1 ? kRow1 : row == 2 ? kRow2 : kRow3;
    for (C s : {C(0.0, 0.3), C(0.0, 2.0), C(-1.0, 4.0), C(0.5, -7.0)}) {
      EXPECT_LT(RelErr(m.Neuromuscular().Evaluate(s), DirectYpn(p, s)), 1e-14);
      EXPECT_LT(RelErr(m.ProprioceptiveFeedback().Evaluate(s), DirectYfYm(p, s)), 1e-14);
      EXPECT_LT(RelErr(m.PilotDescribingFunction().Evaluate(s), DirectYp(p, s)), 1e-13)
          << "row " << row << " s = " << s;
    }
  }
}

TEST(PilotElements, KZeroInternalModelIsImproperButTheInnerLoopIsProper) {
  // k = 0: Ym = K2 (s + 1/T2), Yf Ym = K1 K2 s (s + 1/T2)/(s + 1/T1) (Eq. 4 with the factor s).
  const StructuralModel m = HessTable1Model(1);
  EXPECT_FALSE(m.InternalModel().IsProper());
  EXPECT_EQ(m.InternalModel().RelativeDegree(), -1);
  EXPECT_EQ(m.ProprioceptiveFeedback().Num().LowestPower(), 1);  // the factor s
  EXPECT_TRUE(m.InnerClosedLoop().IsProper());
  // Row 1 has T1 = T2, so Yf Ym = K1 K2 s = 2 s exactly in value:
  EXPECT_LT(RelErr(m.ProprioceptiveFeedback().Evaluate(C(0.0, 3.0)), C(0.0, 6.0)), 1e-15);
}

TEST(PilotElements, VisualPathOmitsUnusedTerms) {
  StructuralModel m = HessTable1Model(6);  // P1 = 0: Y_v = K_e, K_edot and tau1 unused
  ASSERT_EQ(m.VisualPath().TermCount(), 1u);
  EXPECT_EQ(m.VisualPath().Delays()[0], 0.0);
  EXPECT_DOUBLE_EQ(m.VisualPath().Evaluate(C(0.0, 1.0)).real(), 0.77);
  m = HessTable1Model(5);  // P1 = 1: Y_v = K_edot s exp(-0.2 s)
  ASSERT_EQ(m.VisualPath().TermCount(), 1u);
  EXPECT_EQ(m.VisualPath().Delays()[0], 0.2);
  m = HessTable1Model(1);  // two terms, delays 0 and 0.2
  ASSERT_EQ(m.VisualPath().TermCount(), 2u);
  const C s(0.0, 1.3);
  EXPECT_LT(RelErr(m.VisualPath().Evaluate(s), 0.95 * 11.1 + 0.05 * 2.13 * s * std::exp(-0.2 * s)),
            1e-15);
}

// --- Fig. 11: the inner loop of row 6 -------------------------------------------------------

TEST(PilotInnerLoop, Row6ClosedLoopByHand) {
  // omega_n = 10, zeta_n = 0.707: Ypn = 100/(s^2 + 14.14 s + 100). T1 = 0.2, K1 = 1, k = 1,
  // K2 = 10: Yf Ym = 10 s/(s + 5). Ypn/(1 + Ypn Yf Ym) = 100 (s + 5) / D with
  //   D = (s^2 + 14.14 s + 100)(s + 5) + 1000 s
  //     = s^3 + (14.14 + 5) s^2 + (100 + 70.7 + 1000) s + 500 = s^3 + 19.14 s^2 + 1170.7 s + 500.
  const TransferFunction cl = HessTable1Model(6).InnerClosedLoop();
  ExpectMonicCoefficients(cl.Den(), {1.0, 19.14, 1170.7, 500.0}, 1e-14);
  const auto num = cl.Num().Descending();
  const double lead = cl.Den().Leading();
  ASSERT_EQ(num.size(), 2u);
  EXPECT_NEAR(num[0] / lead, 100.0, 1e-12);
  EXPECT_NEAR(num[1] / lead, 500.0, 1e-11);
}

TEST(PilotInnerLoop, Row6RealRootAtK2TenByBisection) {
  // The real root of s^3 + 19.14 s^2 + 1170.7 s + 500 (p(-1) < 0 < p(0)), by bisection. The
  // paper says "near -0.4"; NOTES.md quotes -0.430.
  const double r = BisectCubic(19.14, 1170.7, 500.0, -1.0, 0.0);
  EXPECT_NEAR(r, -0.430, 5e-4);
  EXPECT_NEAR(r, -0.4, 0.05);  // the paper's reading of Fig. 11
  // The other two: deflate, s^3 + a s^2 + b s + c = (s - r)(s^2 + (a + r) s - c/r).
  const double p1 = 19.14 + r;
  const double p0 = -500.0 / r;
  const C pair(-p1 / 2.0, std::sqrt(p0 - p1 * p1 / 4.0));

  const StructuralModel m = HessTable1Model(6);
  const auto roots = SortedRoots(m.InnerCharacteristicPolynomial(10.0));
  ASSERT_EQ(roots.size(), 3u);
  EXPECT_NEAR(roots[2].real(), r, 1e-13);
  EXPECT_EQ(roots[2].imag(), 0.0);
  EXPECT_NEAR(std::abs(roots[0] - std::conj(pair)), 0.0, 1e-10);
  EXPECT_NEAR(std::abs(roots[1] - pair), 0.0, 1e-10);
  // The same roots as the poles of the inner closed loop at the model's K2 = 10.
  const auto poles = SortedRoots(m.InnerClosedLoop().Den());
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(poles[i] - roots[i]), 0.0, 1e-11);
}

TEST(PilotInnerLoop, Fig11Geometry) {
  // G_inner = Ypn Yf Ym / K2 = 100 s / ((s^2 + 14.14 s + 100)(s + 5)): zero at 0, poles -5 and
  // -zeta omega_n +- j omega_n sqrt(1 - zeta^2) = -7.07 +- 7.0721 j; gain omega_n^2 K1 = 100.
  const TransferFunction g = HessTable1Model(6).InnerLoopGainFunction();
  const Zpk zpk = g.ToZpk();
  ASSERT_EQ(zpk.zeros.size(), 1u);
  EXPECT_EQ(zpk.zeros[0], C(0.0, 0.0));
  EXPECT_NEAR(zpk.gain, 100.0, 1e-12);
  auto poles = zpk.poles;
  std::sort(poles.begin(), poles.end(), [](C a, C b) { return a.imag() < b.imag(); });
  ASSERT_EQ(poles.size(), 3u);
  const double wd = 10.0 * std::sqrt(1.0 - 0.707 * 0.707);
  EXPECT_NEAR(std::abs(poles[0] - C(-7.07, -wd)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(poles[1] - C(-5.0, 0.0)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(poles[2] - C(-7.07, wd)), 0.0, 1e-12);
  // The real branch runs from the pole -5 toward the zero at the origin as K2 grows: compare
  // each real root with an independent bisection of (s^2 + 14.14 s + 100)(s + 5) + 100 K2 s =
  // s^3 + 19.14 s^2 + (170.7 + 100 K2) s + 500.
  double previous = -5.0;
  for (double K2 : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    const double expected = BisectCubic(19.14, 170.7 + 100.0 * K2, 500.0, -5.0, 0.0);
    const auto roots = SortedRoots(HessTable1Model(6).InnerCharacteristicPolynomial(K2));
    double real_root = 0.0;
    int real_count = 0;
    for (C z : roots) {
      if (z.imag() == 0.0 && z.real() > -5.0 && z.real() < 0.0) {
        real_root = z.real();
        ++real_count;
      }
    }
    ASSERT_EQ(real_count, 1) << "K2 = " << K2;
    EXPECT_NEAR(real_root, expected, 1e-12 * std::max(1.0, std::abs(expected)));
    EXPECT_GT(real_root, previous) << "K2 = " << K2;
    previous = real_root;
  }
}

// --- Table 2: the adaptive pilot ------------------------------------------------------------

// d ln|Y_p(j w)| / d ln w by a central difference in ln w (step 1e-4: error ~1e-8).
double MagnitudeSlope(const StructuralModel& m, double w) {
  const DelaySum yp = m.PilotDescribingFunction();
  const double h = 1e-4;
  return (std::log(std::abs(yp.FrequencyResponse(w * std::exp(h)))) -
          std::log(std::abs(yp.FrequencyResponse(w * std::exp(-h))))) /
         (2.0 * h);
}

TEST(PilotTable2, ExactLowFrequencyLimitForEachK) {
  // As s -> 0: Ypn = 1 - (2 zeta/omega_n) s + O(s^2); Yf = K1 T1 s + O(s^2); the feedback
  // H = Ypn Yf Ym = K1 T1 Ym(0) s + O(s^2) with Ym(0) = K2/T2 (k = 0), K2 (k = 1), K2 T2 (k = 2);
  // Y_v = (1 - P1) K_e (1 + r s) + O(s^2) with r = P1 K_edot / ((1 - P1) K_e). So
  //   Y_p(0) = (1 - P1) K_e   and   arg Y_p(j w) = -tau_eff w + O(w^3),
  //   tau_eff = tau0 + 2 zeta/omega_n + K1 T1 Ym(0) - r.
  // At w = 1e-5 the O(w^2) and O(w^2) relative remainders are below 1e-6 for rows 1-3.
  for (const Params& p : {kRow1, kRow2, kRow3}) {
    StructuralModel m = HessTable1Model(p.k + 1);
    const double ym0 = p.k == 0 ? p.K2 / p.T2 : p.k == 1 ? p.K2 : p.K2 * p.T2;
    const double r = p.P1 * p.K_edot / ((1.0 - p.P1) * p.K_e);
    const double tau_eff = p.tau0 + 2.0 * p.zeta_n / p.omega_n + p.K1 * p.T1 * ym0 - r;
    const double w = 1e-5;
    const C y = m.PilotDescribingFunction().FrequencyResponse(w);
    EXPECT_NEAR(std::abs(y) / ((1.0 - p.P1) * p.K_e), 1.0, 1e-6) << "k = " << p.k;
    EXPECT_NEAR(-std::arg(y) / w / tau_eff, 1.0, 1e-5) << "k = " << p.k;
  }
}

TEST(PilotTable2, KZeroIsALagAboveOneOverTI) {
  // Row 1 (Y_c = K, k = 0), T1 = T2: Yf Ym = K1 K2 s exactly, so
  //   Ypn / (1 + Ypn Yf Ym) = omega_n^2 / (s^2 + (2 zeta omega_n + omega_n^2 K1 K2) s + omega_n^2)
  //                         = 1 / (1 + T_I s + s^2/omega_n^2),  T_I = K1 K2 + 2 zeta/omega_n.
  // Table 2: Y_p ~ K_p exp(-tau0 s) / (T_I s + 1) with K_p = (1 - P1) K_e. Neglected at w = 2:
  // s^2/omega_n^2 against 1 + T_I s (|.| = 0.04/4.4 = 0.9%) and the error-rate term
  // r w = 0.0101 * 2 = 2% (1.2 deg): together below 3% and 2.5 deg.
  const Params& p = kRow1;
  const StructuralModel m = HessTable1Model(1);
  const double t_i = p.K1 * p.K2 + 2.0 * p.zeta_n / p.omega_n;
  const double w = 2.0;
  const C s(0.0, w);
  const C simplified = (1.0 - p.P1) * p.K_e * std::exp(-p.tau0 * s) / (t_i * s + 1.0);
  const C ratio = m.PilotDescribingFunction().FrequencyResponse(w) / simplified;
  EXPECT_NEAR(std::abs(ratio), 1.0, 0.03);
  EXPECT_NEAR(std::arg(ratio) * 180.0 / kPi, 0.0, 2.5);
  // The lag's magnitude slope -(T_I w)^2/(1 + (T_I w)^2) = -0.948 (asymptote -1), within the
  // same neglected terms (slope of the error-rate term < 0.03, of s^2/omega_n^2 < 0.02).
  const double x = t_i * w;
  EXPECT_NEAR(MagnitudeSlope(m, w), -x * x / (1.0 + x * x), 0.05);
}

TEST(PilotTable2, KOneIsAGainAboveTheWashout) {
  // Row 2 (Y_c = K/s, k = 1): for w >> 1/T1, Yf Ym -> K1 K2, and for w << omega_n
  //   Ypn / (1 + K1 K2 Ypn) = omega_n^2/(s^2 + 2 zeta omega_n s + omega_n^2 (1 + K1 K2))
  //                         ~ exp(-tau_n s) / (1 + K1 K2),  tau_n = 2 zeta/(omega_n (1 + K1 K2)).
  // Table 2: Y_p ~ K_p exp(-tau_e s), K_p = (1 - P1) K_e / (1 + K1 K2), tau_e = tau0 + tau_n.
  // Neglected at w = 2: the washout, Yf/K1 = 1/(1 + 1/(j w T1)) differs from 1 by 0.0995, which
  // moves 1/(1 + H) by at most K1 K2 0.0995/(1 + K1 K2) = 6.6% and 3.8 deg; the error-rate term
  // r w = 0.8%. Tolerance 8% and 5 deg.
  const Params& p = kRow2;
  const StructuralModel m = HessTable1Model(2);
  const double w = 2.0;
  const C s(0.0, w);
  const double k_p = (1.0 - p.P1) * p.K_e / (1.0 + p.K1 * p.K2);
  const double tau_n = 2.0 * p.zeta_n / (p.omega_n * (1.0 + p.K1 * p.K2));
  const C simplified = k_p * std::exp(-(p.tau0 + tau_n) * s);
  const C ratio = m.PilotDescribingFunction().FrequencyResponse(w) / simplified;
  EXPECT_NEAR(std::abs(ratio), 1.0, 0.08);
  EXPECT_NEAR(std::arg(ratio) * 180.0 / kPi, 0.0, 5.0);
  // A gain: magnitude slope 0 (the washout's residual slope at w = 2 is < 0.05).
  EXPECT_NEAR(MagnitudeSlope(m, w), 0.0, 0.05);
}

TEST(PilotTable2, KTwoIsALeadAboveTheWashouts) {
  // Row 3 (Y_c = K/s^2, k = 2): for 1/T1, 1/T2 << w << omega_n, Yf Ym -> K1 K2 / s, so
  // 1/(1 + H) -> s/(s + K1 K2), and Y_v = (1 - P1) K_e (1 + r s) (tau1 w small):
  //   Y_p ~ (1 - P1) K_e (1 + r s) exp(-tau0 s) s / (s + K1 K2),
  // with r = P1 K_edot/((1 - P1) K_e) = 0.1002 ~ 1/(K1 K2): Y_p ~ K_p T_L s exp(-tau0 s), the
  // high-frequency side of Table 2's K_p (T_L s + 1) exp(-tau_e s): magnitude slope +1, phase
  // +90 deg less the delay. At w = 1.5 the two washout breaks at 0.4 rad/s take
  // 2 atan(0.4/1.5) = 30 deg and cut the slope by 2 (0.4/1.5)^2/(1 + (0.4/1.5)^2) = 0.13;
  // Ypn's near-resonant feedback adds about as much slope back. Accept slope 1 +- 0.3 and a
  // phase lead (after removing the delay tau0) between 45 and 90 deg.
  const Params& p = kRow3;
  const StructuralModel m = HessTable1Model(3);
  const double w = 1.5;
  EXPECT_NEAR(MagnitudeSlope(m, w), 1.0, 0.3);
  const C y = m.PilotDescribingFunction().FrequencyResponse(w) * std::exp(C(0.0, p.tau0 * w));
  const double lead_deg = std::arg(y) * 180.0 / kPi;
  EXPECT_GT(lead_deg, 45.0);
  EXPECT_LT(lead_deg, 90.0);
  // Contrast with k = 0 and k = 1 at the same frequency: lag (< -60 deg) and near zero.
  const C y0 = HessTable1Model(1).PilotDescribingFunction().FrequencyResponse(w) *
               std::exp(C(0.0, kRow1.tau0 * w));
  const C y1 = HessTable1Model(2).PilotDescribingFunction().FrequencyResponse(w) *
               std::exp(C(0.0, kRow2.tau0 * w));
  EXPECT_LT(std::arg(y0) * 180.0 / kPi, -60.0);
  EXPECT_NEAR(std::arg(y1) * 180.0 / kPi, 0.0, 10.0);
}

// --- Outer loop -----------------------------------------------------------------------------

TEST(PilotOuterLoop, Row6ExactDelayAgainstTheEquations) {
  // L = 0.77 exp(-0.5 s) 100 (s + 5) / (s^3 + 19.14 s^2 + 1170.7 s + 500) * K_v / s, K_v = 1.
  const StructuralModel m = HessTable1Model(6);
  const TransferFunction vehicle = Fig7EffectiveVehicle(1.0);
  const TransferFunction l = m.OuterLoopExact(vehicle);
  EXPECT_EQ(l.Delay(), 0.5);
  EXPECT_EQ(m.OuterGainName(), "K_e");
  EXPECT_EQ(m.OuterGain(), 0.77);
  for (double w : {0.1, 0.8, 1.13, 5.0, 40.0}) {
    const C s(0.0, w);
    const C want = 0.77 * std::exp(-0.5 * s) * 100.0 * (s + 5.0) /
                   (((s + 19.14) * s + 1170.7) * s + 500.0) / s;
    EXPECT_LT(RelErr(l.FrequencyResponse(w), want), 1e-13) << w;
    EXPECT_LT(RelErr(m.OuterLoop(vehicle).FrequencyResponse(w), want), 1e-13) << w;
    EXPECT_LT(RelErr(m.OuterLoopPerUnitGain(vehicle).FrequencyResponse(w) * 0.77, want), 1e-13);
  }
}

TEST(PilotOuterLoop, PadeConvergesToTheExactDelayAtPointEight) {
  // Row 6 has the single delay tau0 = 0.5 s, so |L_N - L| / |L| = |R_N(j x) - exp(-j x)| with
  // x = 0.8 * 0.5 = 0.4 and R_N the [N/N] Pade approximant. Those errors, by mpmath (40 digits):
  //   /usr/bin/python3 -c "from mpmath import *; mp.dps=40
  //   P=lambda N,z: sum(factorial(2*N-k)*factorial(N)/(factorial(2*N)*factorial(k)*
  //     factorial(N-k))*z**k for k in range(N+1))
  //   [print(N, nstr(fabs(P(N,-0.4j)/P(N,0.4j)-exp(-0.4j)),17)) for N in range(1,7)]"
  const double expected[] = {5.2088744115071118e-3, 1.4086787637403961e-5, 1.6153052132764202e-8,
                             1.0271823776045762e-11};
  const StructuralModel m = HessTable1Model(6);
  const TransferFunction vehicle = Fig7EffectiveVehicle(1.0);
  const C exact = m.OuterLoopExact(vehicle).FrequencyResponse(0.8);
  for (int n = 1; n <= 6; ++n) {
    const TransferFunction pade = m.OuterLoopPade(vehicle, n);
    EXPECT_FALSE(pade.HasDelay());
    const double err = RelErr(pade.FrequencyResponse(0.8), exact);
    if (n <= 3) {
      EXPECT_NEAR(err, expected[n - 1], 1e-6 * expected[n - 1]) << "N = " << n;
    } else if (n == 4) {
      EXPECT_NEAR(err, expected[3], 1e-13) << "N = " << n;
    } else {
      EXPECT_LT(err, 1e-13) << "N = " << n;
    }
  }
}

TEST(PilotOuterLoop, TwoDelaysRow1) {
  // Row 1: 0 < P1 < 1 and tau1 > 0: terms with delays tau0 = 0.14 and tau0 + tau1 = 0.34.
  const StructuralModel m = HessTable1Model(1);
  const TransferFunction vehicle = PowerLawVehicle(0, 1.0);
  EXPECT_FALSE(m.OuterLoopHasSingleDelay());
  EXPECT_EQ(m.OuterGainName(), "visual_gain_scale");
  EXPECT_EQ(m.OuterGain(), 1.0);
  EXPECT_THROW(m.OuterLoopExact(vehicle), InputError);
  const DelaySum l = m.OuterLoop(vehicle);
  ASSERT_EQ(l.TermCount(), 2u);
  EXPECT_EQ(l.Delays()[0], 0.14);
  EXPECT_NEAR(l.Delays()[1], 0.34, 1e-15);
  const C exact = DirectYp(kRow1, C(0.0, 0.8));
  EXPECT_LT(RelErr(l.FrequencyResponse(0.8), exact), 1e-13);
  // Pade of both delays: errors fall fast (x = 0.8 * 0.34 = 0.27 for the larger delay).
  double previous = 1.0;
  for (int n = 1; n <= 4; ++n) {
    const double err = RelErr(m.OuterLoopPade(vehicle, n).FrequencyResponse(0.8), exact);
    EXPECT_LT(err, previous * 1e-2) << "N = " << n;
    previous = err;
  }
  EXPECT_LT(previous, 1e-10);
  // Common delay kept exact, the relative delay tau1 by Pade:
  const TransferFunction mixed = l.ToPadeKeepingCommonDelay(4);
  EXPECT_EQ(mixed.Delay(), 0.14);
  EXPECT_LT(RelErr(mixed.FrequencyResponse(0.8), exact), 1e-11);
}

TEST(PilotOuterLoop, Row4RateControlCancelsTheIntegrator) {
  // Row 4: Y_v = K_edot s (P1 = 1, tau1 = 0), Y_c = AP1 = N'/(s Delta'): the s cancels.
  const StructuralModel m = HessTable1Model(4);
  int cancelled = 0;
  const DelaySum l = m.OuterLoop(Ap1Vehicle(), &cancelled);
  EXPECT_EQ(cancelled, 1);
  EXPECT_NE(l.Den()[0], 0.0);
  EXPECT_EQ(m.OuterGainName(), "K_edot");
  EXPECT_EQ(m.OuterGain(), 87.5);
  const TransferFunction exact = m.OuterLoopExact(Ap1Vehicle());
  EXPECT_EQ(exact.Delay(), 0.2);
  for (double w : {0.05, 0.35, 2.0}) {
    const C s(0.0, w);
    EXPECT_LT(RelErr(exact.FrequencyResponse(w), DirectYp(kRow4, s) * DirectAp1(s)), 1e-12) << w;
  }
}

// --- Vehicles -------------------------------------------------------------------------------

TEST(PilotVehicles, Ap1Factors) {
  const TransferFunction ap1 = Ap1Vehicle();
  for (C s : {C(0.0, 0.3), C(0.0, 1.0), C(-2.0, 0.5), C(0.1, 9.0)}) {
    EXPECT_LT(RelErr(ap1.Evaluate(s), DirectAp1(s)), 1e-13) << s;
  }
  EXPECT_NEAR(ap1.ZpkGain(), 0.167, 1e-15);
  EXPECT_EQ(ap1.Den().LowestPower(), 1);  // the 1/s of Eq. 5
  // Poles and zeros: the factors of Table 3, quadratics by the closed form.
  const auto quad_root = [](double zeta, double w) {
    return C(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
  };
  const std::vector<C> want_poles = {
      0.0, -0.25, -0.36, -0.67, -8.32, quad_root(0.5, 0.33), std::conj(quad_root(0.5, 0.33))};
  const std::vector<C> want_zeros = {-0.475, -1.75, -8.3, quad_root(0.99, 0.163),
                                     std::conj(quad_root(0.99, 0.163))};
  const auto check = [](const std::vector<C>& got, const std::vector<C>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (C w : want) {
      double best = 1e300;
      for (C g : got) best = std::min(best, std::abs(g - w));
      EXPECT_LT(best, 1e-9 * std::max(1.0, std::abs(w))) << w;
    }
  };
  check(ap1.Poles(), want_poles);
  check(ap1.Zeros(), want_zeros);
}

TEST(PilotVehicles, Fig7AndFig13) {
  const C s(0.3, 2.0);
  EXPECT_LT(RelErr(Fig7EffectiveVehicle(2.0).Evaluate(s), 2.0 / s), 1e-15);
  EXPECT_LT(RelErr(Fig7EffectiveVehicle(2.0, 0.5).Evaluate(s), 2.0 / (s * (0.5 * s + 1.0))), 1e-15);
  EXPECT_LT(RelErr(Fig13ModifiedDirector(3.0).Evaluate(s), 3.0 / (s / 5.0 + 1.0)), 1e-15);
  EXPECT_LT(RelErr(PowerLawVehicle(2, 4.0).Evaluate(s), 4.0 / (s * s)), 1e-15);
  EXPECT_THROW(Fig7EffectiveVehicle(0.0), InputError);
  EXPECT_THROW(Fig7EffectiveVehicle(1.0, -0.1), InputError);
  EXPECT_THROW(Fig13ModifiedDirector(1.0, 0.0), InputError);
  EXPECT_THROW(PowerLawVehicle(3, 1.0), InputError);
  EXPECT_THROW(PowerLawVehicle(1, std::nan("")), InputError);
}

// --- Validation -----------------------------------------------------------------------------

// The key named by the InputError that `f` throws ("" when it does not throw one).
template <typename F>
std::string ThrownKey(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.where().key;
  }
  return "";
}

TEST(PilotValidation, NamesTheParameter) {
  const double nan = std::nan("");
  const double inf = INFINITY;
  struct Case {
    const char* key;
    std::function<void(StructuralModel&)> change;
  };
  const std::vector<Case> cases = {
      {"k", [](StructuralModel& m) { m.k = 3; }},
      {"k", [](StructuralModel& m) { m.k = -1; }},
      {"T1", [](StructuralModel& m) { m.T1 = 0.0; }},
      {"T1", [nan](StructuralModel& m) { m.T1 = nan; }},
      {"T2", [](StructuralModel& m) { m.T2 = -1.0; }},  // row 1 is k = 0: T2 used
      {"P1", [](StructuralModel& m) { m.P1 = 1.5; }},
      {"P1", [](StructuralModel& m) { m.P1 = -0.01; }},
      {"P1", [nan](StructuralModel& m) { m.P1 = nan; }},
      {"tau0", [](StructuralModel& m) { m.tau0 = -0.1; }},
      {"tau0", [inf](StructuralModel& m) { m.tau0 = inf; }},
      {"tau1", [](StructuralModel& m) { m.tau1 = -0.1; }},
      {"tau1", [inf](StructuralModel& m) { m.tau1 = inf; }},
      {"omega_n", [](StructuralModel& m) { m.omega_n = 0.0; }},
      {"zeta_n", [](StructuralModel& m) { m.zeta_n = -0.1; }},
      {"zeta_n", [nan](StructuralModel& m) { m.zeta_n = nan; }},
      {"K1", [nan](StructuralModel& m) { m.K1 = nan; }},
      {"K2", [](StructuralModel& m) { m.K2 = -2.0; }},
      {"K_e", [nan](StructuralModel& m) { m.K_e = nan; }},
      {"K_edot", [inf](StructuralModel& m) { m.K_edot = inf; }},
      {"display", [](StructuralModel& m) { m.display = TransferFunction::Gain(0.0); }},
  };
  for (const auto& c : cases) {
    StructuralModel m = HessTable1Model(1);
    c.change(m);
    EXPECT_EQ(ThrownKey([&] { m.Validate(); }), c.key);
    EXPECT_EQ(ThrownKey([&] { m.PilotDescribingFunction(); }), c.key);
  }
  EXPECT_EQ(ThrownKey([] { HessTable1Model(1).Validate(); }), "");
}

TEST(PilotValidation, UnusedParametersMayBeUnset) {
  // Row 6 ("—" for T2 and tau1; P1 = 0 so K_edot unused): valid as it stands.
  StructuralModel m = HessTable1Model(6);
  EXPECT_TRUE(std::isnan(m.T2));
  EXPECT_TRUE(std::isnan(m.tau1));
  m.K_edot = std::nan("");
  EXPECT_NO_THROW(m.Validate());
  m.k = 2;  // now T2 is used
  EXPECT_EQ(ThrownKey([&] { m.Validate(); }), "T2");
  m = HessTable1Model(6);
  m.P1 = 0.5;  // now tau1 and K_edot are used
  m.K_edot = 1.0;
  EXPECT_EQ(ThrownKey([&] { m.Validate(); }), "tau1");
  EXPECT_EQ(ThrownKey([] { HessTable1Model(7); }), "row");
  EXPECT_EQ(ThrownKey([] { HessTable1Model(6).InnerCharacteristicPolynomial(NAN); }), "K2");
}

}  // namespace
}  // namespace locus::pilot
