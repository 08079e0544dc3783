// Sums of rational terms with different input delays, over one common denominator:
//
//   G(s) = [ N_1(s) exp(-T_1 s) + N_2(s) exp(-T_2 s) + ... + N_m(s) exp(-T_m s) ] / D(s)
//
// with 0 <= T_1 < T_2 < ... < T_m (seconds). A TransferFunction holds one input delay; a sum of
// paths with different delays (Hess's visual path Y_v = (1 - P1) K_e + P1 K_edot s exp(-tau1 s)
// in series with the central delay exp(-tau0 s)) is a quasi-polynomial over a polynomial and is
// not a TransferFunction. DelaySum holds it exactly, evaluates it exactly at any s (s = j omega
// for frequency responses), and converts it to a rational TransferFunction by replacing each
// delay with a Pade approximant.
//
// Invariants (kept by every constructor and operation): the delays are distinct and sorted
// ascending, no numerator is the zero polynomial (a zero term is dropped), terms with equal
// delays are merged (their numerators added). Delays are equal when they differ by at most
// tol::kDelayMatch relative to the larger (the rounding of delay sums, as in the expression
// parser: 0.1 + 0.2 and 0.3); the smaller delay is kept. The common denominator D is kept as given:
// products multiply denominators, and a sum of two DelaySums whose denominators are not exactly
// equal uses D_a D_b (no polynomial gcd is attempted; CancelCommonPowersOfS removes exact factors
// s^m only).
#pragma once

#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {

/// One numerator N_i(s) and its delay T_i (seconds) in a DelaySum.
struct DelayedNumerator {
  Polynomial num;
  double delay_s = 0.0;
};

class DelaySum {
 public:
  /// G = 0 (no terms, denominator 1).
  DelaySum();
  /// The single-delay function N/D exp(-T s) as a one-term sum (no term when N = 0).
  explicit DelaySum(const TransferFunction& g);
  /// [sum_i N_i exp(-T_i s)] / D. Throws InputError when D is the zero polynomial or a delay is
  /// negative or not finite. Terms are sorted, merged and zero terms dropped (see above).
  DelaySum(std::vector<DelayedNumerator> numerators, Polynomial den);

  /// The numerators with their delays: sorted by delay, distinct delays, none zero.
  const std::vector<DelayedNumerator>& Numerators() const { return numerators_; }
  const Polynomial& Den() const { return den_; }
  /// Term i as the TransferFunction N_i / D exp(-T_i s) (same order as Numerators()).
  const std::vector<TransferFunction>& Terms() const { return terms_; }
  std::size_t TermCount() const { return numerators_.size(); }
  /// The distinct delays T_1 < ... < T_m.
  std::vector<double> Delays() const;
  bool IsZero() const { return numerators_.empty(); }
  /// At most one distinct delay: the sum is one TransferFunction (see ToTransferFunction).
  bool HasSingleDelay() const { return numerators_.size() <= 1; }
  /// The smallest delay T_1 (0 for G = 0): the factor exp(-T_1 s) common to every term.
  double CommonDelay() const;

  /// G(s) exactly, delays included: sum of the terms' TransferFunction::Evaluate (which is
  /// scaled against overflow at large |s|).
  Complex Evaluate(Complex s) const;
  /// G(j omega), omega in rad/s.
  Complex FrequencyResponse(double omega_rad_s) const;

  /// The sum as N/D exp(-T s) when HasSingleDelay(); throws InputError otherwise (two delays in
  /// parallel are not one input delay: use ToPade or ToPadeKeepingCommonDelay).
  TransferFunction ToTransferFunction() const;
  /// Rational approximation: every delay T_i > 0 replaced by its [order/order] Pade approximant
  /// R_i = P_i/Q_i (locus::Pade), over the common denominator D * prod_i Q_i:
  ///   num = sum_i N_i P_i prod_{j != i} Q_j,   den = D prod_j Q_j.
  /// Each term's total delay T_i gets one approximant (not a product of approximants of its
  /// parts). The result is delay-free. Throws InputError for order < 1 or above
  /// tol::kPadeMaxOrder. Accuracy: that of the approximant of the largest delay T_m, i.e. good
  /// for omega well inside the band of Pade(T_m, order) (PadeApproximant::band_rad_s).
  TransferFunction ToPade(int order) const;
  /// exp(-T_1 s) kept exact as the input delay of the result, the relative delays T_i - T_1 > 0
  /// replaced by [order/order] Pade approximants as in ToPade. Exact when HasSingleDelay().
  TransferFunction ToPadeKeepingCommonDelay(int order) const;

  /// k * G (k = 0 gives G = 0).
  DelaySum Scaled(double k) const;
  /// Removes s^m from D and from every N_i, m the largest power dividing all of them exactly
  /// (Polynomial::LowestPower: exact zero coefficients only). Exact; cancels nothing else.
  /// *cancelled (when given) receives m.
  DelaySum CancelCommonPowersOfS(int* cancelled = nullptr) const;
  /// The terms' TransferFunction::ToString joined by " + " ("0" for G = 0).
  std::string ToString() const;

  friend DelaySum operator+(const DelaySum& a, const DelaySum& b);
  /// Series connection: N_i N_g, delays T_i + T_g, denominator D D_g.
  friend DelaySum operator*(const DelaySum& a, const TransferFunction& g);
  friend DelaySum operator*(const TransferFunction& g, const DelaySum& a) { return a * g; }
  /// Product of two sums: every pair of terms, delays added, denominators multiplied.
  friend DelaySum operator*(const DelaySum& a, const DelaySum& b);

 private:
  void Normalize();  // sort, merge equal delays, drop zero numerators, rebuild terms_
  TransferFunction PadeOfRelativeDelays(int order, double common_delay_s) const;

  std::vector<DelayedNumerator> numerators_;
  Polynomial den_;
  std::vector<TransferFunction> terms_;
};

}  // namespace locus
