// The 0.8 rad/s question of Hess (1983), answered as a study (paper_study.hpp, StudyInstability):
// the K/s crossing, the vehicle lag and the vehicle gain that bring the oscillation to the
// flight-test frequency, and the crossover-model delay.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "locus/core/detail/brent.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/quasi_polynomial.hpp"
#include "locus/paper/paper_study.hpp"
#include "locus/paper/tolerances.hpp"
#include "paper_detail.hpp"

namespace locus::pilot {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / kPi;

/// First exact-delay j omega crossing (omega > 0) of 1 + K g = 0; NumericalError when none.
JwCrossing FirstExactCrossing(const TransferFunction& g, const std::string& what) {
  RootLocusOptions o;
  o.trace = false;
  o.max_delay_crossings = 1;
  for (const auto& c : JwCrossings(g, o)) {
    if (c.omega_rad_s > 0.0) return c;
  }
  o.max_delay_crossings = 4;  // a crossing at omega = 0 may have taken the only slot
  for (const auto& c : JwCrossings(g, o)) {
    if (c.omega_rad_s > 0.0) return c;
  }
  throw NumericalError(what + ": no j omega crossing");
}

/// Row 6 outer loop per unit K_e with the Fig. 7 vehicle K_v/(s (T_lag s + 1)).
TransferFunction Row6PerUnitGain(double K_v, double T_lag) {
  const BuiltinScenario* s = FindBuiltinScenario("hess-row6");
  LOCUS_ASSERT(s != nullptr, "hess-row6 is built in");
  const PilotVehicleModel m = s->Build({{"K_v", K_v}, {"T_lag", T_lag}}, "paper study");
  return m.pilot.OuterLoopPerUnitGain(m.vehicle).ToTransferFunction();
}

/// The rightmost closed-loop pole of the rational g at gain K (upper half plane for a pair).
Complex RightmostPole(const TransferFunction& g, double gain, Complex* next = nullptr) {
  ClosedLoopPolesAtGain at = ClosedLoopPoles(g, gain);
  if (!at.converged) throw NumericalError("closed-loop poles: " + at.message);
  auto& p = at.poles;
  std::sort(p.begin(), p.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  if (next != nullptr) {
    // The next pole that is not the conjugate of the first.
    *next = p.size() > 1 ? p[1] : p[0];
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (std::abs(p[i] - std::conj(p[0])) > 1e-9 * std::max(1.0, std::abs(p[0]))) {
        *next = p[i];
        break;
      }
    }
  }
  return {p[0].real(), std::abs(p[0].imag())};
}

/// The loop gain K at which the rightmost pole of the rational g has imaginary part omega,
/// searched between a tiny gain (real dominant poles) and k_hi, by Brent on K.
double GainForOscillation(const TransferFunction& g, double omega, double k_hi,
                          const std::string& what) {
  const auto f = [&](double k) { return RightmostPole(g, k).imag() - omega; };
  double lo = 1e-9 * k_hi;
  double f_lo = f(lo);
  double f_hi = f(k_hi);
  for (int i = 0; i < 30 && f_hi < 0.0; ++i) {
    k_hi *= 2.0;
    f_hi = f(k_hi);
  }
  if (!(f_lo < 0.0 && f_hi > 0.0)) {
    throw NumericalError(what +
                         ": cannot bracket the gain at which the dominant poles oscillate "
                         "at " +
                         locus::Format(omega) + " rad/s");
  }
  const locus::detail::BrentResult b =
      locus::detail::BrentZero(f, lo, k_hi, f_lo, f_hi, tol::kPaperGainSearchRel * k_hi);
  if (!b.converged) throw NumericalError(what + ": the gain search did not converge");
  return b.x;
}

/// The root of the exact characteristic quasi-polynomial D(s) + K N(s) exp(-s T) of 1 + K g with
/// Im s = omega, and the gain K there: Newton in (Re s, K) from (Re start, gain_start)
/// (QuasiPolynomialRootAtFrequency). NumericalError when it does not converge.
QuasiPolynomialRootResult NewtonOnQuasiPolynomial(const TransferFunction& g, double omega,
                                                  Complex start, double gain_start) {
  QuasiPolynomialNewtonOptions o;
  // The oscillation root is simple and well conditioned, and the report states this stricter
  // acceptance (tol::kPaperQuasiPolynomialResidual) for the claims checked against the root.
  o.residual = tol::kPaperQuasiPolynomialResidual;
  const QuasiPolynomialRootResult r =
      QuasiPolynomialRootAtFrequency(QuasiPolynomial(g), omega, start.real(), gain_start, o);
  if (!r.converged) {
    throw NumericalError(
        "Newton on the exact characteristic quasi-polynomial did not converge "
        "(relative residual " +
        locus::Format(r.residual, 3) + ")");
  }
  return r;
}

}  // namespace

CrossoverModelDelay SolveCrossoverModelDelay(double omega_rad_s, double tol_s) {
  if (!(std::isfinite(omega_rad_s) && omega_rad_s > 0.0)) {
    throw InputError(
        {.input = "crossover model", .key = "omega", .text = locus::Format(omega_rad_s)},
        "the frequency must be finite and > 0");
  }
  CrossoverModelDelay r;
  r.omega_rad_s = omega_rad_s;
  r.closed_form_s = (kPi / 2.0) / omega_rad_s;
  // 1 + K exp(-tau s)/s: the crossing frequency falls as tau grows.
  const auto f = [&](double tau) {
    ++r.evaluations;
    const TransferFunction g(Polynomial::Constant(1.0), Polynomial::S(), tau);
    return FirstExactCrossing(g, "crossover model").omega_rad_s - omega_rad_s;
  };
  double lo = 0.5 / omega_rad_s;
  double hi = 5.0 / omega_rad_s;
  double f_lo = f(lo);
  double f_hi = f(hi);
  for (int i = 0; i < 20 && f_lo < 0.0; ++i) f_lo = f(lo /= 4.0);
  for (int i = 0; i < 20 && f_hi > 0.0; ++i) f_hi = f(hi *= 4.0);
  const locus::detail::BrentResult b = locus::detail::BrentZero(f, lo, hi, f_lo, f_hi, tol_s);
  if (!b.converged) throw NumericalError("crossover-model delay: Brent did not converge");
  r.tau_e_s = b.x;
  return r;
}

InstabilityStudy StudyInstability(const Fig12Study& fig12, const LoopStudy& fig10,
                                  const PaperStudyOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "paper study options"}, why);
  InstabilityStudy r;
  const double K_v = options.fig7_vehicle_gain;
  const double K_e = fig12.nominal_gain;
  const double root_tol = options.RootTol();

  // (a) The K/s idealisation.
  const JwCrossing ks = FirstExactCrossing(fig12.gain_function, "K/s outer loop");
  r.ks_crossing_omega_rad_s = ks.omega_rad_s;
  r.ks_crossing_K_e = ks.gain;
  r.ks_crossing_loop_gain = ks.gain * K_v;
  r.ks_crossing_K_v = r.ks_crossing_loop_gain / K_e;
  const FrequencyEvaluator l10(fig10.loop);
  r.ks_phase_at_paper_omega_deg = l10.PhaseDeg(paper_claims::kInstabilityOmega);
  r.ks_magnitude_at_paper_omega = std::abs(l10.Response(paper_claims::kInstabilityOmega));

  // (b) The vehicle lag T_lag that moves the crossing to the flight-test frequency.
  r.flight_test_omega_rad_s = options.FlightTestOmega();
  const double target = r.flight_test_omega_rad_s;
  const auto crossing_at = [&](double t_lag) {
    return FirstExactCrossing(Row6PerUnitGain(K_v, t_lag), "outer loop with T_lag");
  };
  const auto f = [&](double t_lag) {
    ++r.lag_evaluations;
    return crossing_at(t_lag).omega_rad_s - target;
  };
  double lo = 0.0;
  double f_lo = r.ks_crossing_omega_rad_s - target;
  if (!(f_lo > 0.0)) {
    throw NumericalError("T_lag study: the K/s crossing (" +
                         locus::Format(r.ks_crossing_omega_rad_s) +
                         " rad/s) is not above the target " + locus::Format(target) +
                         " rad/s; a lag only lowers it");
  }
  double hi = 1.0;
  double f_hi = f(hi);
  for (int i = 0; i < 12 && f_hi > 0.0; ++i) {
    lo = hi;
    f_lo = f_hi;
    hi *= 2.0;
    f_hi = f(hi);
  }
  if (f_hi > 0.0) throw NumericalError("T_lag study: no lag up to 4096 s brings the crossing down");
  r.lag_bracket_lo_s = lo;
  r.lag_bracket_hi_s = hi;
  r.lag_tolerance_s = root_tol;
  const locus::detail::BrentResult b = locus::detail::BrentZero(f, lo, hi, f_lo, f_hi, root_tol);
  if (!b.converged) throw NumericalError("T_lag study: Brent did not converge");
  r.lag_T_s = b.x;
  const JwCrossing at_lag = crossing_at(r.lag_T_s);
  r.lag_crossing_omega_rad_s = at_lag.omega_rad_s;
  r.lag_crossing_loop_gain = at_lag.gain * K_v;
  r.lag_crossing_K_v = r.lag_crossing_loop_gain / K_e;

  // (c) The loop gain at which the dominant poles oscillate at the flight-test frequency
  // (T_lag = 0): Pade estimate at the Fig. 12 order and the next, then Newton on the exact
  // quasi-polynomial. The gains here are per unit K_e at the given K_v (fig12.gain_function).
  const int n = fig12.pade_order;
  r.oscillation_pade_order = n;
  const TransferFunction g_n = SubstitutePade(fig12.gain_function, n);
  const double k_n = GainForOscillation(g_n, target, ks.gain, "oscillation study");
  const Complex s_n = RightmostPole(g_n, k_n);
  const TransferFunction g_n1 = SubstitutePade(fig12.gain_function, n + 1);
  const double k_n1 = GainForOscillation(g_n1, target, ks.gain, "oscillation study");
  const Complex s_n1 = RightmostPole(g_n1, k_n1);
  r.oscillation_pade_loop_gain = k_n * K_v;
  r.oscillation_pade_pole = s_n;
  r.oscillation_pade_next_order_change = std::abs(s_n1 - s_n) / std::abs(s_n);

  const QuasiPolynomialRootResult exact =
      NewtonOnQuasiPolynomial(fig12.gain_function, target, s_n, k_n);
  if (std::abs(exact.s - s_n) >
      tol::kPaperPadeRootMatch * std::abs(s_n) + 4.0 * std::abs(s_n1 - s_n)) {
    throw NumericalError("oscillation study: the exact root " + locus::Format(exact.s) +
                         " is not the Pade estimate " + locus::Format(s_n));
  }
  r.oscillation_loop_gain = exact.gain * K_v;
  r.oscillation_K_v = r.oscillation_loop_gain / K_e;
  r.oscillation_pole = exact.s;
  r.oscillation_omega_n_rad_s = std::abs(exact.s);
  r.oscillation_damping = -exact.s.real() / std::abs(exact.s);
  r.oscillation_newton_iterations = exact.iterations;
  r.oscillation_residual = exact.residual;
  Complex next;
  RightmostPole(g_n, exact.gain, &next);
  r.oscillation_next_pole_real = next.real();

  // (d) Crossover-model delays.
  const auto add = [&](std::string name, double omega, std::string assumption) {
    CrossoverModelDelay d = SolveCrossoverModelDelay(omega, root_tol);
    d.name = std::move(name);
    d.assumption = std::move(assumption);
    r.crossover_model.push_back(std::move(d));
  };
  add("at_paper_omega", paper_claims::kInstabilityOmega,
      "crossover model Y_p Y_c = omega_c exp(-tau_e s)/s, neutrally stable at the paper's "
      "0.8 rad/s: phase -90 deg - omega tau_e = -180 deg there, and omega_c = 0.8 rad/s so that "
      "|L| = 1 there");
  add("at_flight_test_omega", target,
      "the same crossover model, neutrally stable at the Fig. 8 flight-test frequency 2 pi 5/38 "
      "rad/s");
  const double wc10 = fig10.margins.phase_margin_omega_rad_s;
  add("at_fig10_crossover", wc10,
      "crossover model with the crossover frequency of the Fig. 10 loop (row 6, K_v = " +
          locus::Format(K_v) + "): omega_c = " + locus::Format(wc10, 6) +
          " rad/s; the delay that makes it unstable, at omega_c (not at 0.8 rad/s)");
  add("at_ks_crossing", r.ks_crossing_omega_rad_s,
      "crossover model neutrally stable where the K/s structural-model loop of Fig. 12 crosses "
      "the j omega axis, " +
          locus::Format(r.ks_crossing_omega_rad_s, 6) + " rad/s");
  {
    CrossoverModelDelay d;
    d.name = "fig10_equivalent";
    d.omega_rad_s = wc10;
    d.tau_e_s = -(l10.PhaseDeg(wc10) + 90.0) / kRadToDeg / wc10;
    d.closed_form_s = d.tau_e_s;
    d.assumption =
        "the crossover-model delay that reproduces the phase of the Fig. 10 loop at "
        "its crossover omega_c = " +
        locus::Format(wc10, 6) + " rad/s: tau_e = -(arg L(j omega_c) + 90 deg)/omega_c";
    r.crossover_model.push_back(std::move(d));
  }
  return r;
}

}  // namespace locus::pilot
