// Polynomial arithmetic, evaluation and trimming. Root finding is in polynomial_roots.cpp.
#include "locus/core/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"

namespace locus {

namespace {

void RequireFinite(const std::vector<double>& a, const char* what) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(a[k])) {
      throw InputError({.input = what, .position = k, .text = std::to_string(a[k])},
                       "polynomial coefficients must be finite numbers");
    }
  }
}

// Sum or difference of coefficient vectors, with cancellation noise set to exactly zero.
std::vector<double> AddCoefficients(const std::vector<double>& p, const std::vector<double>& q,
                                    double sign) {
  std::vector<double> c(std::max(p.size(), q.size()), 0.0);
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double x = k < p.size() ? p[k] : 0.0;
    const double y = k < q.size() ? sign * q[k] : 0.0;
    const double sum = x + y;
    c[k] = std::abs(sum) <= tol::kCancellation * (std::abs(x) + std::abs(y)) ? 0.0 : sum;
  }
  return c;
}

}  // namespace

Complex ScaledValue::Value(Complex s) const {
  if (power == 0) return mantissa;
  return mantissa * std::pow(s, power);
}

Polynomial::Polynomial(std::vector<double> a) : a_(std::move(a)) {
  Normalize();
}

void Polynomial::Normalize() {
  while (!a_.empty() && a_.back() == 0.0) a_.pop_back();
}

Polynomial Polynomial::FromAscending(std::vector<double> ascending) {
  RequireFinite(ascending, "polynomial coefficients (ascending)");
  return Polynomial(std::move(ascending));
}

Polynomial Polynomial::FromDescending(std::span<const double> descending) {
  std::vector<double> a(descending.rbegin(), descending.rend());
  RequireFinite(a, "polynomial coefficients (descending)");
  return Polynomial(std::move(a));
}

Polynomial Polynomial::Constant(double c) {
  return FromAscending({c});
}

Polynomial Polynomial::S() {
  return Polynomial(std::vector<double>{0.0, 1.0});
}

Polynomial Polynomial::FromRoots(std::span<const Complex> roots, double leading) {
  if (!std::isfinite(leading)) {
    throw InputError({.input = "leading coefficient", .text = std::to_string(leading)},
                     "must be finite");
  }
  std::vector<bool> used(roots.size(), false);
  auto factors = std::make_shared<std::vector<Polynomial>>();
  factors->reserve(roots.size());
  Polynomial p = Constant(leading);
  for (std::size_t i = 0; i < roots.size(); ++i) {
    if (used[i]) continue;
    const Complex r = roots[i];
    if (!std::isfinite(r.real()) || !std::isfinite(r.imag())) {
      throw InputError({.input = "roots", .position = i}, "roots must be finite");
    }
    used[i] = true;
    if (r.imag() == 0.0) {
      factors->push_back(Polynomial(std::vector<double>{-r.real(), 1.0}));
      p.factors_.reset();
      p = p * factors->back();
      continue;
    }
    // Find the conjugate partner.
    std::size_t best = roots.size();
    double best_dist = 0.0;
    for (std::size_t j = i + 1; j < roots.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(roots[j] - std::conj(r));
      if (best == roots.size() || d < best_dist) {
        best = j;
        best_dist = d;
      }
    }
    if (best == roots.size() || best_dist > 1e-12 * std::abs(r)) {
      throw InputError({.input = "roots",
                        .position = i,
                        .text = std::to_string(r.real()) + (r.imag() < 0 ? "" : "+") +
                                std::to_string(r.imag()) + "j"},
                       "a complex root needs its conjugate for real coefficients");
    }
    used[best] = true;
    const double re = 0.5 * (r.real() + roots[best].real());
    const double im = 0.5 * (std::abs(r.imag()) + std::abs(roots[best].imag()));
    factors->push_back(Polynomial(std::vector<double>{re * re + im * im, -2.0 * re, 1.0}));
    p.factors_.reset();
    p = p * factors->back();
  }
  // The factors, attached once (operator* would copy the growing list at every step).
  p.factors_.reset();
  if (factors->size() >= 2 && !p.IsZero()) p.factors_ = std::move(factors);
  return p;
}

std::vector<double> Polynomial::Descending() const {
  return {a_.rbegin(), a_.rend()};
}

double Polynomial::operator[](int k) const {
  return (k < 0 || k >= static_cast<int>(a_.size())) ? 0.0 : a_[static_cast<std::size_t>(k)];
}

int Polynomial::LowestPower() const {
  int k = 0;
  while (k < static_cast<int>(a_.size()) && a_[static_cast<std::size_t>(k)] == 0.0) ++k;
  return k;
}

Polynomial operator+(const Polynomial& p, const Polynomial& q) {
  return Polynomial(AddCoefficients(p.a_, q.a_, 1.0));
}

Polynomial operator-(const Polynomial& p, const Polynomial& q) {
  return Polynomial(AddCoefficients(p.a_, q.a_, -1.0));
}

Polynomial operator-(const Polynomial& p) {
  return -1.0 * p;
}

Polynomial operator*(const Polynomial& p, const Polynomial& q) {
  if (p.IsZero() || q.IsZero()) return {};
  std::vector<double> c(p.a_.size() + q.a_.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.a_.size(); ++i) {
    for (std::size_t j = 0; j < q.a_.size(); ++j) c[i + j] += p.a_[i] * q.a_[j];
  }
  Polynomial r(std::move(c));
  if (p.Degree() >= 1 && q.Degree() >= 1) {
    auto factors = std::make_shared<std::vector<Polynomial>>();
    factors->reserve(static_cast<std::size_t>(p.FactorCount() + q.FactorCount() + 2));
    Polynomial::AppendFactors(p, factors.get());
    Polynomial::AppendFactors(q, factors.get());
    r.factors_ = std::move(factors);
  } else {
    // A constant times a polynomial: the roots, and so the factors, are the other operand's.
    r.factors_ = p.Degree() >= 1 ? p.factors_ : q.factors_;
  }
  return r;
}

Polynomial Polynomial::WithFactorsOf(const Polynomial& factored) const {
  if (factored.Degree() != Degree()) {
    throw InputError(
        {.input = "factored", .text = "degree " + std::to_string(factored.Degree())},
        "the factorisation must have the polynomial's degree " + std::to_string(Degree()));
  }
  Polynomial r = *this;
  r.factors_ = factored.factors_;
  return r;
}

void Polynomial::AppendFactors(const Polynomial& x, std::vector<Polynomial>* out) {
  if (x.factors_) {
    out->insert(out->end(), x.factors_->begin(), x.factors_->end());
  } else if (x.Degree() >= 1) {
    out->push_back(x);
  }
}

Polynomial operator*(double c, const Polynomial& p) {
  if (!std::isfinite(c)) throw InputError({.input = "scalar factor"}, "must be finite");
  std::vector<double> a = p.a_;
  for (double& x : a) x *= c;
  Polynomial r(std::move(a));
  if (c != 0.0) r.factors_ = p.factors_;
  return r;
}

Polynomial Polynomial::Pow(int k) const {
  LOCUS_ASSERT(k >= 0, "Polynomial::Pow needs k >= 0");
  Polynomial result = Constant(1.0);
  Polynomial base = *this;
  while (k > 0) {
    if (k & 1) result = result * base;
    k >>= 1;
    if (k > 0) base = base * base;
  }
  return result;
}

Polynomial::DivMod Polynomial::Divide(const Polynomial& d) const {
  if (d.IsZero()) throw InputError({.input = "divisor"}, "division by the zero polynomial");
  if (Degree() < d.Degree()) return {Polynomial(), *this};
  std::vector<double> r = a_;
  const std::size_t n = a_.size();
  const std::size_t m = d.a_.size();
  std::vector<double> q(n - m + 1, 0.0);
  for (std::size_t k = n - m + 1; k-- > 0;) {
    const double c = r[k + m - 1] / d.a_.back();
    q[k] = c;
    for (std::size_t j = 0; j < m; ++j) r[k + j] -= c * d.a_[j];
    r[k + m - 1] = 0.0;
  }
  r.resize(m - 1);
  return {Polynomial(std::move(q)), Polynomial(std::move(r))};
}

Polynomial Polynomial::Derivative(int order) const {
  LOCUS_ASSERT(order >= 0, "Polynomial::Derivative needs order >= 0");
  std::vector<double> a = a_;
  for (int o = 0; o < order && !a.empty(); ++o) {
    for (std::size_t k = 1; k < a.size(); ++k) a[k - 1] = static_cast<double>(k) * a[k];
    a.pop_back();
  }
  return Polynomial(std::move(a));
}

Polynomial Polynomial::Scaled(double a) const {
  std::vector<double> c = a_;
  double f = 1.0;
  for (double& x : c) {
    x *= f;
    f *= a;
  }
  return Polynomial(std::move(c));
}

Polynomial Polynomial::Reversed() const {
  return Polynomial(std::vector<double>(a_.rbegin(), a_.rend()));
}

double Polynomial::Evaluate(double s) const {
  double v = 0.0;
  for (std::size_t k = a_.size(); k-- > 0;) v = v * s + a_[k];
  return v;
}

namespace {

// Horner's sum_k c[k * stride] x^(count - 1 - k) over count coefficients, in real arithmetic:
// std::complex's product tests each result for NaN (and calls __muldc3 when it is one), which
// doubles the cost of the loop. A finite result had finite products all along, which are then
// exactly std::complex's; a non-finite one is recomputed with std::complex (its infinities).
Complex HornerComplex(const double* c, std::ptrdiff_t stride, std::size_t count, Complex x) {
  const double xr = x.real(), xi = x.imag();
  double vr = 0.0, vi = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double ck = c[static_cast<std::ptrdiff_t>(k) * stride];
    const double tr = vr * xr - vi * xi + ck;
    vi = vr * xi + vi * xr;
    vr = tr;
  }
  if (std::isfinite(vr) && std::isfinite(vi)) return {vr, vi};
  Complex v = 0.0;
  for (std::size_t k = 0; k < count; ++k) v = v * x + c[static_cast<std::ptrdiff_t>(k) * stride];
  return v;
}

}  // namespace

Complex Polynomial::Evaluate(Complex s) const {
  if (a_.empty()) return 0.0;
  return HornerComplex(a_.data() + (a_.size() - 1), -1, a_.size(), s);
}

ScaledValue Polynomial::EvaluateScaled(Complex s) const {
  // |s| <= 1 compared in squares, and 1/s = conj(s) / |s|^2 unless |s|^2 overflows: neither
  // hypot nor the library's complex division in a routine called for every frequency.
  const double s2 = std::norm(s);
  if (s2 <= 1.0 || a_.empty()) return {Evaluate(s), 0};
  const Complex t = std::isfinite(s2) ? std::conj(s) / s2 : 1.0 / s;
  // sum_j a_{n-j} t^j, Horner from a_0 up.
  return {HornerComplex(a_.data(), 1, a_.size(), t), Degree()};
}

double Polynomial::AbsSum(double abs_s) const {
  double v = 0.0;
  for (std::size_t k = a_.size(); k-- > 0;) v = v * abs_s + std::abs(a_[k]);
  return v;
}

Polynomial::TrimResult Polynomial::Trimmed(double leading_trim) const {
  TrimResult out{*this, {}};
  if (leading_trim <= 0.0) return out;
  std::vector<double>& a = out.polynomial.a_;
  while (a.size() >= 2) {
    // Root radius of the remaining polynomial (Fujiwara-type bound from its coefficients).
    const std::size_t m = a.size() - 2;  // degree of the rest
    const double lead_rest = a[m];
    if (lead_rest == 0.0) break;
    double radius = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      if (a[k] != 0.0) {
        radius = std::max(radius, std::pow(std::abs(a[k] / lead_rest), 1.0 / double(m - k)));
      }
    }
    if (radius == 0.0) radius = 1.0;  // the rest is c s^m: compare at |s| = 1
    // Largest term of the rest at that radius vs the leading term there.
    double largest = 0.0;
    double power = 1.0;
    for (std::size_t k = 0; k <= m; ++k) {
      largest = std::max(largest, std::abs(a[k]) * power);
      power *= radius;
    }
    const double lead_term = std::abs(a.back()) * power;  // power == radius^(m+1)
    if (!(lead_term <= leading_trim * largest)) break;
    out.removed.push_back(a.back());
    a.pop_back();
    out.polynomial.Normalize();
  }
  return out;
}

std::string Polynomial::ToString(const std::string& var) const {
  if (a_.empty()) return "0";
  std::string out;
  char buf[64];
  for (std::size_t k = a_.size(); k-- > 0;) {
    const double c = a_[k];
    if (c == 0.0) continue;
    const double mag = std::abs(c);
    if (out.empty()) {
      if (c < 0) out += "-";
    } else {
      out += c < 0 ? " - " : " + ";
    }
    const bool show_coef = k == 0 || mag != 1.0;
    if (show_coef) {
      std::snprintf(buf, sizeof buf, "%.10g", mag);
      out += buf;
    }
    if (k >= 1) {
      if (show_coef) out += " ";
      out += var;
      if (k >= 2) out += "^" + std::to_string(k);
    }
  }
  return out;
}

}  // namespace locus
