// Pade approximants of the delay exp(-T s).
//
// The [M/N] approximant in the scaled variable x = s T is P_M(-x) / P_N(x) with
//   P_N(x) = sum_{k=0..N} c_{N,M,k} x^k,   c_k = (M+N-k)! N! / ((M+N)! k! (N-k)!)
// (and P_M with N and M exchanged). Its poles are the roots of P_N(x) divided by T. The
// coefficients are formed in x, where they are exact rationals of moderate size; the poles are
// found in x by companion eigenvalues and then polished by Newton's method in extended precision
// (__float128 where the compiler has it, else long double) on the exactly-formed coefficients,
// so that order 30 keeps poles and zeros to tol::kPadeRootAccuracy relative. Orders above
// tol::kPadeMaxOrder are refused (InputError): their roots cannot be certified.
#pragma once

#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {

struct PadeOptions {
  /// The accurate band is where the phase error stays below this (tol::kPadePhaseErrorDeg).
  double phase_error_deg = tol::kPadePhaseErrorDeg;
  bool IsValid(std::string* why) const;
};

struct PadeApproximant {
  double delay_s = 0.0;
  int num_order = 0;  ///< M
  int den_order = 0;  ///< N
  /// Numerator and denominator in s (ascending storage), denominator constant term 1.
  Polynomial num;
  Polynomial den;
  std::vector<Complex> zeros;  ///< in s, rad/s; accurate to tol::kPadeRootAccuracy relative
  std::vector<Complex> poles;
  /// Largest omega (rad/s) up to which |arg R(j omega) + omega T| <= phase_error_deg and, for
  /// M != N, the magnitude error stays below the same fraction (1 deg ~ 1.75%). Infinite for T=0.
  double band_rad_s = 0.0;
  double phase_error_deg = tol::kPadePhaseErrorDeg;
  TransferFunction AsTransferFunction() const;
};

/// [N/N] approximant of exp(-delay_s s); N >= 1. Throws InputError for delay < 0, non-finite
/// delay, N < 1 or N > tol::kPadeMaxOrder. T = 0 gives the exact 1 (num = den = 1).
/// Also InputError (naming delay_s) when a coefficient c_k T^k of the polynomials in s falls
/// outside the normal double range (a tiny delay at a high order, or a huge delay), and
/// NumericalError if the roots cannot be certified (not observed for any order <= 40).
PadeApproximant Pade(double delay_s, int order, const PadeOptions& options = {});
/// [M/N] approximant; M >= 0, N >= 1.
PadeApproximant Pade(double delay_s, int num_order, int den_order, const PadeOptions& options = {});

/// G with its input delay replaced by the [N/N] approximant (G itself when delay-free).
TransferFunction SubstitutePade(const TransferFunction& g, int order);

}  // namespace locus
