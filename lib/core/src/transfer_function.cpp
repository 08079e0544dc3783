#include "locus/core/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/detail/complex_log.hpp"
#include "locus/core/detail/vector_math.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/core/tolerances.hpp"

namespace locus {

namespace {

void RequireDelay(double delay_s, const char* what) {
  if (!std::isfinite(delay_s) || delay_s < 0.0) {
    throw InputError({.input = what, .text = locus::Format(delay_s)},
                     "a delay must be a finite number of seconds >= 0");
  }
  if (!limits::DelayInLimits(delay_s)) {
    throw InputError({.input = what, .text = locus::Format(delay_s)}, limits::DelayLimitMessage());
  }
}

std::vector<Complex> RootsOrThrow(const Polynomial& p, const RootsOptions& options, bool* ok) {
  if (p.IsZero()) return {};
  const RootsResult r = p.Roots(options);
  if (!r.converged && ok) *ok = false;
  return r.All();
}

}  // namespace

TransferFunction::TransferFunction() : num_(), den_(Polynomial::Constant(1.0)) {}

TransferFunction::TransferFunction(Polynomial num, Polynomial den, double delay_s)
    : num_(std::move(num)), den_(std::move(den)), delay_s_(delay_s) {
  if (den_.IsZero()) throw InputError({.input = "transfer function"}, "the denominator is zero");
  RequireDelay(delay_s, "transfer function delay");
}

TransferFunction TransferFunction::Gain(double k) {
  return TransferFunction(Polynomial::Constant(k), Polynomial::Constant(1.0));
}

TransferFunction TransferFunction::FromZpk(const std::vector<Complex>& zeros,
                                           const std::vector<Complex>& poles, double gain,
                                           double delay_s) {
  return TransferFunction(Polynomial::FromRoots(zeros, gain), Polynomial::FromRoots(poles),
                          delay_s);
}

double TransferFunction::ZpkGain() const {
  return num_.IsZero() ? 0.0 : num_.Leading() / den_.Leading();
}

double TransferFunction::DcGain() const {
  const double n0 = num_[0];
  const double d0 = den_[0];
  if (d0 == 0.0) {
    if (num_.IsZero()) return 0.0;
    // Count the order of the zero/pole at the origin.
    if (num_.LowestPower() >= den_.LowestPower()) {
      return num_[den_.LowestPower()] / den_[den_.LowestPower()] *
             (num_.LowestPower() > den_.LowestPower() ? 0.0 : 1.0);
    }
    return std::copysign(std::numeric_limits<double>::infinity(),
                         num_[num_.LowestPower()] / den_[den_.LowestPower()]);
  }
  return n0 / d0;
}

Zpk TransferFunction::ToZpk(const RootsOptions& options) const {
  Zpk z;
  z.zeros = RootsOrThrow(num_, options, &z.converged);
  z.poles = RootsOrThrow(den_, options, &z.converged);
  z.gain = ZpkGain();
  z.delay_s = delay_s_;
  return z;
}

std::vector<Complex> TransferFunction::Poles(const RootsOptions& options) const {
  return RootsOrThrow(den_, options, nullptr);
}

std::vector<Complex> TransferFunction::Zeros(const RootsOptions& options) const {
  return RootsOrThrow(num_, options, nullptr);
}

int TransferFunction::RelativeDegree() const {
  if (num_.IsZero()) return den_.Degree() + 1;
  return den_.Degree() - num_.Degree();
}

void TransferFunction::RequireProper(const std::string& what) const {
  if (!IsProper()) {
    throw InputError({.input = what, .text = ToString()},
                     "the transfer function is improper (numerator degree " +
                         std::to_string(num_.Degree()) + " > denominator degree " +
                         std::to_string(den_.Degree()) + ")");
  }
}

Complex TransferFunction::EvaluateRational(Complex s) const {
  if (num_.IsZero()) return 0.0;
  const ScaledValue n = num_.EvaluateScaled(s);
  const ScaledValue d = den_.EvaluateScaled(s);
  Complex ratio = n.mantissa / d.mantissa;
  const int power = n.power - d.power;
  if (power != 0) ratio *= std::pow(s, power);
  return ratio;
}

Complex TransferFunction::LogEvaluate(Complex s) const {
  if (num_.IsZero()) return Complex(-std::numeric_limits<double>::infinity(), 0.0);
  const ScaledValue n = num_.EvaluateScaled(s);
  const ScaledValue d = den_.EvaluateScaled(s);
  Complex log_ratio = detail::SafeLog(detail::SafeQuotient(n.mantissa, d.mantissa));
  const int power = n.power - d.power;
  if (power != 0) log_ratio += static_cast<double>(power) * detail::SafeLog(s);
  // Principal argument of the rational part, then the delay's exact phase and gain.
  if (std::abs(log_ratio.imag()) > std::numbers::pi) {
    log_ratio = Complex(log_ratio.real(), detail::Remainder2Pi(log_ratio.imag()));
  }
  return log_ratio - delay_s_ * s;
}

Complex TransferFunction::Evaluate(Complex s) const {
  const Complex r = EvaluateRational(s);
  if (delay_s_ == 0.0) return r;
  return r * std::exp(-delay_s_ * s);
}

Complex TransferFunction::FrequencyResponse(double omega_rad_s) const {
  const Complex r = EvaluateRational(Complex(0.0, omega_rad_s));
  if (delay_s_ == 0.0) return r;
  const double phase = -delay_s_ * omega_rad_s;
  return r * Complex(std::cos(phase), std::sin(phase));
}

TransferFunction TransferFunction::WithDelay(double delay_s) const {
  return TransferFunction(num_, den_, delay_s);
}

TransferFunction TransferFunction::Scaled(double k) const {
  return TransferFunction(k * num_, den_, delay_s_);
}

TransferFunction TransferFunction::Minimal(double tolerance,
                                           std::vector<Complex>* cancelled) const {
  if (tolerance <= 0.0) tolerance = tol::kPoleZeroCancel;
  if (num_.IsZero()) return TransferFunction(Polynomial(), Polynomial::Constant(1.0), delay_s_);
  std::vector<Complex> zeros = Zeros();
  std::vector<Complex> poles = Poles();
  std::vector<Complex> removed;
  for (std::size_t i = 0; i < zeros.size();) {
    std::size_t best = poles.size();
    double best_d = 0.0;
    for (std::size_t j = 0; j < poles.size(); ++j) {
      const double d = std::abs(zeros[i] - poles[j]);
      if (best == poles.size() || d < best_d) {
        best = j;
        best_d = d;
      }
    }
    const double scale =
        std::max({1.0, std::abs(zeros[i]), best < poles.size() ? std::abs(poles[best]) : 0.0});
    // Conjugate pairs are cancelled together (the upper member decides), real roots alone.
    if (best < poles.size() && best_d <= tolerance * scale && zeros[i].imag() >= 0.0) {
      const Complex z = zeros[i];
      removed.push_back(0.5 * (z + poles[best]));
      zeros.erase(zeros.begin() + static_cast<long>(i));
      poles.erase(poles.begin() + static_cast<long>(best));
      if (z.imag() > 0.0) {
        // remove the conjugates too
        auto zc = std::min_element(zeros.begin(), zeros.end(), [&](Complex a, Complex b) {
          return std::abs(a - std::conj(z)) < std::abs(b - std::conj(z));
        });
        auto pc = std::min_element(poles.begin(), poles.end(), [&](Complex a, Complex b) {
          return std::abs(a - std::conj(z)) < std::abs(b - std::conj(z));
        });
        if (zc != zeros.end() && pc != poles.end()) {
          removed.push_back(std::conj(removed.back()));
          zeros.erase(zc);
          poles.erase(pc);
        }
      }
      i = 0;  // indices shifted; restart the scan
      continue;
    }
    ++i;
  }
  if (cancelled) *cancelled = removed;
  if (removed.empty()) return *this;
  return TransferFunction(Polynomial::FromRoots(zeros, num_.Leading()),
                          Polynomial::FromRoots(poles, den_.Leading()), delay_s_);
}

std::string TransferFunction::ToString() const {
  std::string out = "(" + num_.ToString() + ")/(" + den_.ToString() + ")";
  if (delay_s_ > 0.0) out += "*exp(-" + locus::Format(delay_s_) + "*s)";
  return out;
}

TransferFunction Series(const TransferFunction& a, const TransferFunction& b) {
  return TransferFunction(a.Num() * b.Num(), a.Den() * b.Den(), a.Delay() + b.Delay());
}

TransferFunction Parallel(const TransferFunction& a, const TransferFunction& b) {
  if (a.Delay() != b.Delay() && !a.Num().IsZero() && !b.Num().IsZero()) {
    throw InputError(
        {.input = "parallel connection",
         .text = locus::Format(a.Delay()) + " s and " + locus::Format(b.Delay()) + " s"},
        "a sum of terms with different delays is not a rational function times one "
        "input delay; substitute Pade approximants first");
  }
  const double delay = a.Num().IsZero() ? b.Delay() : a.Delay();
  if (a.Den() == b.Den()) return TransferFunction(a.Num() + b.Num(), a.Den(), delay);
  return TransferFunction(a.Num() * b.Den() + b.Num() * a.Den(), a.Den() * b.Den(), delay);
}

TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h, int sign) {
  if (sign != 1 && sign != -1) {
    throw InputError({.input = "feedback sign", .text = std::to_string(sign)}, "must be -1 or +1");
  }
  if (g.HasDelay() || h.HasDelay()) {
    throw InputError(
        {.input = "feedback loop",
         .text = "delays " + locus::Format(g.Delay()) + " s, " + locus::Format(h.Delay()) + " s"},
        "a delay inside a feedback loop gives a quasi-polynomial closed loop; "
        "substitute a Pade approximant first");
  }
  const double s = static_cast<double>(sign);
  Polynomial den = g.Den() * h.Den() - s * (g.Num() * h.Num());
  if (den.IsZero()) {
    throw InputError({.input = "feedback loop"}, "1 - sign*G*H is identically zero");
  }
  return TransferFunction(g.Num() * h.Den(), std::move(den));
}

TransferFunction Inverse(const TransferFunction& g) {
  if (g.HasDelay()) {
    throw InputError({.input = "inverse", .text = locus::Format(g.Delay()) + " s"},
                     "the inverse of a delay is an advance and cannot be formed");
  }
  if (g.Num().IsZero()) throw InputError({.input = "inverse"}, "the inverse of 0 does not exist");
  return TransferFunction(g.Den(), g.Num());
}

}  // namespace locus
