// Pade approximants of exp(-T s): validation, the polynomials in s, poles and zeros from the
// certified roots in x = s T, the accurate band (the extended-precision work is in
// pade_extended.cpp), and the substitution of a model's delay.
#include "locus/delay/pade.hpp"

#include <cfloat>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/delay/tolerances.hpp"
#include "pade_extended.hpp"

namespace locus {

namespace {

// A phase-error bound above this makes "accurate band" meaningless (the approximant may be off
// by a quarter turn); IsValid refuses it.
constexpr double kMaxPhaseErrorDeg = 90.0;

void CheckOrder(int order, int lowest, const char* input) {
  if (order < lowest || order > tol::kPadeMaxOrder) {
    throw InputError({.input = input, .text = std::to_string(order)},
                     "the order must be an integer from " + std::to_string(lowest) + " to " +
                         std::to_string(tol::kPadeMaxOrder) +
                         " (higher orders cannot be computed to the certified accuracy)");
  }
}

Polynomial ScaledPolynomial(int n, int m, double t, double delay_s, const char* which) {
  std::vector<double> c = detail::PadeCoefficientsScaled(n, m, t);
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!std::isfinite(c[k]) || std::abs(c[k]) < DBL_MIN) {
      throw InputError({.input = "delay_s", .text = locus::Format(delay_s, 17)},
                       std::string("the ") + which + " coefficient of s^" + std::to_string(k) +
                           " of the order-" + std::to_string(n) +
                           " Pade approximant is outside the range of double precision for "
                           "this delay; use a lower order or change the time unit");
    }
  }
  return Polynomial::FromAscending(std::move(c));
}

void RequireAccuracy(const detail::PadeRoots& roots, int n, int m) {
  // Rounding to double and the division by T add two roundings of 2^-53 each.
  const double total = roots.relative_error_bound + 2.0 * tol::kEps;
  if (!(total <= tol::kPadeRootAccuracy)) {
    throw NumericalError(
        "Pade polynomial of order " + std::to_string(n) + " (other order " + std::to_string(m) +
        "): roots certified only to " + locus::Format(total, 3) +
        " relative, above tol::kPadeRootAccuracy = " + locus::Format(tol::kPadeRootAccuracy, 3));
  }
}

PadeApproximant MakePade(double delay_s, int num_order, int den_order, const PadeOptions& options,
                         const char* den_input) {
  if (!std::isfinite(delay_s) || delay_s < 0.0) {
    throw InputError({.input = "delay_s", .text = locus::Format(delay_s, 17)},
                     "the delay must be a finite number of seconds >= 0");
  }
  CheckOrder(den_order, 1, den_input);
  CheckOrder(num_order, 0, "num_order");
  std::string why;
  if (!options.IsValid(&why)) {
    throw InputError({.input = "PadeOptions",
                      .key = "phase_error_deg",
                      .text = locus::Format(options.phase_error_deg, 17)},
                     why);
  }
  PadeApproximant out;
  out.delay_s = delay_s;
  out.num_order = num_order;
  out.den_order = den_order;
  out.phase_error_deg =
      options.phase_error_deg > 0.0 ? options.phase_error_deg : tol::kPadePhaseErrorDeg;
  if (delay_s == 0.0) {
    out.num = Polynomial::Constant(1.0);
    out.den = Polynomial::Constant(1.0);
    out.band_rad_s = std::numeric_limits<double>::infinity();
    return out;
  }
  const int n = den_order;
  const int m = num_order;
  out.den = ScaledPolynomial(n, m, delay_s, delay_s, "denominator");
  out.num = ScaledPolynomial(m, n, -delay_s, delay_s, "numerator");

  const detail::PadeRoots den_roots = detail::CertifiedPadeRoots(n, m);
  RequireAccuracy(den_roots, n, m);
  detail::PadeRoots num_roots;
  if (m == n) {
    num_roots = den_roots;
  } else if (m > 0) {
    num_roots = detail::CertifiedPadeRoots(m, n);
    RequireAccuracy(num_roots, m, n);
  }
  const long double t = delay_s;
  for (const auto& r : den_roots.roots) {
    out.poles.emplace_back(static_cast<double>(r.real() / t), static_cast<double>(r.imag() / t));
  }
  // The zeros are the roots of P_M(-x): -r for each root r of P_M; -conj(r) lists the same set
  // with the upper member of each pair first.
  for (const auto& r : num_roots.roots) {
    out.zeros.emplace_back(static_cast<double>(-r.real() / t), static_cast<double>(r.imag() / t));
  }
  // The polynomials carry the factors of these roots (certified to tol::kPadeRootAccuracy):
  // Roots() on them, or on a product with them (SubstitutePade), gives these roots in closed
  // form from each real quadratic instead of rooting the expanded coefficients.
  out.den = out.den.WithFactorsOf(Polynomial::FromRoots(out.poles));
  if (m > 0) out.num = out.num.WithFactorsOf(Polynomial::FromRoots(out.zeros));
  out.band_rad_s =
      detail::AccurateBandX(m, n, out.phase_error_deg * std::numbers::pi / 180) / delay_s;
  return out;
}

}  // namespace

bool PadeOptions::IsValid(std::string* why) const {
  if (!std::isfinite(phase_error_deg)) {
    if (why) *why = "phase_error_deg must be a finite number of degrees (<= 0 for the default)";
    return false;
  }
  if (phase_error_deg > kMaxPhaseErrorDeg) {
    if (why) *why = "phase_error_deg must be at most 90 degrees";
    return false;
  }
  return true;
}

TransferFunction PadeApproximant::AsTransferFunction() const {
  return TransferFunction(num, den, 0.0);
}

PadeApproximant Pade(double delay_s, int order, const PadeOptions& options) {
  return MakePade(delay_s, order, order, options, "order");
}

PadeApproximant Pade(double delay_s, int num_order, int den_order, const PadeOptions& options) {
  return MakePade(delay_s, num_order, den_order, options, "den_order");
}

TransferFunction SubstitutePade(const TransferFunction& g, int order) {
  if (!g.HasDelay()) return g;
  const PadeApproximant pade = Pade(g.Delay(), order);
  return TransferFunction(g.Num() * pade.num, g.Den() * pade.den, 0.0);
}

}  // namespace locus
