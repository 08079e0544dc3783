// Single-input single-output transfer functions with an exact input delay:
//
//   G(s) = N(s) / D(s) * exp(-T s),   T >= 0 seconds
//
// N and D are Polynomials (ascending storage). The gain in the zero/pole/gain view is
// k = lead(N) / lead(D), so that G = k prod(s - z) / prod(s - p) exp(-T s).
// Improper elements (deg N > deg D) are allowed: they occur inside proper loops, for example the
// k = 0 internal model K2 (s + 1/T2) of Hess's structural model in a feedback path. Checks for
// properness are explicit (IsProper, RequireProper).
#pragma once

#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/tolerances.hpp"

namespace locus {

/// Zero/pole/gain view: G = gain * prod(s - zeros) / prod(s - poles) * exp(-delay_s s).
struct Zpk {
  std::vector<Complex> zeros;  ///< each repeated by its multiplicity
  std::vector<Complex> poles;
  double gain = 0.0;
  double delay_s = 0.0;
  bool converged = true;  ///< both root computations met their backward-error test
};

class TransferFunction {
 public:
  TransferFunction();  ///< G = 0 (numerator 0, denominator 1)
  /// Throws InputError when den is zero, delay_s is negative or not finite.
  TransferFunction(Polynomial num, Polynomial den, double delay_s = 0.0);
  static TransferFunction Gain(double k);
  /// gain * prod(s - z) / prod(s - p) exp(-delay s); conjugate pairs required.
  static TransferFunction FromZpk(const std::vector<Complex>& zeros,
                                  const std::vector<Complex>& poles, double gain,
                                  double delay_s = 0.0);

  const Polynomial& Num() const { return num_; }
  const Polynomial& Den() const { return den_; }
  double Delay() const { return delay_s_; }
  bool HasDelay() const { return delay_s_ > 0.0; }
  /// lead(N) / lead(D); 0 for G = 0.
  double ZpkGain() const;
  /// Value of N(0)/D(0) (may be infinite for poles at the origin).
  double DcGain() const;
  Zpk ToZpk(const RootsOptions& options = {}) const;
  std::vector<Complex> Poles(const RootsOptions& options = {}) const;
  std::vector<Complex> Zeros(const RootsOptions& options = {}) const;

  /// deg D - deg N (negative for improper); for G = 0 it is deg D + 1.
  int RelativeDegree() const;
  bool IsProper() const { return RelativeDegree() >= 0; }
  bool IsStrictlyProper() const { return RelativeDegree() >= 1; }
  /// Throws InputError naming `what` when the function is improper.
  void RequireProper(const std::string& what) const;

  /// G(s) including exp(-T s), evaluated without overflow for large |s| and high degree
  /// (N and D in the scaled form of Polynomial::EvaluateScaled).
  Complex Evaluate(Complex s) const;
  /// G(j omega), omega in rad/s.
  Complex FrequencyResponse(double omega_rad_s) const;
  /// The rational part N/D at s (no delay factor).
  Complex EvaluateRational(Complex s) const;
  /// ln G(s) = ln|G(s)| + j (Arg(N/D) - T Im s), Arg the principal value: finite even where
  /// |G| itself under- or overflows a double (high order, extreme frequency). -inf real part
  /// for G = 0.
  Complex LogEvaluate(Complex s) const;

  /// The same function with delay replaced (T >= 0).
  TransferFunction WithDelay(double delay_s) const;
  /// k * G.
  TransferFunction Scaled(double k) const;

  /// Cancels pole/zero pairs closer than `tolerance` (relative to the larger modulus, absolute
  /// below 1; tol::kPoleZeroCancel when <= 0). The cancelled pairs are listed in *cancelled.
  TransferFunction Minimal(double tolerance = tol::kPoleZeroCancel,
                           std::vector<Complex>* cancelled = nullptr) const;

  /// "0.5*(s + 2)/(s^2 + s + 1)*exp(-0.1*s)"-like text, descending powers.
  std::string ToString() const;

 private:
  Polynomial num_;
  Polynomial den_;
  double delay_s_ = 0.0;
};

// Interconnections. Delays: a series connection adds them; a parallel connection or a feedback
// loop needs equal delays (parallel) or a delay-free loop (feedback), else InputError, since the
// result would not be a rational function times one input delay (substitute Pade first).
TransferFunction Series(const TransferFunction& a, const TransferFunction& b);
TransferFunction Parallel(const TransferFunction& a, const TransferFunction& b);
/// Closed loop from r to y with forward path g and feedback path h:
/// g / (1 + g h) for sign = -1 (negative feedback, the default), g / (1 - g h) for sign = +1.
/// G = N_g D_h / (D_g D_h - sign N_g N_h). Both g and h must be delay-free (a delay inside a
/// loop makes the closed loop a quasi-polynomial ratio: substitute a Pade approximant first).
TransferFunction Feedback(const TransferFunction& g,
                          const TransferFunction& h = TransferFunction::Gain(1.0), int sign = -1);
/// 1 / G; needs a delay-free, non-zero G.
TransferFunction Inverse(const TransferFunction& g);

inline TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) {
  return Series(a, b);
}
inline TransferFunction operator+(const TransferFunction& a, const TransferFunction& b) {
  return Parallel(a, b);
}

}  // namespace locus
