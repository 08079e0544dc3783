#include "log_response.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "locus/core/detail/vector_math.hpp"

namespace locus::detail {

namespace {

constexpr double kMin = std::numeric_limits<double>::min();
constexpr double kMax = std::numeric_limits<double>::max();

bool Normal(double x) {
  return x >= kMin && x <= kMax;
}

// sum over k = first, first + 2, ... <= last of a[k] u^((k - first) / 2), Horner from the top.
double EvenOddUp(const double* a, int first, int last, double u) {
  if (first > last) return 0.0;
  int k = first + (last - first) / 2 * 2;
  double v = a[k];
  for (k -= 2; k >= first; k -= 2) v = v * u + a[k];
  return v;
}

// sum over k = first, first + 2, ... <= last of a[k] u^((last' - k) / 2), last' the largest such
// k: Horner from the bottom (the reversed polynomial's even or odd part).
double EvenOddDown(const double* a, int first, int last, double u) {
  if (first > last) return 0.0;
  double v = a[first];
  for (int k = first + 2; k <= last; k += 2) v = v * u + a[k];
  return v;
}

// P(j w) = re + j im for w <= 1; for w > 1 the reversed polynomial at 1/(j w),
// (j w)^(-n) P(j w), n = deg P.
void PartsAtJw(const std::vector<double>& a, double w, bool reversed, double* re, double* im) {
  const int n = static_cast<int>(a.size()) - 1;
  if (!reversed) {
    const double u = -(w * w);
    *re = EvenOddUp(a.data(), 0, n, u);
    const double odd = EvenOddUp(a.data(), 1, n, u);
    *im = odd == 0.0 ? 0.0 : w * odd;  // +0 for an even polynomial (the sign decides atan2 at pi)
  } else {
    // sum_k a_k (j w)^(k - n): the even part takes the k with n - k even, in powers of
    // -1/w^2; the odd part (n - k odd) carries one more factor 1/(j w) = -j / w.
    const double inv = 1.0 / w;
    const double u = -(inv * inv);
    *re = EvenOddDown(a.data(), n % 2, n, u);
    const double odd = EvenOddDown(a.data(), 1 - n % 2, n, u);
    *im = odd == 0.0 ? 0.0 : -inv * odd;
  }
}

}  // namespace

JwResponse::JwResponse(const TransferFunction& loop, double w) : loop_(&loop), w_(w) {
  const Polynomial& num = loop.Num();
  const Polynomial& den = loop.Den();
  const double s2 = w * w;
  if (num.IsZero() || den.IsZero() || !(w > 0.0) || !Normal(s2)) return;
  const bool reversed = s2 > 1.0;
  PartsAtJw(num.Ascending(), w, reversed, &nr_, &ni_);
  PartsAtJw(den.Ascending(), w, reversed, &dr_, &di_);
  n2_ = nr_ * nr_ + ni_ * ni_;
  d2_ = dr_ * dr_ + di_ * di_;
  if (!Normal(n2_) || !Normal(d2_)) return;
  power_ = reversed ? num.Degree() - den.Degree() : 0;
  fast_ = true;
}

double JwResponse::LogMagnitude() const {
  if (!fast_) return loop_->LogEvaluate(Complex(0.0, w_)).real();
  const double x = n2_ / d2_;
  if (!Normal(x)) {  // the quotient over- or underflows: its parts' logarithms
    return 0.5 * (std::log(n2_) - std::log(d2_)) + static_cast<double>(power_) * std::log(w_);
  }
  if (power_ != 0) {
    // x w^(2 power) by repeated multiplication (2 |power| roundings), when it stays normal.
    const int m = power_ > 0 ? power_ : -power_;
    if (m <= 16) {
      const double s2 = w_ * w_;
      double f = 1.0;
      for (int i = 0; i < m; ++i) f *= s2;
      const double y = power_ > 0 ? x * f : x / f;
      if (Normal(f) && Normal(y)) return 0.5 * std::log(y);
    }
    return 0.5 * std::log(x) + static_cast<double>(power_) * std::log(w_);
  }
  return 0.5 * std::log(x);
}

double JwResponse::Phase() const {
  if (!fast_) return loop_->LogEvaluate(Complex(0.0, w_)).imag();
  // arg(N conj(D)) plus the (j w)^power's quarter turns, principal value.
  const double qr = nr_ * dr_ + ni_ * di_;
  const double qi = ni_ * dr_ - nr_ * di_;
  if (!std::isfinite(qr) || !std::isfinite(qi)) return loop_->LogEvaluate(Complex(0.0, w_)).imag();
  double phase = std::atan2(qi, qr);
  if (power_ != 0) phase += static_cast<double>(power_) * (0.5 * std::numbers::pi);
  if (std::abs(phase) > std::numbers::pi) phase = Remainder2Pi(phase);
  return phase - loop_->Delay() * w_;
}

Complex LogResponseAtJw(const TransferFunction& loop, double w) {
  const JwResponse r(loop, w);
  return {r.LogMagnitude(), r.Phase()};
}

}  // namespace locus::detail
