// The Aberth-Ehrlich core of the root-locus unit's certified root finders (root_locus_roots.cpp:
// expanded polynomials; root_locus_breakaway_roots.cpp: the breakaway polynomial from the
// factors): the sweeps, the inclusion discs (the theorem is in root_locus_roots.cpp), the real and
// conjugate structure they decide, and the polish. Private to those two files.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "root_locus_detail.hpp"

namespace locus::detail::aberth {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();
inline constexpr int kAberthSweeps = 60;
// Below this degree the companion eigenvalues of Polynomial::Roots are cheap and stay the method
// (its results are the ones the unit's closed-form tests were written against); from it on the
// O(n^3) eigenvalues dominate the locus and the O(n^2)-per-sweep certified iteration is used.
inline constexpr int kCertifiedMinDegree = 12;

/// Initial points on circles whose radii come from the upper convex hull of (k, log|a_k|)
/// (Bini's Newton-polygon start), rotated off the real axis; a = ascending coefficients.
std::vector<Complex> StartPoints(const std::vector<double>& a);

// One root-finding problem for the Aberth-Ehrlich core: `evaluate(z)` gives a value v with
// v.ok (f/f' usable), v.ratio = f/f', v.converged (f at its rounding level) and v.backward (a
// scale-free size of f, for the polish), plus what `weierstrass(z, i, v)` needs of f at z[i] for
// the bound of |W_i|. The callables are template parameters (inlined, no std::function); each
// evaluation is used for everything it gives (the polish's residual and step, the discs' |f|).
template <class Evaluate, class Weierstrass>
struct AberthProblem {
  int degree = 0;
  Evaluate evaluate;
  Weierstrass weierstrass;
};
// Spelled out: clang before 17 deduces no template arguments of an aggregate by itself.
template <class Evaluate, class Weierstrass>
AberthProblem(int, Evaluate, Weierstrass) -> AberthProblem<Evaluate, Weierstrass>;

// An AberthProblem that also evaluates two points at once, `evaluate2(a, b, &va, &vb)` (va =
// evaluate(a), vb = evaluate(b): the same values), and bounds two |W_i| at once,
// `weierstrass2(z, i, j, vi, vj, &wi, &wj)` (wi = weierstrass(z, i, vi), wj likewise), for an f
// whose evaluation is cheaper two points at a time (the two in the lanes of a vector of two
// doubles). SolveCertified pairs the evaluations that do not depend on each other: two points of
// a sweep (the evaluation at z_j does not depend on the step of z_i, only the step's sum does),
// the discs' evaluations and bounds, the real roots' first polish evaluations.
template <class Evaluate, class Evaluate2, class Weierstrass, class Weierstrass2>
struct AberthPairProblem {
  int degree = 0;
  Evaluate evaluate;
  Evaluate2 evaluate2;
  Weierstrass weierstrass;
  Weierstrass2 weierstrass2;
};
template <class Evaluate, class Evaluate2, class Weierstrass, class Weierstrass2>
AberthPairProblem(int, Evaluate, Evaluate2, Weierstrass, Weierstrass2)
    -> AberthPairProblem<Evaluate, Evaluate2, Weierstrass, Weierstrass2>;

// The points' disc radii and the evaluations at the points.
template <class Value>
struct Solved {
  std::vector<double> radius;
  /// at[i] = evaluate(z[i]), or for the mirrored point of a conjugate pair its partner's
  /// evaluation (the same moduli: the backward error)
  std::vector<Value> at;
};

// Two doubles, one per lane, for the terms of a sum computed two at a time (the same operations
// on each lane as on the scalars: the same doubles), the terms still added in order.
using V2 = double __attribute__((vector_size(16)));

// (*sr, *si) += sum_j 1 / (x - w[j]) over j < count, term by term in that order, in real
// arithmetic: d = x - w_j, 1/d = (Re d, -Im d) / |d|^2. Two terms at a time (the points'
// differences, squares and reciprocal moduli in the lanes); the sweeps call it on the points
// before and after z_i (no j != i test in the loop). Row 6: 3k instructions a call fewer.
inline void AddReciprocals(Complex x, const Complex* w, std::size_t count, double* sr, double* si) {
  const V2 xr = {x.real(), x.real()}, xi = {x.imag(), x.imag()};
  double ar = *sr, ai = *si;
  std::size_t j = 0;
  for (; j + 1 < count; j += 2) {
    const V2 dr = xr - V2{w[j].real(), w[j + 1].real()};
    const V2 di = xi - V2{w[j].imag(), w[j + 1].imag()};
    const V2 inv = 1.0 / (dr * dr + di * di);
    const V2 tr = dr * inv, ti = di * inv;
    ar += tr[0];
    ai -= ti[0];
    ar += tr[1];
    ai -= ti[1];
  }
  if (j < count) {
    const double dr = x.real() - w[j].real(), di = x.imag() - w[j].imag();
    const double inv = 1.0 / (dr * dr + di * di);
    ar += dr * inv;
    ai -= di * inv;
  }
  *sr = ar;
  *si = ai;
}

// Aberth-Ehrlich sweeps (Gauss-Seidel order) from `z`, then the inclusion discs, the real and
// conjugate structure decided by the discs, and the discs checked again at the values returned.
// Returns the disc radii and the evaluations at the points (z updated), or nothing.
// Not inlined into its caller (one call site per problem; inlined, GCC's code for the sweeps
// took about 2k instructions more a call on row 6).
template <class Problem>
[[gnu::noinline]] auto SolveCertified(const Problem& p, std::vector<Complex>* zp)
    -> std::optional<Solved<decltype(p.evaluate(Complex()))>> {
  using Value = decltype(p.evaluate(Complex()));
  constexpr bool kPairs = requires {
    p.evaluate2;
  };
  std::vector<Complex>& z = *zp;
  const int n = p.degree;
  if (static_cast<int>(z.size()) != n || n < 2) return std::nullopt;
  // One buffer for the flags of the points: done in the sweeps, then the partner (-2 undecided,
  // -1 real) and the mirror (-1 none) of each.
  std::vector<int> flags(3 * z.size(), 0);
  int* const done = flags.data();
  int left = n;
  // The step of z_i from the evaluation v there; false when the iteration fails.
  auto step_at = [&](std::size_t i, const Value& v) __attribute__((always_inline)) {
    if (!v.ok) return false;
    const Complex ratio = v.ratio;
    double sr = 0.0, si = 0.0;  // sum_{j != i} 1 / (z_i - z_j), in real arithmetic
    AddReciprocals(z[i], z.data(), i, &sr, &si);
    AddReciprocals(z[i], z.data() + i + 1, z.size() - i - 1, &sr, &si);
    const Complex step = ratio / (1.0 - ratio * Complex(sr, si));
    if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) return false;
    z[i] -= step;
    if (v.converged || Modulus(step) <= 2.0 * kEps * Modulus(z[i])) {
      done[i] = 1;
      --left;
    }
    return true;
  };
  // The first point not done from i on.
  auto next_open = [&](std::size_t i) __attribute__((always_inline)) {
    while (i < z.size() && done[i]) ++i;
    return i;
  };
  for (int sweep = 0; sweep < kAberthSweeps && left > 0; ++sweep) {
    for (std::size_t i = next_open(0); i < z.size();) {
      if constexpr (kPairs) {
        // z_i and the next point not done, j, evaluated together (z_j is not moved by z_i's step).
        const std::size_t j = next_open(i + 1);
        Value vi, vj;
        p.evaluate2(z[i], z[j < z.size() ? j : i], &vi, &vj);
        if (!step_at(i, vi)) return std::nullopt;
        if (j >= z.size()) break;
        if (!step_at(j, vj)) return std::nullopt;
        i = next_open(j + 1);
      } else {
        if (!step_at(i, p.evaluate(z[i]))) return std::nullopt;
        i = next_open(i + 1);
      }
    }
  }
  if (left > 0) return std::nullopt;
  Solved<Value> out;
  std::vector<double>& radius = out.radius;
  std::vector<Value>& at = out.at;
  radius.resize(z.size());
  if constexpr (kPairs) {
    at.resize(z.size());
    for (std::size_t i = 0; i < z.size(); i += 2) {
      const std::size_t j = i + 1 < z.size() ? i + 1 : i;
      p.evaluate2(z[i], z[j], &at[i], &at[j]);
      p.weierstrass2(z, i, j, at[i], at[j], &radius[i], &radius[j]);
      radius[i] *= n;
      radius[j] = j == i ? radius[i] : n * radius[j];
    }
  } else {
    at.reserve(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
      at.push_back(p.evaluate(z[i]));
      radius[i] = n * p.weierstrass(z, i, at[i]);
    }
  }
  if (!DiscsDisjoint(z, radius)) return std::nullopt;
  // Real coefficients: the conjugate of the root in disc i lies in the mirrored disc. A disc
  // that meets the real axis and whose mirror image meets no other disc holds a real root; a
  // disc whose mirror image meets exactly one other disc (and not itself) holds one of a
  // conjugate pair with that disc. Anything else is left to Polynomial::Roots.
  int* const partner = flags.data() + z.size();
  std::fill(partner, partner + z.size(), -2);
  for (std::size_t i = 0; i < z.size(); ++i) {
    const Complex m = std::conj(z[i]);
    int hits = 0, other = -1;
    for (std::size_t j = 0; j < z.size(); ++j) {
      if (j == i) continue;
      if (ModulusAtMost(m - z[j], (radius[i] + radius[j]) * (1.0 + 4.0 * kEps))) {
        ++hits;
        other = static_cast<int>(j);
      }
    }
    const bool meets_axis = std::abs(z[i].imag()) <= radius[i] * (1.0 + 4.0 * kEps);
    if (hits == 0 && meets_axis) {
      partner[i] = -1;
    } else if (hits == 1 && !meets_axis) {
      partner[i] = other;
    } else {
      return std::nullopt;
    }
  }
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (partner[i] >= 0 && partner[static_cast<std::size_t>(partner[i])] != static_cast<int>(i))
      return std::nullopt;
  }
  // Newton while the residual decreases (in real arithmetic for a real root; a complex root's
  // partner is then its exact conjugate). The evaluation at a point gives both its residual and
  // the step from it, and the one at the point kept serves the discs below. A complex root's
  // point stays above the real axis (its disc does not meet the axis), so that its partner,
  // set to its conjugate, is below it and not polished in turn: the upper points reach the
  // polish at their own round-one evaluation (at[i] is evaluate(z[i]) there). Two points are
  // polished in step, their evaluations in one call where the problem evaluates pairs
  // (AberthPairProblem; each point's steps and stopping tests are its own either way): the real
  // points (from their real parts, evaluated there first) and the upper points of the pairs, in
  // the order of the points; then the lower points are set to the conjugates.
  int* const mirror = flags.data() + 2 * z.size();  // z[i] = conj(z[mirror[i]]) exactly, when >= 0
  std::fill(mirror, mirror + z.size(), -1);
  auto evaluate2 = [&](Complex a, Complex b, Value * va, Value * vb)
      __attribute__((always_inline)) {
    if constexpr (kPairs) {
      p.evaluate2(a, b, va, vb);
    } else {
      *va = p.evaluate(a);
      *vb = p.evaluate(b);
    }
  };
  struct Polished {
    std::size_t i = 0;
    Complex x;
    Value v;
    bool real = false, live = false;
    int it = 0;
  };
  auto job = [&](std::size_t i) __attribute__((always_inline)) {
    while (i < z.size() && partner[i] != -1 && !(partner[i] >= 0 && z[i].imag() > 0.0)) ++i;
    return i;
  };
  auto start = [&](Polished * s, std::size_t i) __attribute__((always_inline)) {
    s->i = i;
    s->live = i < z.size();
    if (!s->live) return;
    s->real = partner[i] == -1;
    s->x = s->real ? Complex(z[i].real()) : z[i];
    s->it = 0;
  };
  // The point to evaluate next, or false when the polish of s stops.
  auto propose = [&](Polished * s, Complex * x) __attribute__((always_inline)) {
    if (!s->live) return false;
    if (!(s->it < 3 && s->v.backward > 0.0) || !s->v.ok) {
      s->live = false;
      return false;
    }
    *x = s->real ? Complex(s->x.real() - s->v.ratio.real()) : s->x - s->v.ratio;
    if (!s->real && !(x->imag() > 0.0)) {
      s->live = false;
      return false;
    }
    return true;
  };
  auto take = [&](Polished * s, Complex x, const Value& v) __attribute__((always_inline)) {
    if (!(v.backward < s->v.backward)) {
      s->live = false;
      return;
    }
    s->x = x;
    s->v = v;
    ++s->it;
  };
  for (std::size_t i = job(0); i < z.size();) {
    Polished a, b;
    start(&a, i);
    start(&b, job(i + 1));
    if (a.real && b.live && b.real) {
      evaluate2(a.x, b.x, &a.v, &b.v);
    } else {
      a.v = a.real ? p.evaluate(a.x) : at[a.i];
      if (b.live) b.v = b.real ? p.evaluate(b.x) : at[b.i];
    }
    while (a.live || b.live) {
      Complex xa, xb;
      const bool ea = propose(&a, &xa), eb = propose(&b, &xb);
      if (ea && eb) {
        Value va, vb;
        evaluate2(xa, xb, &va, &vb);
        take(&a, xa, va);
        take(&b, xb, vb);
      } else if (ea) {
        take(&a, xa, p.evaluate(xa));
      } else if (eb) {
        take(&b, xb, p.evaluate(xb));
      }
    }
    z[a.i] = a.x;
    at[a.i] = a.v;
    if (b.i >= z.size()) break;
    z[b.i] = b.x;
    at[b.i] = b.v;
    i = job(b.i + 1);
  }
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (partner[i] < 0 || !(z[i].imag() > 0.0)) continue;
    const std::size_t k = static_cast<std::size_t>(partner[i]);
    z[k] = std::conj(z[i]);
    mirror[k] = static_cast<int>(i);
  }
  // The discs at the values returned. These points are closed under conjugation (each real or
  // the exact conjugate of its partner), and f is real, so for z_k = conj(z_i)
  //   f(z_k) = conj f(z_i) and prod_{j != k} (z_k - z_j) = conj prod_{j != i} (z_i - z_j)
  // (the other points are the conjugates of the other points): W_k = conj W_i, and the rigorous
  // bound n |W_i| of disc i is one of disc k too. So the mirrored point of each pair takes its
  // partner's radius (and evaluation, whose moduli are the same) without an evaluation of its own.
  // Every other point's at[i] is the evaluation at z[i]: the polish returns the point with the
  // evaluation there, and a point neither polished nor mirrored is where it was evaluated above.
  if constexpr (kPairs) {
    for (std::size_t i = 0; i < z.size(); ++i) {
      if (mirror[i] >= 0) continue;
      std::size_t j = i + 1;
      while (j < z.size() && mirror[j] >= 0) ++j;
      const std::size_t k = j < z.size() ? j : i;
      p.weierstrass2(z, i, k, at[i], at[k], &radius[i], &radius[k]);
      radius[i] *= n;
      if (k != i) radius[k] *= n;
      i = j;
    }
  } else {
    for (std::size_t i = 0; i < z.size(); ++i) {
      if (mirror[i] >= 0) continue;
      radius[i] = n * p.weierstrass(z, i, at[i]);
    }
  }
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (mirror[i] < 0) continue;
    radius[i] = radius[static_cast<std::size_t>(mirror[i])];
    at[i] = at[static_cast<std::size_t>(mirror[i])];
  }
  if (!DiscsDisjoint(z, radius)) return std::nullopt;
  return out;
}

}  // namespace locus::detail::aberth
