#include "locus/delay/delay_sum.hpp"

#include <algorithm>
#include <cmath>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {
namespace {

// p / s^m for m <= p.LowestPower().
Polynomial DivideByPowerOfS(const Polynomial& p, int m) {
  if (m <= 0 || p.IsZero()) return p;
  const auto& a = p.Ascending();
  return Polynomial::FromAscending(std::vector<double>(a.begin() + m, a.end()));
}

void RequirePadeOrder(int order) {
  if (order < 1 || order > tol::kPadeMaxOrder) {
    throw InputError({.input = "Pade order", .text = std::to_string(order)},
                     "the Pade order must be between 1 and " + std::to_string(tol::kPadeMaxOrder));
  }
}

}  // namespace

DelaySum::DelaySum() : den_(Polynomial::Constant(1.0)) {}

DelaySum::DelaySum(const TransferFunction& g) : den_(g.Den()) {
  numerators_.push_back({g.Num(), g.Delay()});
  Normalize();
}

DelaySum::DelaySum(std::vector<DelayedNumerator> numerators, Polynomial den)
    : numerators_(std::move(numerators)), den_(std::move(den)) {
  if (den_.IsZero()) {
    throw InputError({.input = "delay sum"}, "the denominator is the zero polynomial");
  }
  for (const auto& term : numerators_) {
    if (!std::isfinite(term.delay_s) || term.delay_s < 0.0) {
      throw InputError({.input = "delay sum", .text = locus::Format(term.delay_s)},
                       "a delay must be finite and >= 0 s");
    }
  }
  Normalize();
}

void DelaySum::Normalize() {
  std::stable_sort(
      numerators_.begin(), numerators_.end(),
      [](const DelayedNumerator& a, const DelayedNumerator& b) { return a.delay_s < b.delay_s; });
  std::vector<DelayedNumerator> merged;
  for (auto& term : numerators_) {
    if (!merged.empty() && term.delay_s - merged.back().delay_s <=
                               tol::kDelayMatch * std::max(term.delay_s, merged.back().delay_s)) {
      merged.back().num += term.num;
    } else {
      merged.push_back(std::move(term));
    }
  }
  std::erase_if(merged, [](const DelayedNumerator& t) { return t.num.IsZero(); });
  numerators_ = std::move(merged);
  terms_.clear();
  terms_.reserve(numerators_.size());
  for (const auto& term : numerators_) terms_.emplace_back(term.num, den_, term.delay_s);
}

std::vector<double> DelaySum::Delays() const {
  std::vector<double> out;
  out.reserve(numerators_.size());
  for (const auto& term : numerators_) out.push_back(term.delay_s);
  return out;
}

double DelaySum::CommonDelay() const {
  return numerators_.empty() ? 0.0 : numerators_.front().delay_s;
}

Complex DelaySum::Evaluate(Complex s) const {
  Complex sum = 0.0;
  for (const auto& term : terms_) sum += term.Evaluate(s);
  return sum;
}

Complex DelaySum::FrequencyResponse(double omega_rad_s) const {
  return Evaluate(Complex(0.0, omega_rad_s));
}

TransferFunction DelaySum::ToTransferFunction() const {
  if (numerators_.empty()) return TransferFunction(Polynomial(), den_);
  if (numerators_.size() > 1) {
    std::string delays;
    for (const auto& term : numerators_) {
      delays += (delays.empty() ? "" : ", ") + locus::Format(term.delay_s) + " s";
    }
    throw InputError({.input = "delay sum", .text = ToString()},
                     "the sum has terms with different delays (" + delays +
                         "): it is not a rational function times one input delay; replace the "
                         "delays by Pade approximants first");
  }
  return terms_.front();
}

TransferFunction DelaySum::PadeOfRelativeDelays(int order, double common_delay_s) const {
  RequirePadeOrder(order);
  if (numerators_.empty()) return TransferFunction(Polynomial(), den_);
  // Approximant of each relative delay (exactly 1 for a zero relative delay).
  std::vector<Polynomial> p;
  std::vector<Polynomial> q;
  for (const auto& term : numerators_) {
    const double relative = term.delay_s - common_delay_s;
    if (relative > 0.0) {
      const PadeApproximant r = Pade(relative, order);
      p.push_back(r.num);
      q.push_back(r.den);
    } else {
      p.push_back(Polynomial::Constant(1.0));
      q.push_back(Polynomial::Constant(1.0));
    }
  }
  const std::size_t m = numerators_.size();
  // prefix[i] = q_0 ... q_{i-1}, suffix[i] = q_i ... q_{m-1}.
  std::vector<Polynomial> prefix(m + 1, Polynomial::Constant(1.0));
  std::vector<Polynomial> suffix(m + 1, Polynomial::Constant(1.0));
  for (std::size_t i = 0; i < m; ++i) prefix[i + 1] = prefix[i] * q[i];
  for (std::size_t i = m; i-- > 0;) suffix[i] = suffix[i + 1] * q[i];
  Polynomial num;
  for (std::size_t i = 0; i < m; ++i) {
    num += numerators_[i].num * p[i] * prefix[i] * suffix[i + 1];
  }
  return TransferFunction(num, den_ * prefix[m], common_delay_s);
}

TransferFunction DelaySum::ToPade(int order) const {
  return PadeOfRelativeDelays(order, 0.0);
}

TransferFunction DelaySum::ToPadeKeepingCommonDelay(int order) const {
  return PadeOfRelativeDelays(order, CommonDelay());
}

DelaySum DelaySum::Scaled(double k) const {
  std::vector<DelayedNumerator> scaled = numerators_;
  for (auto& term : scaled) term.num = k * term.num;
  return DelaySum(std::move(scaled), den_);
}

DelaySum DelaySum::CancelCommonPowersOfS(int* cancelled) const {
  int m = den_.LowestPower();
  for (const auto& term : numerators_) m = std::min(m, term.num.LowestPower());
  if (numerators_.empty()) m = 0;
  if (cancelled != nullptr) *cancelled = std::max(m, 0);
  if (m <= 0) return *this;
  std::vector<DelayedNumerator> reduced = numerators_;
  for (auto& term : reduced) term.num = DivideByPowerOfS(term.num, m);
  return DelaySum(std::move(reduced), DivideByPowerOfS(den_, m));
}

std::string DelaySum::ToString() const {
  if (terms_.empty()) return "0";
  std::string out;
  for (const auto& term : terms_) {
    if (!out.empty()) out += " + ";
    out += term.ToString();
  }
  return out;
}

DelaySum operator+(const DelaySum& a, const DelaySum& b) {
  if (a.IsZero()) return b;
  if (b.IsZero()) return a;
  std::vector<DelayedNumerator> sum;
  sum.reserve(a.numerators_.size() + b.numerators_.size());
  if (a.den_ == b.den_) {
    sum = a.numerators_;
    sum.insert(sum.end(), b.numerators_.begin(), b.numerators_.end());
    return DelaySum(std::move(sum), a.den_);
  }
  for (const auto& term : a.numerators_) sum.push_back({term.num * b.den_, term.delay_s});
  for (const auto& term : b.numerators_) sum.push_back({term.num * a.den_, term.delay_s});
  return DelaySum(std::move(sum), a.den_ * b.den_);
}

DelaySum operator*(const DelaySum& a, const TransferFunction& g) {
  std::vector<DelayedNumerator> product;
  product.reserve(a.numerators_.size());
  for (const auto& term : a.numerators_) {
    product.push_back({term.num * g.Num(), term.delay_s + g.Delay()});
  }
  return DelaySum(std::move(product), a.den_ * g.Den());
}

DelaySum operator*(const DelaySum& a, const DelaySum& b) {
  std::vector<DelayedNumerator> product;
  product.reserve(a.numerators_.size() * b.numerators_.size());
  for (const auto& ta : a.numerators_) {
    for (const auto& tb : b.numerators_) {
      product.push_back({ta.num * tb.num, ta.delay_s + tb.delay_s});
    }
  }
  return DelaySum(std::move(product), a.den_ * b.den_);
}

}  // namespace locus
