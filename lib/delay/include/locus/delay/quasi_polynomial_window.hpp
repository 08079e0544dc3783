// The roots of the characteristic quasi-polynomial F(s, K) = D(s) + K N(s) e^(-sT) in a
// rectangle of the s-plane at one gain, certified by the argument principle, and the points of
// the rectangle's boundary where a root crosses it as K varies.
//
// Counting (CountRootsInWindow). The number of roots of F(., K) inside the rectangle, with their
// multiplicities, is the winding number of F along its boundary (counterclockwise). Each edge is
// walked in steps [a, a + h] with h |F_s|max <= |F(a)| / 2, where |F_s|max bounds |dF/ds| on the
// step from the absolute coefficients:
//   |F_s(z)| <= sum k |d_k| r^(k-1) + |K| e^(-T min Re z) (sum k |n_k| r^(k-1) + T sum |n_k| r^k),
// r = max |z| on the step (an endpoint). Then |F(z) - F(a)| <= |F(a)| / 2 on the step: F does not
// vanish there and arg F moves by less than pi/6, so the phase increment arg(F(a + h) / F(a)) of
// each step is exact and the sum over the boundary is 2 pi times the count (rounding aside: |F(a)|
// must exceed 1e3 eps times the scale of its terms, else the walk stops, "a root on the boundary").
//
// Roots (QuasiPolynomialRootsInWindow). QPmR's idea (Vyhlidal and Zitek, IEEE TAC 54(1), 2009):
// F on a grid of the rectangle; in each cell where both Re F and Im F change sign at the corners,
// Newton in s (QuasiPolynomialRoot) from the cell centre; the converged roots inside the rectangle
// are kept once each (seeds, e.g. continued branches, are polished first). The grid is halved
// until the distinct roots, each with its multiplicity (the count on a small square around it),
// add up to the boundary count; then `certified` is true. Otherwise the roots found are returned
// with certified = false and the reason.
//
// Boundary crossings (WindowBoundaryCrossings). A root of F(., K) lies on the boundary for a real
// K of the locus sign exactly where h(s) = -D(s) e^(sT) / N(s) is real with that sign: arg h = 0
// (K > 0) or pi (K < 0) mod 2 pi. Along each edge the phase of h is followed in steps whose length
// times the bound |d arg h / dt| <= sum 1/dist(step, p_i) + sum 1/dist(step, z_i) + T (poles p_i,
// zeros z_i) is at most 0.25 rad, so no level is stepped over; each level crossing is bisected to
// the last bit and polished by Newton in (free coordinate, K) (QuasiPolynomialRootAtFrequency on
// horizontal edges, QuasiPolynomialRootAtAbscissa on vertical ones). A crossing where the phase
// only touches a level (a root grazing the edge) is not found. `entering` says whether the root
// moves into the rectangle as |K| grows: from ds/dK = -F_K / F_s against the outward normal.
//
// Coordinates: re in 1/s, im in rad/s; gains are the signed K of D + K N e^(-sT).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/delay/quasi_polynomial.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {

/// A closed rectangle re_min <= Re s <= re_max, im_min <= Im s <= im_max of the s-plane.
struct SPlaneWindow {
  double re_min = 0.0;
  double re_max = 0.0;
  double im_min = 0.0;
  double im_max = 0.0;
  /// False (with the reason) unless all four are finite and re_min < re_max, im_min < im_max.
  bool IsValid(std::string* why) const;
  /// Inside or on the boundary, with `slack` (absolute) added on every side.
  bool Contains(Complex s, double slack = 0.0) const;
  /// max(re_max - re_min, im_max - im_min).
  double Size() const;
  /// "RE_MIN:RE_MAX,IM_MIN:IM_MAX", the --window form.
  std::string ToString() const;
};

/// The edges, counterclockwise: bottom (Im s = im_min), right (Re s = re_max), top, left.
enum class WindowEdge { kBottom = 0, kRight = 1, kTop = 2, kLeft = 3 };
/// "bottom", "right", "top", "left".
const char* WindowEdgeName(WindowEdge e);

/// The boundary count of roots of F(., K) inside the window (see the file comment).
struct WindowCount {
  bool ok = false;       ///< the walk closed: count is the number of roots inside
  int count = 0;         ///< with multiplicity
  long evaluations = 0;  ///< F evaluations spent
  std::string why;       ///< when not ok: a root on (or within rounding of) the boundary, or
                         ///< the evaluation bound reached
};
/// InputError for an invalid window. At most max_evaluations evaluations of F (<= 0: default).
WindowCount CountRootsInWindow(const QuasiPolynomial& q, double gain, const SPlaneWindow& window,
                               long max_evaluations = 0);

/// The roots of F(., K) in the window (see the file comment).
struct WindowRoots {
  std::vector<Complex> roots;  ///< repeated by multiplicity; sorted by Re, then Im
  int count = -1;              ///< the boundary count (-1 when the walk failed)
  bool certified = false;      ///< roots.size() == count, from disjoint polished roots
  std::string why;             ///< when not certified
  long evaluations = 0;
};
/// `seeds` are polished first (roots expected inside, e.g. the branches of a locus at K).
/// InputError for an invalid window.
WindowRoots QuasiPolynomialRootsInWindow(const QuasiPolynomial& q, double gain,
                                         const SPlaneWindow& window,
                                         std::span<const Complex> seeds = {});

/// A point where a root of F crosses the window's boundary, at its real gain.
struct WindowCrossing {
  Complex s;
  double gain = 0.0;  ///< signed K
  WindowEdge edge = WindowEdge::kBottom;
  bool entering = false;  ///< the root moves into the window as |K| grows
};
/// Every crossing of the locus of sign `negative` (K < 0 when true) on the window's boundary, at
/// any gain, ordered by |K| (see the file comment). `poles` and `zeros` are the roots of D and N
/// (for the phase bound). InputError for an invalid window or a pole or zero on its boundary.
std::vector<WindowCrossing> WindowBoundaryCrossings(const QuasiPolynomial& q,
                                                    const SPlaneWindow& window,
                                                    std::span<const Complex> poles,
                                                    std::span<const Complex> zeros,
                                                    bool negative = false);

}  // namespace locus
