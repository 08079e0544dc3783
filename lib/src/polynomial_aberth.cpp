#include "polynomial_aberth.hpp"

#include <algorithm>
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
  constexpr double kPairing2 = tol::kAberthPairing * tol::kAberthPairing;
  for (const Complex& u : upper) {
    std::size_t best = lower.size();
    double best_d2 = INFINITY;  // distances compared in squares: no hypot in the O(n^2) loop
    for (std::size_t j = 0; j < lower.size(); ++j) {
      if (used[j]) continue;
      const double d2 = Abs2(u - std::conj(lower[j]));
      if (d2 < best_d2) {
        best_d2 = d2;
        best = j;
      }
    }
    if (best == lower.size() || !(best_d2 <= kPairing2 * Abs2(u))) return false;
    used[best] = true;
    const Complex m = 0.5 * (u + std::conj(lower[best]));
    out.push_back(m);
    out.push_back(std::conj(m));
  }
  *z = std::move(out);
  return true;
}

// Given approximations made usable as starting points: a real one is moved off the real axis
// (alternately up and down, so that two of them can become a conjugate pair), and one that
// coincides with an earlier one is moved aside (the corrections divide by z_i - z_j).
std::vector<Complex> ConditionedStarts(std::span<const Complex> given) {
  constexpr double kOffset = 1e-3;  // relative to max(|z|, kFloor)
  constexpr double kFloor = 1e-3;   // the scaled roots' moduli have geometric mean 1
  constexpr double kSame = 1e-8;
  std::vector<Complex> z(given.begin(), given.end());
  double up = 1.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double scale = kOffset * std::max(std::abs(z[i]), kFloor);
    if (z[i].imag() == 0.0) {
      z[i] += Complex(0.0, up * scale);
      up = -up;
    }
    for (int turn = 1; turn <= 16; ++turn) {
      const double near2 = kSame * kSame * std::max(Abs2(z[i]), kFloor * kFloor);
      const bool clash = std::any_of(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(i),
                                     [&](Complex v) { return Abs2(z[i] - v) <= near2; });
      if (!clash) break;
      z[i] += std::polar(scale, 0.7 + 1.3 * turn);
    }
  }
  return z;
}

bool Iterate(std::span<const double> q, std::vector<Complex> z, std::vector<Complex>* roots) {
  const int n = static_cast<int>(q.size());
  if (n < 1 || q[0] == 0.0) return false;
  if (static_cast<int>(z.size()) != n) return false;
  std::vector<bool> done(z.size(), false);
  const double stop = tol::kAberthStopFactor * n * std::numeric_limits<double>::epsilon();
  int remaining = n;
  for (int sweep = 0; sweep < tol::kAberthMaxSweeps && remaining > 0; ++sweep) {
    for (int i = 0; i < n; ++i) {
      if (done[static_cast<std::size_t>(i)]) continue;
      const Complex zi = z[static_cast<std::size_t>(i)];
      const Newton nr = NewtonRatio(q, 1.0, zi);
      if (nr.backward <= stop) {
        done[static_cast<std::size_t>(i)] = true;
        --remaining;
        continue;
      }
      if (!nr.ok) return false;
      Complex sum = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const Complex d = zi - z[static_cast<std::size_t>(j)];
        const double inv = 1.0 / Abs2(d);
        sum += Complex(d.real() * inv, -d.imag() * inv);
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

}  // namespace

// The Horner recurrences in real arithmetic (std::complex's multiplication checks every product
// for NaN and would call __muldc3; values here are finite until the final test).
Newton NewtonRatio(std::span<const double> q, double lead, Complex z) {
  const int n = static_cast<int>(q.size());
  Newton out;
  const double az2 = Abs2(z);
  // Horner for v = p(x), d = p'(x) at x, from the coefficient c(0) (the first used) on.
  auto horner = [&](double xr, double xi, double ax, auto c, double* vr, double* vi, double* dr,
                    double* di, double* abs_sum) {
    double a = c(0);
    double br = a, bi = 0.0, er = 0.0, ei = 0.0;
    double s = std::abs(a);
    for (int k = 1; k <= n; ++k) {
      const double ck = c(k);
      const double ter = er * xr - ei * xi + br;  // d = d x + v
      const double tei = er * xi + ei * xr + bi;
      const double tbr = br * xr - bi * xi + ck;  // v = v x + c
      const double tbi = br * xi + bi * xr;
      er = ter;
      ei = tei;
      br = tbr;
      bi = tbi;
      s = s * ax + std::abs(ck);
    }
    *vr = br;
    *vi = bi;
    *dr = er;
    *di = ei;
    *abs_sum = s;
  };
  double vr = 0.0, vi = 0.0, dr = 0.0, di = 0.0, abs_sum = 0.0;
  if (az2 <= 1.0) {
    // p(z) from the leading coefficient down: c(k) = q[n-k] (c(0) = lead).
    horner(
        z.real(), z.imag(), std::sqrt(az2),
        [&](int k) { return k == 0 ? lead : q[static_cast<std::size_t>(n - k)]; }, &vr, &vi, &dr,
        &di, &abs_sum);
    out.backward = abs_sum > 0.0 ? std::sqrt(vr * vr + vi * vi) / abs_sum : 0.0;
    if (dr == 0.0 && di == 0.0) return out;
    out.ratio = Div({vr, vi}, {dr, di});
  } else {
    // r(y) = y^n p(1/y) = q_0 y^n + ... + q_{n-1} y + lead, y = 1/z, from q_0 up:
    // p(z) / p'(z) = z r(y) / (n r(y) - y r'(y)).
    const Complex y = std::conj(z) / az2;
    horner(
        y.real(), y.imag(), 1.0 / std::sqrt(az2),
        [&](int k) { return k == n ? lead : q[static_cast<std::size_t>(k)]; }, &vr, &vi, &dr, &di,
        &abs_sum);
    out.backward = abs_sum > 0.0 ? std::sqrt(vr * vr + vi * vi) / abs_sum : 0.0;
    const Complex rv(vr, vi);
    const Complex den = static_cast<double>(n) * rv -
                        Complex(y.real() * dr - y.imag() * di, y.real() * di + y.imag() * dr);
    if (den == 0.0) return out;
    out.ratio = Div(Complex(z.real() * vr - z.imag() * vi, z.real() * vi + z.imag() * vr), den);
  }
  out.ok = std::isfinite(out.ratio.real()) && std::isfinite(out.ratio.imag());
  return out;
}

bool AberthRoots(std::span<const double> q, std::vector<Complex>* roots) {
  return Iterate(q, StartingPoints(q), roots);
}

bool AberthRoots(std::span<const double> q, std::span<const Complex> starts,
                 std::vector<Complex>* roots) {
  return starts.size() == q.size() && Iterate(q, ConditionedStarts(starts), roots);
}

}  // namespace locus::detail
