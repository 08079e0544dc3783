#include "polynomial_aberth.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "locus/tolerances.hpp"

namespace locus::detail {

namespace {

using Complex = std::complex<double>;

// a / b without the special-value handling of the library's complex division (__divdc3, which
// costs more than the rest of a sweep). Values here are those of the scaled polynomial; an
// overflow shows up as a non-finite step, and the caller then falls back to the companion matrix.
Complex Div(Complex a, Complex b) {
  const double d = b.real() * b.real() + b.imag() * b.imag();
  return {(a.real() * b.real() + a.imag() * b.imag()) / d,
          (a.imag() * b.real() - a.real() * b.imag()) / d};
}

double Abs2(Complex a) {
  return a.real() * a.real() + a.imag() * a.imag();
}

// Starting points: for each edge (k1, k2) of the upper convex hull of (k, log|q_k|), k2 - k1
// points on the circle of radius (|q_k1| / |q_k2|)^(1/(k2 - k1)), angles offset so that no
// point starts on the real axis or on a conjugate of another.
std::vector<Complex> StartingPoints(std::span<const double> q) {
  const int n = static_cast<int>(q.size());
  auto coef = [&](int k) { return k == n ? 1.0 : std::abs(q[static_cast<std::size_t>(k)]); };
  std::vector<int> hull;
  for (int k = 0; k <= n; ++k) {
    if (coef(k) == 0.0) continue;
    const double lk = std::log(coef(k));
    while (hull.size() >= 2) {
      const int a = hull[hull.size() - 2];
      const int b = hull.back();
      const double la = std::log(coef(a));
      const double lb = std::log(coef(b));
      // Drop b when it lies on or below the chord from a to k.
      if ((lb - la) * (k - a) <= (lk - la) * (b - a)) {
        hull.pop_back();
      } else {
        break;
      }
    }
    hull.push_back(k);
  }
  std::vector<Complex> z;
  z.reserve(q.size());
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  for (std::size_t e = 0; e + 1 < hull.size(); ++e) {
    const int k1 = hull[e];
    const int k2 = hull[e + 1];
    const int m = k2 - k1;
    const double r = std::pow(coef(k1) / coef(k2), 1.0 / m);
    for (int j = 0; j < m; ++j) {
      const double angle = kTwoPi * j / m + kTwoPi * k1 / n + 0.7;
      z.push_back(std::polar(r, angle));
    }
  }
  return z;
}

struct Newton {
  Complex ratio;           // q(z) / q'(z)
  double backward2 = 0.0;  // (|q(z)| / sum |q_k| |z|^k)^2
  bool ok = false;
};

Newton NewtonRatio(std::span<const double> q, Complex z) {
  const int n = static_cast<int>(q.size());
  Newton out;
  const double az = std::abs(z);
  if (az <= 1.0) {
    Complex v = 1.0;
    Complex d = 0.0;
    double abs_sum = 1.0;
    for (int k = n - 1; k >= 0; --k) {
      d = d * z + v;
      v = v * z + q[static_cast<std::size_t>(k)];
      abs_sum = abs_sum * az + std::abs(q[static_cast<std::size_t>(k)]);
    }
    out.backward2 = Abs2(v) / (abs_sum * abs_sum);
    if (d == 0.0) return out;
    out.ratio = Div(v, d);
  } else {
    // r(y) = y^n q(1/y) = q_0 y^n + ... + q_{n-1} y + 1, y = 1/z:
    // q(z) / q'(z) = z r(y) / (n r(y) - y r'(y)).
    const Complex y = Div(1.0, z);
    const double ay = 1.0 / az;
    Complex rv = q[0];
    Complex rd = 0.0;
    double abs_sum = std::abs(q[0]);
    for (int k = 1; k <= n; ++k) {
      const double qk = k == n ? 1.0 : q[static_cast<std::size_t>(k)];
      rd = rd * y + rv;
      rv = rv * y + qk;
      abs_sum = abs_sum * ay + std::abs(qk);
    }
    out.backward2 = Abs2(rv) / (abs_sum * abs_sum);
    const Complex den = static_cast<double>(n) * rv - y * rd;
    if (den == 0.0) return out;
    out.ratio = Div(z * rv, den);
  }
  out.ok = std::isfinite(out.ratio.real()) && std::isfinite(out.ratio.imag());
  return out;
}

// Real values snapped, the others paired with their mirror images into exact conjugates.
bool MakeConjugateSymmetric(std::vector<Complex>* z) {
  std::vector<Complex> upper;
  std::vector<Complex> lower;
  std::vector<Complex> out;
  out.reserve(z->size());
  for (const Complex& v : *z) {
    if (std::abs(v.imag()) <= tol::kRealRoot * std::abs(v)) {
      out.emplace_back(v.real(), 0.0);
    } else {
      (v.imag() > 0.0 ? upper : lower).push_back(v);
    }
  }
  if (upper.size() != lower.size()) return false;
  std::vector<bool> used(lower.size(), false);
  for (const Complex& u : upper) {
    std::size_t best = lower.size();
    double best_d = INFINITY;
    for (std::size_t j = 0; j < lower.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(u - std::conj(lower[j]));
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
    if (best == lower.size() || !(best_d <= tol::kAberthPairing * std::abs(u))) return false;
    used[best] = true;
    const Complex m = 0.5 * (u + std::conj(lower[best]));
    out.push_back(m);
    out.push_back(std::conj(m));
  }
  *z = std::move(out);
  return true;
}

}  // namespace

bool AberthRoots(std::span<const double> q, std::vector<Complex>* roots) {
  const int n = static_cast<int>(q.size());
  if (n < 1 || q[0] == 0.0) return false;
  std::vector<Complex> z = StartingPoints(q);
  if (static_cast<int>(z.size()) != n) return false;
  std::vector<bool> done(z.size(), false);
  const double stop = tol::kAberthStopFactor * n * std::numeric_limits<double>::epsilon();
  const double stop2 = stop * stop;
  int remaining = n;
  for (int sweep = 0; sweep < tol::kAberthMaxSweeps && remaining > 0; ++sweep) {
    for (int i = 0; i < n; ++i) {
      if (done[static_cast<std::size_t>(i)]) continue;
      const Complex zi = z[static_cast<std::size_t>(i)];
      const Newton nr = NewtonRatio(q, zi);
      if (nr.backward2 <= stop2) {
        done[static_cast<std::size_t>(i)] = true;
        --remaining;
        continue;
      }
      if (!nr.ok) return false;
      Complex sum = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const Complex d = zi - z[static_cast<std::size_t>(j)];
        const double d2 = Abs2(d);
        sum += Complex(d.real() / d2, -d.imag() / d2);
      }
      const Complex denom = 1.0 - nr.ratio * sum;
      const Complex step = denom != 0.0 ? Div(nr.ratio, denom) : nr.ratio;
      const Complex next = zi - step;
      if (!std::isfinite(next.real()) || !std::isfinite(next.imag())) return false;
      z[static_cast<std::size_t>(i)] = next;
    }
  }
  if (remaining > 0) return false;
  if (!MakeConjugateSymmetric(&z)) return false;
  *roots = std::move(z);
  return true;
}

}  // namespace locus::detail
