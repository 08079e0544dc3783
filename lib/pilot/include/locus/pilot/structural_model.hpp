// Hess's structural model of the human pilot (R. A. Hess, J. Guidance 1983, Fig. 1), in the
// describing-function form fixed by the project's reading notes of the paper (NOTES.md).
//
// Compensatory tracking: the pilot sees the displayed error e_d and moves the manipulator u_delta.
//
//   display            Y_de(s)                                  (1 unless a scenario says so)
//   visual path        Y_v(s)  = (1 - P1) K_e + P1 K_edot s exp(-tau1 s)
//                      (the error/error-rate switch replaced by its expected value; P1 is the
//                       probability of error-rate control, position 1)
//   central delay      exp(-tau0 s)
//   neuromuscular      Y_pn(s) = omega_n^2 / (s^2 + 2 zeta_n omega_n s + omega_n^2)
//   spindle/tendon     Y_f(s)  = K1 s / (s + 1/T1)
//   internal model     Y_m(s)  = K2 (s + 1/T2)          k = 0 (improper; feedback path only)
//                              = K2                     k = 1
//                              = K2 / (s + 1/T2)        k = 2
//   inner closed loop  Y_pn / (1 + Y_pn Y_f Y_m)
//   pilot              Y_p(s)  = Y_v exp(-tau0 s) Y_pn / (1 + Y_pn Y_f Y_m)
//   open loop          L(s)    = Y_de Y_p Y_c           (outer loop closed with unity feedback)
//
// For k = 0 the product Y_f Y_m = K1 K2 s (s + 1/T2) / (s + 1/T1) has the factor s that Eq. 4 of
// the scan lacks (NOTES.md gives the reason). The remnant n_u is a time-domain input and does not
// appear here.
//
// Root-locus gains:
//   * inner loop (Fig. 11): 1 + K2 G_inner(s) = 0 with G_inner = Y_pn Y_f Y_m / K2, K1 fixed.
//   * outer loop (Fig. 12): 1 + g G_outer(s) = 0 with g the visual gain: K_e when P1 = 0,
//     K_edot when P1 = 1. For 0 < P1 < 1 both visual paths are in the loop and the gain is a
//     common factor "visual_gain_scale" multiplying K_e and K_edot together (nominal value 1,
//     ratio K_edot/K_e held fixed).
//
// Delays: Y_v holds two paths with different delays (0 and tau1), so Y_p and L are DelaySums
// (sums of delayed rational terms, exactly evaluable at s = j omega). When P1 is 0 or 1, or
// tau1 = 0, or one visual gain is 0, there is one delay and L is a rational function times one
// exact input delay (OuterLoopExact).
//
// Parameters not used by the model's configuration may be left unset (NaN, the default): T2 when
// k = 1; K_edot and tau1 when P1 = 0; K_e when P1 = 1. Every used parameter is checked by
// Validate; every builder below validates what it uses before building, and throws InputError
// naming the parameter.
#pragma once

#include <limits>
#include <string>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/delay/delay_sum.hpp"

namespace locus::pilot {

/// Marks a parameter as not given ("—" in Table 1). Refused where the parameter is used.
inline constexpr double kNotSet = std::numeric_limits<double>::quiet_NaN();

/// The parameters of Fig. 1 / Table 1, with the paper's symbols (units: gains as in the paper,
/// time constants and delays in s, omega_n in rad/s).
struct StructuralModel {
  int k = 1;                 ///< order of Y_c near crossover (Eq. 1): 0, 1 or 2; picks Y_m
  double K_e = kNotSet;      ///< gain on e_d (position 2 of the switch); used when P1 < 1
  double K_edot = kNotSet;   ///< gain on de_d/dt(t - tau1) (position 1); used when P1 > 0
  double K1 = kNotSet;       ///< spindle/tendon-organ gain in Y_f
  double K2 = kNotSet;       ///< internal-model gain in Y_m (the inner-locus gain)
  double P1 = kNotSet;       ///< probability of error-rate control, in [0, 1]
  double T1 = kNotSet;       ///< washout time constant of Y_f, s
  double T2 = kNotSet;       ///< internal-model time constant, s; used when k = 0 or 2
  double tau0 = kNotSet;     ///< central delay, s
  double tau1 = kNotSet;     ///< error-rate computation delay, s; used when P1 > 0
  double zeta_n = kNotSet;   ///< neuromuscular damping ratio
  double omega_n = kNotSet;  ///< neuromuscular natural frequency, rad/s
  TransferFunction display = TransferFunction::Gain(1.0);  ///< Y_de

  /// Checks every parameter the configuration uses; throws InputError whose location is
  /// {input_name, key = the parameter, text = its value}:
  ///   k in {0, 1, 2}; K1, K2 finite and >= 0; T1 finite and > 0; T2 finite and > 0 when
  ///   k = 0 or 2; zeta_n finite and >= 0; omega_n finite and > 0; P1 in [0, 1];
  ///   K_e finite and >= 0 when P1 < 1; K_edot finite and >= 0 when P1 > 0; tau0 finite and
  ///   >= 0; tau1 finite and >= 0 when P1 > 0; Y_de not identically zero.
  /// NaN fails every test. Gains are >= 0 because the loop signs are fixed by Fig. 1.
  void Validate(const std::string& input_name = "structural model") const;
  /// The part of Validate that the inner loop needs (k, K1, K2, T1, T2, zeta_n, omega_n).
  void ValidateInnerLoop(const std::string& input_name = "structural model") const;

  // --- Elements ------------------------------------------------------------------------------
  /// Y_pn = omega_n^2 / (s^2 + 2 zeta_n omega_n s + omega_n^2).
  TransferFunction Neuromuscular() const;
  /// Y_f = K1 s / (s + 1/T1).
  TransferFunction SpindleFeedback() const;
  /// Y_m for the model's k (see the table at the top). Improper for k = 0.
  TransferFunction InternalModel() const;
  /// Y_f Y_m (Eqs. 2-4; for k = 0 with the factor s, see NOTES.md).
  TransferFunction ProprioceptiveFeedback() const;
  /// Y_v = (1 - P1) K_e + P1 K_edot s exp(-tau1 s): the terms with a zero factor are omitted,
  /// so P1 = 0 gives K_e and P1 = 1 gives K_edot s exp(-tau1 s).
  DelaySum VisualPath() const;
  /// exp(-tau0 s).
  TransferFunction CentralDelay() const;

  // --- Inner loop ----------------------------------------------------------------------------
  /// Y_pn / (1 + Y_pn Y_f Y_m) = N_pn D_fm / (D_pn D_fm + N_pn N_fm) (locus::Feedback), with
  /// Y_f Y_m = N_fm / D_fm. Row 6 of Table 1: 100 (s + 5) / (s^3 + 19.14 s^2 + 1170.7 s + 500).
  TransferFunction InnerClosedLoop() const;
  /// G_inner = Y_pn Y_f Y_m / K2 (built with K2 = 1, so defined for K2 = 0): the inner loop's
  /// characteristic equation is 1 + K2 G_inner = 0.
  TransferFunction InnerLoopGainFunction() const;
  /// Den(G_inner) + K2 Num(G_inner): its roots are the poles of the inner closed loop at the
  /// inner-loop gain `K2_value` (finite, else InputError).
  Polynomial InnerCharacteristicPolynomial(double K2_value) const;

  // --- Pilot and outer loop ------------------------------------------------------------------
  /// Y_p = Y_v exp(-tau0 s) Y_pn / (1 + Y_pn Y_f Y_m): one term (delay tau0) for the error path
  /// and one (delay tau0 + tau1) for the error-rate path, over the inner loop's denominator.
  DelaySum PilotDescribingFunction() const;
  /// L = Y_de Y_p Y_c with exact delays, exact factors s^m common to all terms cancelled
  /// (DelaySum::CancelCommonPowersOfS: for example the rate path's s against the 1/s of a
  /// vehicle N/(s D); the cancelled pole at the origin is the unregulated integral of the rate,
  /// it does not move with the loop gain). Nothing else is cancelled. *cancelled_powers_of_s
  /// (when given) receives the number of factors s removed.
  DelaySum OuterLoop(const TransferFunction& vehicle, int* cancelled_powers_of_s = nullptr) const;
  /// L divided by the outer-loop gain (OuterGain), built with that gain set to 1 so that it is
  /// defined when the nominal gain is 0: 1 + g G_outer = 0 is the outer locus in g.
  DelaySum OuterLoopPerUnitGain(const TransferFunction& vehicle) const;
  /// True when L has one delay (P1 = 0 or 1, tau1 = 0, or one visual term zero).
  bool OuterLoopHasSingleDelay() const;
  /// L as N/D exp(-T s) with its exact delay; throws InputError (naming P1 and tau1) when the
  /// loop has two delays (0 < P1 < 1 with tau1 > 0): use OuterLoopPade.
  TransferFunction OuterLoopExact(const TransferFunction& vehicle) const;
  /// L with every delay replaced by its [order/order] Pade approximant (DelaySum::ToPade):
  /// rational, delay-free. Converges to L at fixed omega as order grows.
  TransferFunction OuterLoopPade(const TransferFunction& vehicle, int order) const;
  /// "K_e" (P1 = 0), "K_edot" (P1 = 1) or "visual_gain_scale" (0 < P1 < 1).
  std::string OuterGainName() const;
  /// The value of OuterGainName in this model: K_e, K_edot, or 1 for the common scale.
  double OuterGain() const;
};

}  // namespace locus::pilot
