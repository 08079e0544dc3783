// The paper study (locus/paper/paper_study.hpp) against independent values: the Fig. 11 cubic by
// bisection, the Fig. 12 crossing by bisection of the phase condition written out here, mpmath
// values (the commands are in the comments), closed forms of the crossover model and of the
// Table 2 asymptotes, and fits of functions whose parameters are known by construction.
#include "locus/paper/paper_study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "locus/core/error.hpp"
#include "locus/paper/tolerances.hpp"

namespace locus::pilot {
namespace {

using C = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// --- Independent evaluations ------------------------------------------------------------------

// Real root of s^3 + a s^2 + b s + c in [lo, hi] by bisection to the last bit.
double BisectCubic(double a, double b, double c, double lo, double hi) {
  const auto f = [&](double s) { return ((s + a) * s + b) * s + c; };
  EXPECT_LT(f(lo) * f(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (f(mid) < 0.0) == (f(lo) < 0.0) ? lo = mid : hi = mid;
  }
  return 0.5 * (lo + hi);
}

// Row 6 outer loop per unit K_e with K_v = 1 and a vehicle lag T (NOTES.md, Table 1 row 6):
//   G(s) = exp(-0.5 s) 100 (s + 5) / ((s^3 + 19.14 s^2 + 1170.7 s + 500) s (T s + 1)).
// Its continuous phase on the j omega axis, radians:
double Row6Phase(double w, double t_lag = 0.0) {
  return -kPi / 2.0 - 0.5 * w + std::atan(w / 5.0) -
         std::atan2(1170.7 * w - w * w * w, 500.0 - 19.14 * w * w) - std::atan(w * t_lag);
}
double Row6Magnitude(double w, double t_lag = 0.0) {
  const C s(0.0, w);
  return std::abs(100.0 * (s + 5.0) / (((s + 19.14) * s + 1170.7) * s + 500.0) / s /
                  (t_lag * s + 1.0));
}
// The first crossing: Row6Phase(w) = -pi, by bisection on [lo, hi].
double Row6Crossing(double t_lag, double lo, double hi) {
  const auto f = [t_lag](double w) { return Row6Phase(w, t_lag) + kPi; };
  EXPECT_GT(f(lo), 0.0);
  EXPECT_LT(f(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double RelErr(double got, double want) {
  return std::abs(got - want) / std::abs(want);
}

// The study, computed once for all tests.
const PaperStudy& Study() {
  static const PaperStudy s = RunPaperStudy();
  return s;
}

// --- Fig. 11 ----------------------------------------------------------------------------------

TEST(PaperStudyFig11, RealRootByIndependentBisection) {
  // The inner closed loop of row 6 at K2 = 10: s^3 + 19.14 s^2 + 1170.7 s + 500 (NOTES.md).
  const double root = BisectCubic(19.14, 1170.7, 500.0, -1.0, 0.0);
  const Fig11Study& f = Study().fig11;
  EXPECT_NEAR(f.real_root, root, 1e-13);
  EXPECT_NEAR(f.real_root, -0.430, 5e-4);
  EXPECT_EQ(f.gain_max, 10.0);
  ASSERT_EQ(f.closed_loop_poles.size(), 3u);
  // The pair, by deflation of the cubic with the bisected root.
  const double p1 = 19.14 + root;
  const C pair(-p1 / 2.0, std::sqrt(-500.0 / root - p1 * p1 / 4.0));
  int matched = 0;
  for (C p : f.closed_loop_poles) {
    if (std::abs(p - pair) < 1e-9 || std::abs(p - std::conj(pair)) < 1e-9) ++matched;
  }
  EXPECT_EQ(matched, 2);
  // The traced locus marks the same poles at K2 = 10.
  ASSERT_TRUE(f.locus.at_gain.has_value());
  EXPECT_EQ(f.locus.at_gain->gain, 10.0);
}

TEST(PaperStudyFig11, RealBranchRunsFromMinusFiveTowardTheOrigin) {
  const Fig11Study& f = Study().fig11;
  EXPECT_NEAR(f.real_branch_start, -5.0, 1e-12);
  EXPECT_EQ(f.real_branch_zero, 0.0);
  EXPECT_TRUE(f.real_branch_monotone);
  EXPECT_NEAR(f.real_branch_end, BisectCubic(19.14, 1170.7, 500.0, -1.0, 0.0), 1e-10);
  // Every traced point of the branch is the real root of the cubic at its own gain:
  // (s^2 + 14.14 s + 100)(s + 5) + 100 K2 s = s^3 + 19.14 s^2 + (170.7 + 100 K2) s + 500.
  const auto& branch = f.locus.branches.at(static_cast<std::size_t>(f.real_branch));
  // A straight branch: the chord error places no points on it, the gain resolution (at most a
  // decade of K per step) does: 0, the start, the steps up to 10.
  ASSERT_GE(branch.size(), 4u);
  double previous = -5.0;
  for (const auto& pt : branch) {
    if (pt.gain == 0.0) continue;
    const double want = BisectCubic(19.14, 170.7 + 100.0 * pt.gain, 500.0, -5.0, 0.0);
    EXPECT_NEAR(pt.s.real(), want, 1e-7 * std::max(1.0, std::abs(want))) << "K2 = " << pt.gain;
    EXPECT_EQ(pt.s.imag(), 0.0);
    EXPECT_GE(pt.s.real(), previous);
    previous = pt.s.real();
  }
  EXPECT_LE(branch.back().gain, 10.0 * (1.0 + 1e-12));
}

// --- Fig. 12 ----------------------------------------------------------------------------------

TEST(PaperStudyFig12, ExactCrossingIsThePhaseCondition) {
  // mpmath, 30 digits:
  //   /usr/bin/python3 -c "from mpmath import *; mp.dps=30
  //   ph=lambda w: -pi/2-0.5*w+atan(w/5)-atan2(1170.7*w-w**3, 500-19.14*w**2)
  //   print(findroot(lambda w: ph(w)+pi, 1.1))"   ->  1.13438331955089117871238376953
  const double w = Row6Crossing(0.0, 1.0, 1.3);
  EXPECT_NEAR(w, 1.13438331955089117871, 1e-14);
  const Fig12Study& f = Study().fig12;
  ASSERT_FALSE(f.exact_crossings.empty());
  EXPECT_LT(RelErr(f.exact_crossings[0].omega_rad_s, w), 1e-12);
  // The gain K_e there: 1/|G(j w)|; mpmath: 0.77/|L| = 3.11783099618822302340557020413.
  EXPECT_LT(RelErr(f.exact_crossings[0].gain, 1.0 / Row6Magnitude(w)), 1e-12);
  EXPECT_LT(RelErr(f.exact_crossings[0].gain, 3.11783099618822302340557), 1e-12);
  EXPECT_EQ(f.gain_name, "K_e");
  EXPECT_EQ(f.nominal_gain, 0.77);
}

TEST(PaperStudyFig12, PadeCrossingConvergesToTheExactOneByOrderThree) {
  const double w = Row6Crossing(0.0, 1.0, 1.3);
  const double k = 1.0 / Row6Magnitude(w);
  const Fig12Study& f = Study().fig12;
  ASSERT_EQ(f.convergence.size(), 6u);
  double previous = 1.0;
  for (const PadeCrossing& c : f.convergence) {
    const double ew = RelErr(c.omega_rad_s, w);
    const double ek = RelErr(c.gain, k);
    if (c.order >= 3) {
      EXPECT_LE(ew, 1e-6) << "N = " << c.order;
      EXPECT_LE(ek, 1e-6) << "N = " << c.order;
    }
    // Monotone convergence down to rounding (1e-13).
    if (previous > 1e-13) {
      EXPECT_LT(ew, previous) << "N = " << c.order;
    }
    previous = std::max(ew, 1e-13);
    EXPECT_NEAR(c.omega_rel_error, ew, 1e-12);
  }
  EXPECT_GT(RelErr(f.convergence[0].omega_rad_s, w), 1e-6);  // Pade(1) is not enough
  EXPECT_LE(f.pade_order, 3);
  EXPECT_EQ(f.delay_model, "pade:" + std::to_string(f.pade_order));
  // The traced (Pade) locus reports the same first crossing.
  double first = 1e300;
  for (const auto& c : f.pade_crossings) {
    if (c.omega_rad_s > 0.0) first = std::min(first, c.omega_rad_s);
  }
  EXPECT_LT(RelErr(first, w), 1e-6);
}

// --- Figs. 6, 9, 10 ----------------------------------------------------------------------------

TEST(PaperStudyLoops, Ap1CrossoverByBisectionOfTheLoopMagnitude) {
  // Row 4: Y_p = 87.5 s exp(-0.2 s) Y_pn / (1 + Y_pn 50 s (s + 2)/(s + 0.5)), Y_c = AP1 (Eq. 5).
  const auto loop = [](double w) {
    const C s(0.0, w);
    const C ypn = 100.0 / (s * s + 14.14 * s + 100.0);
    const C yp =
        87.5 * s * std::exp(-0.2 * s) * ypn / (1.0 + ypn * 50.0 * s * (s + 2.0) / (s + 0.5));
    const auto quad = [s](double z, double wn) { return s * s + 2.0 * z * wn * s + wn * wn; };
    const C ap1 = 0.167 * (s + 0.475) * (s + 1.75) * (s + 8.3) * quad(0.99, 0.163) /
                  (s * (s + 0.25) * (s + 0.36) * (s + 0.67) * (s + 8.32) * quad(0.5, 0.33));
    return yp * ap1;
  };
  double lo = 0.4, hi = 0.7;
  ASSERT_GT(std::abs(loop(lo)), 1.0);
  ASSERT_LT(std::abs(loop(hi)), 1.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (std::abs(loop(mid)) > 1.0 ? lo : hi) = mid;
  }
  const Ap1Study& a = Study().ap1;
  EXPECT_LT(RelErr(a.crossover_rad_s, lo), 1e-10);
  EXPECT_NEAR(a.phase_margin_deg, 180.0 + std::arg(loop(lo)) * 180.0 / kPi, 1e-8);
  EXPECT_LT(RelErr(a.gain_factor_for_low, 1.0 / std::abs(loop(0.3))), 1e-12);
  EXPECT_LT(RelErr(a.gain_factor_for_high, 1.0 / std::abs(loop(0.4))), 1e-12);
  EXPECT_EQ(a.model_delay_s, 0.2);
}

TEST(PaperStudyLoops, Fig10IsTheRow6LoopAndItsPhaseCrossoverIsTheLocusCrossing) {
  const PaperStudy& s = Study();
  const double w = Row6Crossing(0.0, 1.0, 1.3);
  ASSERT_FALSE(s.fig10.margins.phase_crossovers.empty());
  EXPECT_LT(RelErr(s.fig10.margins.phase_crossovers[0].omega_rad_s, w), 1e-10);
  // Gain margin = crossing gain / nominal K_e.
  EXPECT_LT(
      RelErr(s.fig10.margins.phase_crossovers[0].gain_margin, 1.0 / (0.77 * Row6Magnitude(w))),
      1e-9);
  EXPECT_TRUE(s.rate_control.closed_loop_stable.value_or(false));
}

TEST(PaperStudyLoops, RateControlMarginsAndTheGainForSixDecibels) {
  // Row 5 with K_v = 1: L = 87.5 exp(-0.7 s) Y_pn / (1 + Y_pn 50 s (s + 2)/(s + 0.5)) (the rate
  // path's s against the vehicle's 1/s). Its first -180 deg phase crossover, by bisection on
  // Im L = 0 with Re L < 0 (between 2.5 and 3.2 rad/s).
  const auto loop = [](double w) {
    const C s(0.0, w);
    const C ypn = 100.0 / (s * s + 14.14 * s + 100.0);
    return 87.5 * std::exp(-0.7 * s) * ypn / (1.0 + ypn * 50.0 * s * (s + 2.0) / (s + 0.5));
  };
  double lo = 2.5, hi = 3.2;
  ASSERT_LT(loop(lo).imag() * loop(hi).imag(), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    ((loop(mid).imag() < 0.0) == (loop(lo).imag() < 0.0) ? lo : hi) = mid;
  }
  ASSERT_LT(loop(lo).real(), 0.0);
  const double gm = 1.0 / std::abs(loop(lo));
  const RateControlStudy& r = Study().rate_control;
  EXPECT_LT(RelErr(r.gain_margin, gm), 1e-9);
  EXPECT_LT(RelErr(r.gain_margin_omega_rad_s, lo), 1e-9);
  EXPECT_LT(RelErr(r.K_v_for_adequate_gain_margin, gm / std::pow(10.0, 6.0 / 20.0)), 1e-9);
  EXPECT_GT(r.phase_margin_at_that_K_v_deg, 45.0);
  // At K_v = 1 the gain margin is just below 6 dB: the verdict rests on the unknown K_v.
  const auto& claims = Study().claims;
  const auto it = std::find_if(claims.begin(), claims.end(),
                               [](const ClaimCheck& c) { return c.id == "rate_control.margins"; });
  ASSERT_NE(it, claims.end());
  EXPECT_EQ(it->verdict, 20.0 * std::log10(gm) >= 6.0 ? Verdict::kAgree : Verdict::kGap);
}

// --- Table 2 ----------------------------------------------------------------------------------

TEST(PaperStudyTable2, FitterRecoversKnownForms) {
  // Functions that are exactly of each form: the fit must return their parameters.
  struct Case {
    bool lead, lag;
    double k, tau, t_lead, t_lag;
  };
  for (const Case& c :
       {Case{false, true, 3.0, 0.2, 0.0, 0.5}, Case{false, false, 2.0, 0.15, 0, 0},
        Case{true, false, 0.7, 0.3, 1.7, 0.0}, Case{true, true, 1.2, 0.1, 2.0, 0.5}}) {
    const Polynomial num = Polynomial::FromAscending({c.k, c.lead ? c.k * c.t_lead : 0.0});
    const Polynomial den = Polynomial::FromAscending({1.0, c.lag ? c.t_lag : 0.0});
    const DelaySum y(TransferFunction(num, den, c.tau));
    const PilotFormFit f = FitPilotForm(y, c.lead, c.lag, 0.1, 10.0, 31);
    EXPECT_NEAR(f.gain_K_p, c.k, 1e-6 * c.k) << f.form;
    EXPECT_NEAR(f.tau_e_s, c.tau, 1e-6) << f.form;
    if (c.lead) {
      EXPECT_NEAR(f.lead_T_L_s, c.t_lead, 1e-5 * c.t_lead) << f.form;
    }
    if (c.lag) {
      EXPECT_NEAR(f.lag_T_I_s, c.t_lag, 1e-5 * c.t_lag) << f.form;
    }
    EXPECT_LT(f.max_magnitude_error_db, 1e-5);
    EXPECT_LT(f.max_phase_error_deg, 1e-5);
  }
  EXPECT_THROW(FitPilotForm(DelaySum(TransferFunction::Gain(1.0)), false, false, 1.0, 1.0, 10),
               InputError);
  EXPECT_THROW(FitPilotForm(DelaySum(TransferFunction::Gain(1.0)), false, false, 1.0, 2.0, 3),
               InputError);
}

// Independent Y_p of rows 1-3 (Table 1 typed again) and its magnitude slope.
C DirectYp(int row, double w) {
  struct P {
    int k;
    double K_e, K_edot, K2, P1, T1, T2, K1, tau0, tau1;
  };
  const P rows[] = {{0, 11.1, 2.13, 2.0, 0.05, 5.0, 5.0, 1.0, 0.14, 0.2},
                    {1, 22.2, 3.42, 2.0, 0.05, 5.0, 0.0, 1.0, 0.14, 0.2},
                    {2, 26.2, 10.50, 10.0, 0.20, 2.5, 2.5, 1.0, 0.14, 0.2}};
  const P& p = rows[row - 1];
  const C s(0.0, w);
  const C ypn = 100.0 / (s * s + 2.0 * 0.707 * 10.0 * s + 100.0);
  const C yf = p.K1 * s / (s + 1.0 / p.T1);
  const C ym = p.k == 0 ? p.K2 * (s + 1.0 / p.T2) : p.k == 1 ? C(p.K2) : p.K2 / (s + 1.0 / p.T2);
  const C yv = (1.0 - p.P1) * p.K_e + p.P1 * p.K_edot * s * std::exp(-p.tau1 * s);
  return yv * std::exp(-p.tau0 * s) * ypn / (1.0 + ypn * yf * ym);
}
double DirectSlope(int row, double w) {
  const double h = 1e-5;
  return (std::log(std::abs(DirectYp(row, w * std::exp(h)))) -
          std::log(std::abs(DirectYp(row, w * std::exp(-h))))) /
         (2.0 * h);
}

TEST(PaperStudyTable2, SlopesFollowTheSimplifiedForms) {
  const auto& rows = Study().table2;
  ASSERT_EQ(rows.size(), 3u);
  for (const Table2Row& r : rows) {
    const PilotFormFit& f = r.fit;
    EXPECT_EQ(f.lag, r.k == 0);
    EXPECT_EQ(f.lead, r.k == 2);
    EXPECT_EQ(f.asymptotic_slope, r.k == 0 ? -1.0 : r.k == 1 ? 0.0 : 1.0);
    ASSERT_EQ(f.omega_rad_s.size(), 41u);
    for (std::size_t i = 0; i < f.omega_rad_s.size(); ++i) {
      const double w = f.omega_rad_s[i];
      // The model's slope against an independent difference of the equations.
      EXPECT_NEAR(f.model_slope[i], DirectSlope(r.row, w), 1e-6) << "k = " << r.k << " w = " << w;
      // The form's slope, from its fitted time constant in closed form.
      double want = 0.0;
      if (f.lag) want = -std::pow(w * f.lag_T_I_s, 2) / (1.0 + std::pow(w * f.lag_T_I_s, 2));
      if (f.lead) want = std::pow(w * f.lead_T_L_s, 2) / (1.0 + std::pow(w * f.lead_T_L_s, 2));
      EXPECT_NEAR(f.form_slope[i], want, 1e-12);
      // Table 2: the model follows the form's slope and phase in the low-frequency half of the
      // band (up to 2 rad/s), and for k = 0, 1 across it. For k = 2 the neuromuscular peak of
      // row 3 (near 9 rad/s) steepens Y_p above 2 rad/s: checked below.
      if (w <= 2.0 || r.k < 2) {
        EXPECT_NEAR(f.model_slope[i], f.form_slope[i], 0.25) << "k = " << r.k << " w = " << w;
        EXPECT_NEAR(f.model_phase_deg[i], f.form_phase_deg[i], 10.0)
            << "k = " << r.k << " w = " << w;
      }
      EXPECT_NEAR(f.model_magnitude_db[i], 20.0 * std::log10(std::abs(DirectYp(r.row, w))), 1e-9);
    }
  }
  // The fitted parameters against the asymptotes of the model equations (pilot_test.cpp derives
  // them): k = 0, T1 = T2: Y_p = Y_v exp(-tau0 s)/(1 + T_I s + s^2/omega_n^2) with
  // T_I = K1 K2 + 2 zeta_n/omega_n = 2.1414 and K_p = (1 - P1) K_e = 10.545;
  // k = 1: K_p = (1 - P1) K_e/(1 + K1 K2) = 7.03, tau_e = tau0 + 2 zeta_n/(omega_n (1 + K1 K2)).
  const PilotFormFit& k0 = rows[0].fit;
  EXPECT_NEAR(k0.lag_T_I_s, 2.0 + 0.1414, 0.05 * 2.1414);
  EXPECT_NEAR(k0.gain_K_p, 0.95 * 11.1, 0.05 * 0.95 * 11.1);
  const PilotFormFit& k1 = rows[1].fit;
  EXPECT_NEAR(k1.gain_K_p, 0.95 * 22.2 / 3.0, 0.08 * 0.95 * 22.2 / 3.0);
  EXPECT_NEAR(k1.tau_e_s, 0.14 + 2.0 * 0.707 / 30.0, 0.05);
  // k = 2: a lead whose break lies below the band (a differentiator in the band) ...
  const PilotFormFit& k2 = rows[2].fit;
  EXPECT_GT(k2.lead_T_L_s, 1.0 / k2.omega_min_rad_s);
  // ... and Y_p of row 3 rises faster than any first-order lead toward its neuromuscular peak:
  // the slope exceeds 1.5 at 5 rad/s, so the fit misses by more than the 2 dB tolerance there
  // and the study says "disagree".
  EXPECT_GT(DirectSlope(3, 5.0), 1.5);
  EXPECT_GT(k2.max_magnitude_error_db, 2.0);
  const auto& claims = Study().claims;
  const auto k2_claim = std::find_if(claims.begin(), claims.end(),
                                     [](const ClaimCheck& c) { return c.id == "table2.k2"; });
  ASSERT_NE(k2_claim, claims.end());
  EXPECT_EQ(k2_claim->verdict, Verdict::kDisagree);
}

// --- The 0.8 rad/s question -------------------------------------------------------------------

TEST(PaperStudyInstability, KsCrossingAndPhaseAtPointEight) {
  const InstabilityStudy& in = Study().instability;
  const double w = Row6Crossing(0.0, 1.0, 1.3);
  EXPECT_LT(RelErr(in.ks_crossing_omega_rad_s, w), 1e-12);
  EXPECT_LT(RelErr(in.ks_crossing_loop_gain, 1.0 / Row6Magnitude(w)), 1e-12);
  EXPECT_LT(RelErr(in.ks_crossing_K_v, 1.0 / (0.77 * Row6Magnitude(w))), 1e-12);
  // mpmath (as above): arg L(j 0.8) = -166.305180538064486573759524646 deg.
  EXPECT_NEAR(in.ks_phase_at_paper_omega_deg, Row6Phase(0.8) * 180.0 / kPi, 1e-10);
  EXPECT_NEAR(in.ks_phase_at_paper_omega_deg, -166.30518053806448657, 1e-10);
}

TEST(PaperStudyInstability, LagMovesTheCrossingToTheFlightTestFrequency) {
  const InstabilityStudy& in = Study().instability;
  const double target = 2.0 * kPi * 5.0 / 38.0;
  EXPECT_NEAR(in.flight_test_omega_rad_s, target, 1e-15);
  // The phase condition at the target with the found lag, evaluated independently.
  EXPECT_NEAR(Row6Phase(target, in.lag_T_s), -kPi, 1e-10);
  EXPECT_LT(RelErr(Row6Crossing(in.lag_T_s, 0.5, 1.0), target), 1e-10);
  EXPECT_LT(RelErr(in.lag_crossing_omega_rad_s, target), 1e-10);
  EXPECT_LT(RelErr(in.lag_crossing_loop_gain, 1.0 / Row6Magnitude(target, in.lag_T_s)), 1e-9);
  // The closed form of the same condition: ph(w, T) = ph(w, 0) - atan(w T) = -pi, so
  // T = tan(ph(w, 0) + pi) / w.
  EXPECT_NEAR(in.lag_T_s, std::tan(Row6Phase(target) + kPi) / target, 1e-11);
  EXPECT_LE(in.lag_tolerance_s, 1e-12);
  EXPECT_LT(in.lag_bracket_lo_s, in.lag_T_s);
  EXPECT_GT(in.lag_bracket_hi_s, in.lag_T_s);
}

TEST(PaperStudyInstability, OscillationGainIsARootOfTheExactQuasiPolynomial) {
  const InstabilityStudy& in = Study().instability;
  const double target = 2.0 * kPi * 5.0 / 38.0;
  const C s = in.oscillation_pole;
  EXPECT_EQ(s.imag(), target);
  // D(s) + K N(s) exp(-0.5 s), D = s (s^3 + 19.14 s^2 + 1170.7 s + 500), N = 100 (s + 5).
  const C d = s * (((s + 19.14) * s + 1170.7) * s + 500.0);
  const C kn = in.oscillation_loop_gain * 100.0 * (s + 5.0) * std::exp(-0.5 * s);
  EXPECT_LT(std::abs(d + kn) / (std::abs(d) + std::abs(kn)), 1e-13);
  EXPECT_LT(s.real(), 0.0);  // stable, below the crossing gain
  EXPECT_LT(in.oscillation_loop_gain, in.ks_crossing_loop_gain);
  EXPECT_NEAR(in.oscillation_damping, -s.real() / std::abs(s), 1e-15);
  EXPECT_NEAR(in.oscillation_K_v, in.oscillation_loop_gain / 0.77, 1e-14);
  // Dominant: every other pole is further left.
  EXPECT_LT(in.oscillation_next_pole_real, s.real());
  // Pade estimate converged (order N vs N + 1) and close to the exact root.
  EXPECT_LT(in.oscillation_pade_next_order_change, 1e-6);
  EXPECT_LT(std::abs(in.oscillation_pade_pole - s) / std::abs(s), 1e-6);
}

TEST(PaperStudyInstability, CrossoverModelDelayIsTheClosedForm) {
  for (double w : {0.8, 2.0 * kPi * 5.0 / 38.0, 0.5, 3.0}) {
    const CrossoverModelDelay d = SolveCrossoverModelDelay(w, 1e-13);
    EXPECT_NEAR(d.tau_e_s, kPi / (2.0 * w), 1e-12) << w;
    EXPECT_EQ(d.closed_form_s, kPi / (2.0 * w));
  }
  const auto& cm = Study().instability.crossover_model;
  ASSERT_GE(cm.size(), 3u);
  EXPECT_EQ(cm[0].name, "at_paper_omega");
  EXPECT_EQ(cm[0].omega_rad_s, 0.8);
  EXPECT_NEAR(cm[0].tau_e_s, kPi / 1.6, 1e-11);  // 1.9635 s
  EXPECT_THROW(SolveCrossoverModelDelay(0.0, 1e-12), InputError);
}

// --- Octave's control package, recorded (tests/data/paper_octave_reference.txt) ---------------

// The value after `key` on the first line starting with `prefix` (NaN when absent).
double OctaveValue(const std::string& prefix, const std::string& key) {
  std::ifstream in(std::string(LOCUS_TEST_DATA_DIR) + "/paper_octave_reference.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::istringstream words(line.substr(prefix.size()));
    std::string w;
    while (words >> w) {
      if (w == key && words >> w) return std::stod(w);
    }
  }
  ADD_FAILURE() << "no '" << key << "' on a line '" << prefix << "...'";
  return std::nan("");
}

TEST(PaperStudyOctave, PadeCrossingsMarginsFitsAndGainsAgree) {
  const PaperStudy& s = Study();
  for (const PadeCrossing& c : s.fig12.convergence) {
    const std::string line = "fig12 pade " + std::to_string(c.order);
    EXPECT_LT(RelErr(c.omega_rad_s, OctaveValue(line, "crossing")), 1e-10) << line;
    EXPECT_LT(RelErr(c.gain, OctaveValue(line, "gain")), 1e-10) << line;
  }
  EXPECT_LT(RelErr(s.ap1.crossover_rad_s, OctaveValue("fig6", "crossover")), 1e-10);
  EXPECT_LT(RelErr(s.ap1.phase_margin_deg, OctaveValue("fig6", "margin")), 1e-9);
  EXPECT_LT(RelErr(s.rate_control.gain_margin, OctaveValue("fig9", "margin")), 1e-9);
  EXPECT_LT(RelErr(s.fig10.margins.phase_margin_deg, OctaveValue("fig10", "margin")), 1e-9);
  // Table 2 fits: Octave's fminsearch on the same objective (TolX 1e-10 in ln T).
  for (const Table2Row& r : s.table2) {
    const std::string line = "table2 k=" + std::to_string(r.k);
    EXPECT_LT(RelErr(r.fit.gain_K_p, OctaveValue(line, "K_p")), 1e-7) << line;
    EXPECT_LT(RelErr(r.fit.tau_e_s, OctaveValue(line, "tau_e")), 1e-7) << line;
    if (r.fit.lag) {
      EXPECT_LT(RelErr(r.fit.lag_T_I_s, OctaveValue(line, "T")), 1e-7) << line;
    }
    if (r.fit.lead) {
      EXPECT_LT(RelErr(r.fit.lead_T_L_s, OctaveValue(line, "T")), 1e-7) << line;
    }
  }
  // The lag study and the Pade(3) estimate of the oscillation gain (Octave: fzero on the
  // rightmost pole of the Pade(3) closed loop).
  EXPECT_LT(RelErr(s.instability.lag_T_s, OctaveValue("lag", "T_lag")), 1e-10);
  ASSERT_EQ(s.instability.oscillation_pade_order, 3);
  EXPECT_LT(RelErr(s.instability.oscillation_pade_loop_gain, OctaveValue("oscillation", "gain")),
            1e-8);
}

// --- Claims and options -----------------------------------------------------------------------

TEST(PaperStudyClaims, EveryClaimHasAVerdictAndItsParts) {
  const auto& claims = Study().claims;
  for (const char* id :
       {"fig11.real_root", "fig11.real_branch", "fig12.instability_omega",
        "fig8.lag_for_flight_test", "fig8.gain_for_flight_test", "crossover_model.delay",
        "ap1.crossover", "ap1.no_large_delay", "ap1.lead_lag_delay", "rate_control.margins",
        "table2.k0", "table2.k1", "table2.k2", "fig13.modified_director"}) {
    const auto it = std::find_if(claims.begin(), claims.end(),
                                 [id](const ClaimCheck& c) { return c.id == id; });
    ASSERT_NE(it, claims.end()) << id;
    EXPECT_FALSE(it->claim.empty()) << id;
    EXPECT_FALSE(it->computed.empty()) << id;
    EXPECT_FALSE(it->assumption.empty()) << id;
    EXPECT_FALSE(it->tolerance.empty()) << id;
  }
  const auto verdict = [&claims](const std::string& id) {
    return std::find_if(claims.begin(), claims.end(),
                        [&id](const ClaimCheck& c) { return c.id == id; })
        ->verdict;
  };
  // -0.430 is -0.4 to the paper's digit; 1.134 rad/s is not 0.8 rad/s.
  EXPECT_EQ(verdict("fig11.real_root"), Verdict::kAgree);
  EXPECT_EQ(verdict("fig12.instability_omega"), Verdict::kDisagree);
  EXPECT_STREQ(VerdictName(Verdict::kGap), "gap");
}

TEST(PaperStudyOptionsTest, Validation) {
  PaperStudyOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  EXPECT_EQ(o.PadeCrossingRelTol(), tol::kPaperPadeCrossingRel);
  EXPECT_EQ(o.RootTol(), tol::kPaperStudyRootTol);
  o.fig7_vehicle_gain = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("fig7_vehicle_gain"), std::string::npos);
  EXPECT_THROW(RunPaperStudy(o), InputError);
  o = {};
  o.max_pade_order = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.table2_omega_min_rad_s = 20.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.flight_test_duration_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace locus::pilot
