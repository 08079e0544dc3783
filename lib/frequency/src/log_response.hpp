// ln L(j w) for the frequency analyses' inner loops (the crossing search's nodes and Newton steps,
// FrequencyEvaluator::LogMagnitude and PhaseRad): TransferFunction::LogEvaluate(Complex(0, w))
// to rounding (a few ulp apart, not bit for bit), for less. On the imaginary axis a real
// polynomial splits into its even and odd parts, each a real polynomial in -w^2:
//   N(j w) = E(-w^2) + j w O(-w^2)                            (w <= 1),
//   N(j w) = (j w)^n [E'(-1/w^2) - j O'(-1/w^2) / w]           (w > 1, the reversed polynomial
//                                                             in 1/(j w), as EvaluateScaled: no
//                                                             overflow at high degree),
// so a Horner pass costs one real multiply-add per coefficient where the complex one costs four
// multiplications and three additions; ln|L| = ln(|N|^2 / |D|^2 w^(2 (n - m))) / 2 takes one
// logarithm (two when that product would leave the normal range), and arg L = atan2 of
// N conj(D) plus (n - m) pi/2 (the principal value, as LogEvaluate's) minus w T. The magnitude
// and the phase are computed separately, each only when asked for (JwResponse). Where a part's
// squared modulus is not a normal double (a zero of N or D on the axis, extreme coefficients),
// LogEvaluate itself gives the value.
#pragma once

#include "locus/core/transfer_function.hpp"

namespace locus::detail {

/// N(j w) and D(j w) of a loop in real arithmetic (see above), with ln|L| and arg L from them on
/// demand: LogEvaluate(Complex(0, w)) to rounding.
class JwResponse {
 public:
  JwResponse() = default;  ///< no value: assign one before use
  JwResponse(const TransferFunction& loop, double w);
  /// ln|L(j w)| (-inf when N = 0).
  double LogMagnitude() const;
  /// The principal phase of the rational part minus w T.
  double Phase() const;

 private:
  const TransferFunction* loop_ = nullptr;
  double w_ = 0.0;
  bool fast_ = false;  // the parts below are valid; else LogEvaluate
  double nr_ = 0.0, ni_ = 0.0, dr_ = 0.0, di_ = 0.0;
  double n2_ = 0.0, d2_ = 0.0;  // |N|^2, |D|^2 (of the reversed polynomials for w > 1)
  int power_ = 0;               // deg N - deg D for w > 1, else 0
};

/// (ln|L(j w)|, principal phase of the rational part minus w T): LogEvaluate(Complex(0, w)) to
/// rounding (-inf when N = 0).
Complex LogResponseAtJw(const TransferFunction& loop, double w);

}  // namespace locus::detail
