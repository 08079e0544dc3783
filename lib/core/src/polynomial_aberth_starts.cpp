#include "polynomial_aberth_starts.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

namespace locus::detail {

namespace {

using Complex = std::complex<double>;

// q(x), q'(x), q''(x) at a real x for the monic q of degree n = q.size() (plain Horner: the
// values only steer the choice of starting points below).
void RealHorner2(std::span<const double> q, double x, double* v, double* d1, double* d2) {
  double p = 1.0, p1 = 0.0, p2 = 0.0;
  for (std::size_t k = q.size(); k-- > 0;) {
    p2 = p2 * x + 2.0 * p1;
    p1 = p1 * x + p;
    p = p * x + q[k];
  }
  *v = p;
  *d1 = p1;
  *d2 = p2;
}

}  // namespace

bool RealPatternStarts(std::span<const double> q, std::span<const Complex> given,
                       std::vector<Complex>* out) {
  constexpr int kSamples = 7;
  double reals[64];
  std::size_t k = 0;
  for (const Complex& v : given) {
    if (v.imag() != 0.0) continue;
    if (k == std::size(reals)) return false;
    reals[k++] = v.real();
  }
  if (k < 2) return false;
  std::sort(reals, reals + k);
  double value[64];
  for (std::size_t i = 0; i < k; ++i) {
    if (i > 0 &&
        !(reals[i] - reals[i - 1] > kStartSame * std::max(std::abs(reals[i]), kStartFloor)))
      return false;
    double d1 = 0.0, d2 = 0.0;
    RealHorner2(q, reals[i], &value[i], &d1, &d2);
    if (!(value[i] != 0.0) || !std::isfinite(value[i])) return false;
  }
  const int n = static_cast<int>(q.size());
  const double minus_inf_sign = n % 2 == 0 ? 1.0 : -1.0;
  int real_roots = 0;  // implied by the sign pattern and the extrema
  if ((value[0] > 0.0) != (minus_inf_sign > 0.0)) ++real_roots;
  if (value[k - 1] < 0.0) ++real_roots;  // +inf: q > 0
  bool consumed[64] = {};
  Complex pairs[32];
  std::size_t new_pairs = 0;
  for (std::size_t i = 0; i + 1 < k; ++i) {
    const double a = reals[i], b = reals[i + 1];
    if ((value[i] > 0.0) != (value[i + 1] > 0.0)) {
      ++real_roots;
      continue;
    }
    // The lowest of kSamples interior points of s q (s the sign at the ends), then Newton on q'
    // between its neighbours (kept only when it lowers s q).
    const double sign = value[i] > 0.0 ? 1.0 : -1.0;
    const double h = (b - a) / (kSamples + 1);
    double v = 0.0, d1 = 0.0, d2 = 0.0;
    double best = a + h, lowest = INFINITY;
    for (int j = 1; j <= kSamples; ++j) {
      const double t = a + j * h;
      RealHorner2(q, t, &v, &d1, &d2);
      if (sign * v < lowest) {
        lowest = sign * v;
        best = t;
      }
    }
    if (!std::isfinite(lowest)) return false;
    if (lowest < 0.0) {  // a sign change inside: two real roots
      real_roots += 2;
      continue;
    }
    // No interior point below both ends: a hill (or a slope), no root inside.
    if (!(lowest < sign * value[i] && lowest < sign * value[i + 1])) continue;
    const double lo = best - h, hi = best + h;
    double x = best;
    for (int it = 0; it < 6; ++it) {
      RealHorner2(q, x, &v, &d1, &d2);
      if (!(d2 != 0.0)) break;
      const double step = d1 / d2;
      double next = x - step;
      if (!(next > lo && next < hi)) next = 0.5 * (x + (step > 0.0 ? lo : hi));
      const bool small = std::abs(next - x) <= 1e-3 * h;
      x = next;
      if (small) break;
    }
    RealHorner2(q, x, &v, &d1, &d2);
    if (!(sign * v <= lowest)) {
      x = best;
      RealHorner2(q, x, &v, &d1, &d2);
    }
    if (!std::isfinite(v) || !std::isfinite(d2)) return false;
    if ((v > 0.0) != (value[i] > 0.0)) {
      real_roots += 2;
    } else if (v * d2 > 0.0) {  // a valley that does not reach 0
      if (consumed[i] || consumed[i + 1] || new_pairs == std::size(pairs)) return false;
      consumed[i] = consumed[i + 1] = true;
      pairs[new_pairs++] = Complex(x, std::sqrt(2.0 * v / d2));
    }
  }
  if (new_pairs == 0 || real_roots != static_cast<int>(k - 2 * new_pairs)) return false;
  out->clear();
  out->reserve(given.size());
  for (std::size_t i = 0; i < k; ++i) {
    if (!consumed[i]) out->emplace_back(reals[i], 0.0);
  }
  for (const Complex& v : given) {
    if (v.imag() != 0.0) out->push_back(v);
  }
  for (std::size_t j = 0; j < new_pairs; ++j) {
    out->push_back(pairs[j]);
    out->push_back(std::conj(pairs[j]));
  }
  return true;
}

// Starting points: for each edge (k1, k2) of the upper convex hull of (k, log|q_k|), k2 - k1
// points on the circle of radius (|q_k1| / |q_k2|)^(1/(k2 - k1)), angles offset so that no
// point starts on the real axis or on a conjugate of another.
std::vector<Complex> StartingPoints(std::span<const double> q) {
  const int n = static_cast<int>(q.size());
  auto coef = [&](int k) { return k == n ? 1.0 : std::abs(q[static_cast<std::size_t>(k)]); };
  // log|q_k| once per k (the hull test below reads each several times).
  const std::size_t points = q.size() + 1;
  // On the stack up to degree 63 (a malloc/free pair costs more than the hull).
  double logs_local[64];
  int hull_local[64];
  std::vector<double> logs_heap;
  std::vector<int> hull_heap;
  if (points > std::size(logs_local)) {
    logs_heap.resize(points);
    hull_heap.resize(points);
  }
  double* const logs = points > std::size(logs_local) ? logs_heap.data() : logs_local;
  int* const hull = points > std::size(hull_local) ? hull_heap.data() : hull_local;
  std::size_t size = 0;
  for (int k = 0; k <= n; ++k) {
    if (coef(k) == 0.0) continue;
    const double lk = std::log(coef(k));
    logs[static_cast<std::size_t>(k)] = lk;
    while (size >= 2) {
      const int a = hull[size - 2];
      const int b = hull[size - 1];
      const double la = logs[static_cast<std::size_t>(a)];
      const double lb = logs[static_cast<std::size_t>(b)];
      // Drop b when it lies on or below the chord from a to k.
      if ((lb - la) * (k - a) <= (lk - la) * (b - a)) {
        --size;
      } else {
        break;
      }
    }
    hull[size++] = k;
  }
  std::vector<Complex> z;
  z.reserve(q.size());
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  for (std::size_t e = 0; e + 1 < size; ++e) {
    const int k1 = hull[e];
    const int k2 = hull[e + 1];
    const int m = k2 - k1;
    // pow(x, 1) is x (glibc's pow errs by less than one unit in the last place, and x is exact).
    const double ratio = coef(k1) / coef(k2);
    const double r = m == 1 ? ratio : std::pow(ratio, 1.0 / m);
    for (int j = 0; j < m; ++j) {
      const double angle = kTwoPi * j / m + kTwoPi * k1 / n + 0.7;
      z.push_back(std::polar(r, angle));
    }
  }
  return z;
}

}  // namespace locus::detail
