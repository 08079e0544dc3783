// The boxes of Separate's tests (root_locus_separate.cpp): bounding boxes of nodes, of Hermite
// and law steps, where a split of a law step goes, and the index of every branch's step boxes.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <vector>

#include "locus/core/tolerances.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace::separation {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  static Box Everything() { return {-kInf, kInf, -kInf, kInf}; }
  [[gnu::always_inline]] void Add(Complex s) {
    x0 = std::min(x0, s.real());
    x1 = std::max(x1, s.real());
    y0 = std::min(y0, s.imag());
    y1 = std::max(y1, s.imag());
  }
  void Add(const Box& b) {
    x0 = std::min(x0, b.x0);
    x1 = std::max(x1, b.x1);
    y0 = std::min(y0, b.y0);
    y1 = std::max(y1, b.y1);
  }
  void Pad(double p) {
    x0 -= p;
    x1 += p;
    y0 -= p;
    y1 += p;
  }
  // Whether s is farther than d from the box (squared distances: no hypot in this loop). The
  // maxima are std::max({a, 0.0, b})'s left to right (NaN and signed zeros included), without
  // its initializer list. The tests are inlined (GCC left some as calls in Separate's loop).
  [[gnu::always_inline]] bool Farther(Complex s, double d) const {
    const double dx = std::max(std::max(x0 - s.real(), 0.0), s.real() - x1);
    const double dy = std::max(std::max(y0 - s.imag(), 0.0), s.imag() - y1);
    return dx * dx + dy * dy > d * d;
  }
  // Farther(s, d) from s's parts and d * d (formed once by a caller testing many boxes).
  [[gnu::always_inline]] bool FartherSq(double sx, double sy, double d2) const {
    const double dx = std::max(std::max(x0 - sx, 0.0), sx - x1);
    const double dy = std::max(std::max(y0 - sy, 0.0), sy - y1);
    return dx * dx + dy * dy > d2;
  }
  // FarBetween's test: Farther with 1e-12 of margin.
  [[gnu::always_inline]] bool FartherBetween(Complex s, double d) const {
    const double dx = std::max(std::max(x0 - s.real(), s.real() - x1), 0.0);
    const double dy = std::max(std::max(y0 - s.imag(), s.imag() - y1), 0.0);
    return dx * dx + dy * dy > d * d * (1.0 + 1e-12);
  }
  // Whether every point of `box` is farther than d from this box (the same test as Farther's,
  // from the nearest corners: as large or smaller at every point). An empty box is farther than
  // anything.
  [[gnu::always_inline]] bool Farther(const Box& box, double d) const {
    const double dx = std::max(std::max(x0 - box.x1, 0.0), box.x0 - x1);
    const double dy = std::max(std::max(y0 - box.y1, 0.0), box.y0 - y1);
    return dx * dx + dy * dy > d * d;
  }
  // Farther(box, d) from d * d.
  [[gnu::always_inline]] bool FartherSq(const Box& box, double d2) const {
    const double dx = std::max(std::max(x0 - box.x1, 0.0), box.x0 - x1);
    const double dy = std::max(std::max(y0 - box.y1, 0.0), box.y0 - y1);
    return dx * dx + dy * dy > d2;
  }
  [[gnu::always_inline]] bool Contains(Complex s) const {
    return s.real() >= x0 && s.real() <= x1 && s.imag() >= y0 && s.imag() <= y1;
  }
};

// Modulus (root_locus_detail.hpp), the same operations, inlined in Separate's loops (GCC left
// Modulus as a call there).
[[gnu::always_inline]] inline double Mod(Complex z) {
  const double n = z.real() * z.real() + z.imag() * z.imag();
  if (n > 1e-290 && n < 1e290) [[likely]]
    return std::sqrt(n);
  return Modulus(z);
}

// Moduli bounded above by |re| + |im| (no square roots in these tests).
inline double L1(Complex z) {
  return std::abs(z.real()) + std::abs(z.imag());
}

// Whether (after - 1, after) are the nodes n0, n1 around t that Interpolate and FarBetween take
// for `after` (nodes[after - 1].t <= t < nodes[after].t): neither special, n1 not placed by a
// repair. Otherwise they decide nothing there or give a node's exact point.
[[gnu::always_inline]] inline bool PlainPair(const std::vector<Node>& nodes, std::size_t after) {
  return after >= 1 && after < nodes.size() && !nodes[after - 1].special && !nodes[after].special &&
         !nodes[after].jump;
}

// FarBetween's box of the Hermite step (n0, n1) (see there).
[[gnu::always_inline]] inline Box HermiteBox(const Node& n0, const Node& n1, double chord,
                                             double scale_floor) {
  const double h = std::abs(n1.t - n0.t);
  const double bulge = (4.0 / 27.0) * h * (L1(n0.v) + L1(n1.v));
  const double local = std::max({L1(n0.s), L1(n1.s), scale_floor});
  const double pad = (bulge + 4.0 * chord * (local + bulge)) * (1.0 + 1e-12);
  return {std::min(n0.s.real(), n1.s.real()) - pad, std::max(n0.s.real(), n1.s.real()) + pad,
          std::min(n0.s.imag(), n1.s.imag()) - pad, std::max(n0.s.imag(), n1.s.imag()) + pad};
}

// The box of a law step (n0, n1) that Separate's interpolated test needs. Its interpolant
// c + (s0 - c) ((K - Kp) / (K0 - Kp))^e at the gains K between K0 and K1 runs along the segment
// from s0 to c + (s0 - c) u1, u1 = ((K1 - Kp) / (K0 - Kp))^e (u is monotone in K); it is computed
// within 1e-12 of |c| + |s0 - c| max(1, u1), far above the rounding of the interpolant and of
// the gains. The box is padded further by Separate's margin 4 chord LocalScale at any of its
// points: a point farther than d from it is farther than d from the interpolant less that
// margin, and from n0. None when the law's base is not positive or the values are not finite.
inline std::optional<Box> LawBox(const Node& n0, const Node& n1, double chord, double scale_floor) {
  const Law& law = *n1.law;
  const double base = (n1.gain - law.pivot) / (n0.gain - law.pivot);
  if (!(base > 0.0)) return std::nullopt;
  const double u1 = std::pow(base, law.exponent);
  const Complex d0 = n0.s - law.centre;
  const double size = L1(law.centre) + L1(d0) * std::max(1.0, u1);
  if (!std::isfinite(u1) || !std::isfinite(size)) return std::nullopt;
  const double rounding = 1e-12 * size;
  Box box;
  box.Add(n0.s);
  box.Add(law.centre + d0 * u1);
  const double local = std::max(std::max(std::abs(box.x0), std::abs(box.x1)) +
                                    std::max(std::abs(box.y0), std::abs(box.y1)) + 2.0 * rounding,
                                scale_floor);
  box.Pad(rounding + 4.0 * chord * local * (1.0 + 1e-9));
  return box;
}

// Where a split of the law step (n0, n1) goes: the bisection on the predictor asks at each
// midpoint t whether |P(t) - s0| < want, P(t) = c + (s0 - c) u(t), u(t) = ((K - Kp) /
// (K0 - Kp))^e, K = sign e^t. |P - s0| = |s0 - c| |u - 1| grows with t (u is monotone and
// starts at 1), so the answer is t < t* with u(t*) = 1 +- want / |s0 - c|, formed here in
// closed form, except within `margin` of t* (the rounding of P, of the comparison and of t*,
// with a factor 16 on their bounds): the bisection evaluates P only there, and takes the same
// halves as evaluating it at every midpoint. None when t* is not formed with a margin below an
// eighth of the step (the bisection then evaluates every midpoint).
struct Crossing {
  double t = 0.0;
  double margin = 0.0;
};

inline std::optional<Crossing> LawCrossing(const Node& n0, const Node& n1, double want,
                                           double sign) {
  constexpr double eps = tol::kEps;
  const Law& law = *n1.law;
  const double kp = law.pivot, e = law.exponent;
  const double k0 = n0.gain - kp;
  const double rho1 = (n1.gain - kp) / k0;
  if (!(rho1 > 0.0) || e == 0.0 || !(want > 0.0)) return std::nullopt;
  const Complex d0 = n0.s - law.centre;
  const double dist = Modulus(d0);
  const double u1 = std::pow(rho1, e);
  if (!(dist > 0.0) || !std::isfinite(u1) || u1 == 1.0) return std::nullopt;
  const double u = u1 > 1.0 ? 1.0 + want / dist : 1.0 - want / dist;
  if (!(u > 0.0)) return std::nullopt;
  const double rho = std::pow(u, 1.0 / e);
  const double k = kp + rho * k0;
  if (!(k * sign > 0.0) || !std::isfinite(k)) return std::nullopt;
  const double t = std::log(std::abs(k));
  const double h = n1.t - n0.t;
  // d|P - s0|/dt = |s0 - c| |e| u |K / (K - Kp)| at t*; the rounding of |P - s0| there (P's
  // terms, and u through K - Kp and the power) over that slope, and the rounding of t* itself.
  const double rel_k = (std::abs(k) + std::abs(kp)) / std::abs(k - kp);
  const double slope = dist * std::abs(e) * u * std::abs(k) / std::abs(k - kp);
  const double error =
      8.0 * eps *
      (L1(law.centre) + L1(n0.s) + L1(d0) * std::max(u, 1.0) * (2.0 + std::abs(e) * rel_k));
  const double t_error = 8.0 * eps *
                         ((1.0 + std::abs(std::log(u) / e)) * rho * std::abs(k0) / std::abs(k) +
                          std::abs(kp) / std::abs(k) + std::abs(t) + 1.0);
  const double margin = 16.0 * (error / slope + t_error) + 1e-12 * std::abs(h);
  if (!std::isfinite(t) || !std::isfinite(margin) || !(margin < 0.125 * std::abs(h)))
    return std::nullopt;
  return Crossing{t, margin};
}

// Where a split of the Hermite step (n0, n1) goes: the bisection asks at each midpoint t
// whether |P(t) - s0| < want, P the cubic Hermite predictor. P(t) - s0 is the cubic
// c1 tau + c2 tau^2 + c3 tau^3 in tau = (t - t0) / h, c1 = h v0, c2 = 3 (s1 - s0) - 2 h v0 -
// h v1, c3 = -2 (s1 - s0) + h v0 + h v1, whose modulus (a few operations) answers where it is
// more than `slack` from want: slack, 1e-9 of the terms' sizes (|s0|, |s1|, |h v0|, |h v1|)
// and of want, is far above the rounding of either form (a few dozen eps of those sizes for
// tau in [0, 1]), so the answer is the predictor's. Within slack, or where the values are not
// finite (NaN compares false), the predictor decides (-1).
struct HermiteGap {
  Complex c1, c2, c3;
  double t0 = 0.0, h = 0.0, slack = -1.0;
  HermiteGap(const Node& n0, const Node& n1, double want) : t0(n0.t), h(n1.t - n0.t) {
    const Complex hv0 = h * n0.v, hv1 = h * n1.v, delta = n1.s - n0.s;
    c1 = hv0;
    c2 = 3.0 * delta - 2.0 * hv0 - hv1;
    c3 = -2.0 * delta + hv0 + hv1;
    const double size = L1(n0.s) + L1(n1.s) + L1(hv0) + L1(hv1) + std::abs(want);
    if (std::isfinite(size) && std::isfinite(L1(c2) + L1(c3))) slack = 1e-9 * size;
  }
  // 1: |P(t) - s0| < want, 0: not, -1: not decided here.
  [[gnu::always_inline]] int Below(double t, double want) const {
    if (!(slack >= 0.0)) return -1;
    const double tau = (t - t0) / h;
    const Complex q = ((c3 * tau + c2) * tau + c1) * tau;
    const double f = std::sqrt(q.real() * q.real() + q.imag() * q.imag());
    if (f < want - slack) return 1;
    if (f > want + slack) return 0;
    return -1;
  }
};

// Where every branch is indexed for one Separate call: the slabs of gain, per branch its nodes'
// gains (for the cursors), the box of each of its steps that can hold a tested gain, and the
// union of those boxes per slab.
enum class SpanKind : unsigned char { kUnknown, kNone, kHermite, kLaw };

struct Span {
  Box box;
  SpanKind kind = SpanKind::kUnknown;
};

// Per slab of the tested branch: the box of its steps' first points, their longest step and
// lowest gain.
struct Slab {
  Box reach;
  double ell = 0.0;
  double t = kInf;
};

struct SpanIndex {
  const std::vector<Node>* nodes = nullptr;
  std::size_t first = 0;    // the first node whose t exceeds the lowest tested gain
  std::vector<Span> span;   // span[m - first]: the step (nodes[m - 1], nodes[m]), formed once
  double cover_lo = kInf;   // the first non-special node's t
  double cover_hi = -kInf;  // the last node's t
  // Below this t the branch is on its start expansion from its pole (not started yet: the
  // special start node and a pole); -inf for any other branch.
  double start_t = -kInf;
  double chord = 0.0, scale_floor = 0.0;
  // The branch's box over the segment, the steps tested (from .. to - 1: nodes[from].t is the
  // last at or below t_from, nodes[to].t the last at or below t_to), the cursor (the first node
  // after the tested n0's t) and the stamps of its interpolant and located point at that n0.
  Box box;
  std::size_t from = 0, to = 0;
  std::size_t after = 0;
  unsigned ip_stamp = 0, at_stamp = 0;
  Slab whole;  // the slab of a single-slab call (a branch not mirrored)
  const Span& Of(std::size_t m) {
    Span& sp = span[m - first];
    if (sp.kind != SpanKind::kUnknown) return sp;
    sp.kind = SpanKind::kNone;
    const std::vector<Node>& n = *nodes;
    if (!PlainPair(n, m)) return sp;
    if (!n[m].law) {
      sp = {HermiteBox(n[m - 1], n[m], chord, scale_floor), SpanKind::kHermite};
    } else if (const std::optional<Box> law = LawBox(n[m - 1], n[m], chord, scale_floor)) {
      sp = {*law, SpanKind::kLaw};
    }
    return sp;
  }
  const Span* At(std::size_t after_node) {
    return after_node >= first && after_node < nodes->size() ? &Of(after_node) : nullptr;
  }
  bool Covers(double at) const { return cover_hi >= at && cover_lo <= at; }
};

// FarBetween's test (see there), inlined in Separate's loop.
[[gnu::always_inline]] inline bool FarBetweenNodes(const std::vector<Node>& nodes,
                                                   std::size_t after, Complex s, double d,
                                                   double chord, double scale_floor) {
  if (!PlainPair(nodes, after) || nodes[after].law) return false;
  return HermiteBox(nodes[after - 1], nodes[after], chord, scale_floor).FartherBetween(s, d);
}

}  // namespace locus::detail::trace::separation
