// The characteristic quasi-polynomial D + K N e^(-sT) and Newton's method on it
// (quasi_polynomial.hpp).
#include "locus/delay/quasi_polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"

namespace locus {
namespace {

bool IsFinite(Complex z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag());
}

/// The options with the defaults for the fields <= 0; InputError when they are invalid.
QuasiPolynomialNewtonOptions Resolve(const QuasiPolynomialNewtonOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "QuasiPolynomialNewtonOptions"}, why);
  QuasiPolynomialNewtonOptions o = options;
  if (o.step_rel <= 0.0) o.step_rel = tol::kQuasiPolynomialNewtonStepRel;
  if (o.residual <= 0.0) o.residual = tol::kQuasiPolynomialResidual;
  if (o.max_iterations <= 0) o.max_iterations = tol::kQuasiPolynomialNewtonMaxIterations;
  return o;
}

/// Residual and acceptance of the last iterate.
void Finish(const QuasiPolynomial& q, const QuasiPolynomialNewtonOptions& o,
            QuasiPolynomialRootResult* r) {
  r->residual = q.Residual(r->s, r->gain);
  r->converged = r->step_converged && r->residual <= o.residual;
}

}  // namespace

bool QuasiPolynomialNewtonOptions::IsValid(std::string* why) const {
  if (!std::isfinite(step_rel) || step_rel >= 1.0) {
    if (why) *why = "step_rel must be finite and < 1 (<= 0 for the default)";
    return false;
  }
  if (!std::isfinite(residual)) {
    if (why) *why = "residual must be finite (<= 0 for the default)";
    return false;
  }
  return true;
}

QuasiPolynomial::QuasiPolynomial(Polynomial den, Polynomial num, double delay_s)
    : den_(std::move(den)), num_(std::move(num)), delay_s_(delay_s) {
  if (!std::isfinite(delay_s) || delay_s < 0.0) {
    throw InputError({.input = "delay_s", .text = locus::Format(delay_s, 17)},
                     "the delay must be a finite number of seconds >= 0");
  }
  dden_ = den_.Derivative();
  dnum_ = num_.Derivative();
}

QuasiPolynomial::QuasiPolynomial(const TransferFunction& g)
    : QuasiPolynomial(g.Den(), g.Num(), g.Delay()) {}

QuasiPolynomialValue QuasiPolynomial::Evaluate(Complex s, double gain) const {
  const Complex e = std::exp(-s * delay_s_);
  const Complex n = num_.Evaluate(s);
  QuasiPolynomialValue v;
  v.f_k = n * e;
  v.f = den_.Evaluate(s) + gain * v.f_k;
  v.f_s = dden_.Evaluate(s) + gain * e * (dnum_.Evaluate(s) - delay_s_ * n);
  return v;
}

double QuasiPolynomial::Residual(Complex s, double gain) const {
  const Complex e = std::exp(-s * delay_s_);
  return RelativeResidual(den_.Evaluate(s), gain * num_.Evaluate(s) * e);
}

bool NewtonStepConverged(Complex step, Complex s, double step_rel) {
  return std::abs(step) <= step_rel * std::max(std::abs(s), 1.0);
}

double RelativeResidual(Complex a, Complex b) {
  const double scale = std::abs(a) + std::abs(b);
  if (scale == 0.0) return 0.0;
  return std::abs(a + b) / scale;
}

QuasiPolynomialRootResult QuasiPolynomialRoot(const QuasiPolynomial& q, double gain, Complex start,
                                              const QuasiPolynomialNewtonOptions& options) {
  const QuasiPolynomialNewtonOptions o = Resolve(options);
  QuasiPolynomialRootResult r;
  r.gain = gain;
  Complex s = start;
  if (IsFinite(s) && std::isfinite(gain)) {
    for (int it = 1; it <= o.max_iterations; ++it) {
      const QuasiPolynomialValue v = q.Evaluate(s, gain);
      if (v.f_s == Complex(0.0, 0.0)) break;
      const Complex step = v.f / v.f_s;
      if (!IsFinite(step)) break;
      s -= step;
      r.iterations = it;
      if (NewtonStepConverged(step, s, o.step_rel)) {
        r.step_converged = true;
        break;
      }
    }
  }
  r.s = s;
  Finish(q, o, &r);
  return r;
}

QuasiPolynomialRootResult QuasiPolynomialRootAtFrequency(
    const QuasiPolynomial& q, double omega, double sigma_start, double gain_start,
    const QuasiPolynomialNewtonOptions& options) {
  const QuasiPolynomialNewtonOptions o = Resolve(options);
  QuasiPolynomialRootResult r;
  double sigma = sigma_start;
  double k = gain_start;
  if (std::isfinite(omega) && std::isfinite(sigma) && std::isfinite(k)) {
    for (int it = 1; it <= o.max_iterations; ++it) {
      const Complex s(sigma, omega);
      const QuasiPolynomialValue v = q.Evaluate(s, k);
      const double det = v.f_s.real() * v.f_k.imag() - v.f_k.real() * v.f_s.imag();
      if (det == 0.0 || !std::isfinite(det)) break;
      const double ds = -(v.f.real() * v.f_k.imag() - v.f_k.real() * v.f.imag()) / det;
      const double dk = -(v.f_s.real() * v.f.imag() - v.f.real() * v.f_s.imag()) / det;
      if (!std::isfinite(ds) || !std::isfinite(dk)) break;
      sigma += ds;
      k += dk;
      r.iterations = it;
      if (std::abs(ds) <= o.step_rel * std::abs(s) && std::abs(dk) <= o.step_rel * std::abs(k)) {
        r.step_converged = true;
        break;
      }
    }
  }
  r.s = Complex(sigma, omega);
  r.gain = k;
  Finish(q, o, &r);
  return r;
}

QuasiPolynomialRootResult QuasiPolynomialRootAtAbscissa(
    const QuasiPolynomial& q, double sigma, double omega_start, double gain_start,
    const QuasiPolynomialNewtonOptions& options) {
  const QuasiPolynomialNewtonOptions o = Resolve(options);
  QuasiPolynomialRootResult r;
  double omega = omega_start;
  double k = gain_start;
  if (std::isfinite(omega) && std::isfinite(sigma) && std::isfinite(k)) {
    for (int it = 1; it <= o.max_iterations; ++it) {
      const Complex s(sigma, omega);
      const QuasiPolynomialValue v = q.Evaluate(s, k);
      const Complex f_w = Complex(0.0, 1.0) * v.f_s;  // dF/domega
      const double det = f_w.real() * v.f_k.imag() - v.f_k.real() * f_w.imag();
      if (det == 0.0 || !std::isfinite(det)) break;
      const double dw = -(v.f.real() * v.f_k.imag() - v.f_k.real() * v.f.imag()) / det;
      const double dk = -(f_w.real() * v.f.imag() - v.f.real() * f_w.imag()) / det;
      if (!std::isfinite(dw) || !std::isfinite(dk)) break;
      omega += dw;
      k += dk;
      r.iterations = it;
      if (std::abs(dw) <= o.step_rel * std::max(std::abs(s), 1.0) &&
          std::abs(dk) <= o.step_rel * std::abs(k)) {
        r.step_converged = true;
        break;
      }
    }
  }
  r.s = Complex(sigma, omega);
  r.gain = k;
  Finish(q, o, &r);
  return r;
}

}  // namespace locus
