#include "polynomial_aberth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>

#include "locus/core/detail/vector_math.hpp"
#include "locus/core/tolerances.hpp"
#include "polynomial_aberth_starts.hpp"
#include "polynomial_roots_detail.hpp"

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

// Real values snapped, the others paired with their mirror images into exact conjugates: the
// reals in their order, then each upper member (in its order) with its conjugate. In place (the
// reals go to slots at or below their own, the others are set aside first); z is left in an
// unspecified state when the pairing fails.
bool MakeConjugateSymmetric(std::vector<Complex>* z_io) {
  std::vector<Complex>& z = *z_io;
  const std::size_t n = z.size();
  SmallBuffer<Complex, 32> parts(n);  // the upper members from the front, the lower from the back
  std::size_t uppers = 0;
  std::size_t lowers = 0;
  std::size_t reals = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Complex v = z[k];
    if (std::abs(v.imag()) <= tol::kRealRoot * Abs(v)) {
      z[reals++] = Complex(v.real(), 0.0);
    } else if (v.imag() > 0.0) {
      parts[uppers++] = v;
    } else {
      parts[n - 1 - lowers++] = v;
    }
  }
  if (uppers != lowers) return false;
  // lower[j] = parts[n - 1 - j], in their order.
  SmallBuffer<char, 32> used(lowers);
  constexpr double kPairing2 = tol::kAberthPairing * tol::kAberthPairing;
  std::size_t w = reals;
  for (std::size_t t = 0; t < uppers; ++t) {
    const Complex u = parts[t];
    std::size_t best = lowers;
    double best_d2 = INFINITY;  // distances compared in squares: no hypot in the O(n^2) loop
    for (std::size_t j = 0; j < lowers; ++j) {
      if (used[j]) continue;
      const double d2 = Abs2(u - std::conj(parts[n - 1 - j]));
      if (d2 < best_d2) {
        best_d2 = d2;
        best = j;
      }
    }
    if (best == lowers || !(best_d2 <= kPairing2 * Abs2(u))) return false;
    used[best] = 1;
    const Complex m = 0.5 * (u + std::conj(parts[n - 1 - best]));
    z[w++] = m;
    z[w++] = std::conj(m);
  }
  return true;
}

// Given approximations made usable as starting points: a real one is moved off the real axis
// (alternately up and down, so that two of them can become a conjugate pair), and one that
// coincides with an earlier one is moved aside (the corrections divide by z_i - z_j).
std::vector<Complex> ConditionedStarts(std::span<const Complex> given) {
  std::vector<Complex> z(given.begin(), given.end());
  double up = 1.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double scale = kStartOffset * std::max(std::abs(z[i]), kStartFloor);
    if (z[i].imag() == 0.0) {
      z[i] += Complex(0.0, up * scale);
      up = -up;
    }
    for (int turn = 1; turn <= 16; ++turn) {
      const double near2 =
          kStartSame * kStartSame * std::max(Abs2(z[i]), kStartFloor * kStartFloor);
      const bool clash = std::any_of(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(i),
                                     [&](Complex v) { return Abs2(z[i] - v) <= near2; });
      if (!clash) break;
      z[i] += std::polar(scale, 0.7 + 1.3 * turn);
    }
  }
  return z;
}

template <bool kIndexed>
void NewtonRatiosAt(std::span<const double> q, double lead, const Complex* z,
                    const std::size_t* which, std::size_t count, Newton* out);

// The Newton ratios of a sweep at once (NewtonRatiosAt), for the members not done: a
// Gauss-Seidel sweep changes z[i] only at i's own turn, so each value is the one the turn would
// evaluate. Evaluated where they are and stored by index (no copies of the points or results).
class SweepRatios {
 public:
  explicit SweepRatios(std::size_t m) : nr_(m), which_(m) {}
  void Compute(std::span<const double> q, const std::vector<Complex>& z, const char* done) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      if (!done[i]) which_[count++] = i;
    }
    NewtonRatiosAt<true>(q, 1.0, z.data(), which_.data(), count, nr_.data());
  }
  const Newton& operator[](std::size_t i) const { return nr_[i]; }

 private:
  SmallBuffer<Newton, 32> nr_;
  SmallBuffer<std::size_t, 32> which_;
};

// The lanes of AberthTerms' and SymmetricAberthSum's loops: their arrays are padded to a
// multiple of them.
constexpr std::size_t kSumLanes = 4;

// The terms 1/(z - x_j) = (dr, -di) / (dr^2 + di^2), d = z - x_j, z = zr + j zim, for j < width,
// into tr[j] + j ti[j], weighted by w[j] (1 for the terms wanted, 0 at the excluded j and the
// padding: a term 0 / (its denominator + 1) = 0, an included one 1 / its denominator exactly,
// as Iterate's sum took them one at a time). The terms are independent of each other, so they
// vectorise (four divisions per instruction with AVX2); the caller adds them up in its own order.
LOCUS_AVX2_CLONES void AberthTerms(std::ptrdiff_t width, const double* w, double zr, double zim,
                                   const double* xr, const double* xi, double* tr, double* ti) {
#pragma omp simd
  for (std::ptrdiff_t j = 0; j < width; ++j) {
    const double dr = zr - xr[j];
    const double di = zim - xi[j];
    const double inv = w[j] / (dr * dr + di * di + (1.0 - w[j]));
    tr[j] = dr * inv;
    ti[j] = -di * inv;
  }
}

bool Iterate(std::span<const double> q, std::vector<Complex> z, std::vector<Complex>* roots) {
  const int n = static_cast<int>(q.size());
  if (n < 1 || q[0] == 0.0) return false;
  if (static_cast<int>(z.size()) != n) return false;
  SmallBuffer<char, 64> done_buffer(z.size());
  char* const done = done_buffer.data();
  // z as arrays for AberthTerms, padded to whole vectors, its weights and its terms (the padding
  // zero: value-initialized).
  const std::size_t width = (z.size() + kSumLanes - 1) / kSumLanes * kSumLanes;
  SmallBuffer<double, 160> parts(5 * width);
  double* const xr = parts.data();
  double* const xi = xr + width;
  double* const weight = xi + width;
  double* const tr = weight + width;
  double* const ti = tr + width;
  for (std::size_t j = 0; j < z.size(); ++j) {
    xr[j] = z[j].real();
    xi[j] = z[j].imag();
    weight[j] = 1.0;
  }
  const double stop = tol::kAberthStopFactor * n * std::numeric_limits<double>::epsilon();
  int remaining = n;
  SweepRatios ratios(z.size());
  for (int sweep = 0; sweep < tol::kAberthMaxSweeps && remaining > 0; ++sweep) {
    ratios.Compute(q, z, done);
    for (int i = 0; i < n; ++i) {
      const std::size_t ui = static_cast<std::size_t>(i);
      if (done[ui]) continue;
      const Complex zi = z[ui];
      const Newton& nr = ratios[ui];
      if (nr.backward <= stop) {
        done[ui] = true;
        --remaining;
        continue;
      }
      if (!nr.ok) return false;
      // sum over j != i of 1/(z_i - z_j), added up in the order of j.
      weight[ui] = 0.0;
      AberthTerms(static_cast<std::ptrdiff_t>(width), weight, zi.real(), zi.imag(), xr, xi, tr, ti);
      weight[ui] = 1.0;
      double sr = 0.0;
      double si = 0.0;
      for (std::size_t j = 0; j < ui; ++j) {
        sr += tr[j];
        si += ti[j];
      }
      for (std::size_t j = ui + 1; j < z.size(); ++j) {
        sr += tr[j];
        si += ti[j];
      }
      const Complex sum(sr, si);
      const Complex denom = 1.0 - nr.ratio * sum;
      const Complex step = denom != 0.0 ? Div(nr.ratio, denom) : nr.ratio;
      const Complex next = zi - step;
      if (!std::isfinite(next.real()) || !std::isfinite(next.imag())) return false;
      z[ui] = next;
      xr[ui] = next.real();
      xi[ui] = next.imag();
    }
  }
  if (remaining > 0) return false;
  if (!MakeConjugateSymmetric(&z)) return false;
  *roots = std::move(z);
  return true;
}

// sum over j != i of 1/(z - x_j) plus, for j >= reals, 1/(z - conj(x_j)) (an upper member's
// mirror image, z's own one included), z = zr + j zim, x_j = xr[j] + j xi[j], over j < width (m
// rounded up to a multiple of kSumLanes). direct[j] is 1 for j < m except 0 at j = i (the caller
// sets it) and for the padding, mirrored[j] 1 for reals <= j < m and 0 elsewhere. Summed in any
// order. Branch-free: an excluded term is 0 / (its denominator + 1), an included one 1 / its
// denominator exactly (a division under a condition does not vectorise, it could trap); the
// bounds as weight arrays (a bound `j >= reals` in the loop makes the compiler split it in two
// short ones, an index comparison takes 8 lanes of int or scalar int64 conversions) and the
// padding keep the whole sum in one 4-lane vector loop.
LOCUS_AVX2_CLONES Complex SymmetricAberthSum(std::ptrdiff_t width, const double* direct,
                                             const double* mirrored, double zr, double zim,
                                             const double* xr, const double* xi) {
  double sr = 0.0;
  double si = 0.0;
#pragma omp simd reduction(+ : sr, si)
  for (std::ptrdiff_t j = 0; j < width; ++j) {
    const double dr = zr - xr[j];
    const double d1 = zim - xi[j];
    const double d2 = zim + xi[j];
    const double w1 = direct[j];
    const double w2 = mirrored[j];
    const double inv1 = w1 / (dr * dr + d1 * d1 + (1.0 - w1));
    const double inv2 = w2 / (dr * dr + d2 * d2 + (1.0 - w2));
    sr += dr * (inv1 + inv2);
    si -= d1 * inv1 + d2 * inv2;
  }
  return {sr, si};
}

// The Gauss-Seidel Aberth iteration on a conjugate-symmetric set, each conjugate pair carried by
// its upper member: the first `reals` entries of z are real, the rest are upper members (Im > 0)
// whose mirror images are implied. Half the work of Iterate per sweep; a real member stays real
// (its correction is real when the set is symmetric), so roots that are complex where two real
// starts were, or real where a pair was, are not reached: false after `max_sweeps` sweeps.
bool IterateSymmetric(std::span<const double> q, int reals, int max_sweeps,
                      std::vector<Complex>* z_io, std::vector<Newton>* at_z) {
  std::vector<Complex>& z = *z_io;
  const int m = static_cast<int>(z.size());
  const int n = static_cast<int>(q.size());
  if (n < 1 || q[0] == 0.0 || reals + 2 * (m - reals) != n) return false;
  SmallBuffer<char, 64> done_buffer(z.size());
  // z as arrays for the vectorised sums, padded to whole vectors (zero: value-initialized).
  const std::size_t width = (z.size() + kSumLanes - 1) / kSumLanes * kSumLanes;
  SmallBuffer<double, 128> parts(4 * width);
  char* const done = done_buffer.data();
  double* const xr = parts.data();
  double* const xi = xr + width;
  double* const direct = xi + width;
  double* const mirrored = direct + width;
  for (std::size_t j = 0; j < z.size(); ++j) {
    xr[j] = z[j].real();
    xi[j] = z[j].imag();
    direct[j] = 1.0;
    mirrored[j] = static_cast<int>(j) >= reals ? 1.0 : 0.0;
  }
  const double stop = tol::kAberthStopFactor * n * std::numeric_limits<double>::epsilon();
  int remaining = m;
  SweepRatios ratios(z.size());
  for (int sweep = 0; sweep < max_sweeps && remaining > 0; ++sweep) {
    ratios.Compute(q, z, done);
    for (int i = 0; i < m; ++i) {
      if (done[static_cast<std::size_t>(i)]) continue;
      const Complex zi = z[static_cast<std::size_t>(i)];
      const Newton& nr = ratios[static_cast<std::size_t>(i)];
      if (nr.backward <= stop) {
        done[static_cast<std::size_t>(i)] = true;
        --remaining;
        continue;
      }
      if (!nr.ok) return false;
      // sum over every other root approximation of 1/(zi - zj), mirror images included.
      direct[i] = 0.0;  // no direct term of zi itself
      const Complex s = SymmetricAberthSum(static_cast<std::ptrdiff_t>(width), direct, mirrored,
                                           zi.real(), zi.imag(), xr, xi);
      direct[i] = 1.0;
      const Complex sum(s.real(), i < reals ? 0.0 : s.imag());
      const Complex ratio = i < reals ? Complex(nr.ratio.real(), 0.0) : nr.ratio;
      const Complex denom = 1.0 - ratio * sum;
      const Complex step = denom != 0.0 ? Div(ratio, denom) : ratio;
      Complex next = zi - step;
      if (i < reals) next = Complex(next.real(), 0.0);
      if (!std::isfinite(next.real()) || !std::isfinite(next.imag())) return false;
      if (i >= reals && !(next.imag() > 0.0)) return false;  // a pair would have to split
      z[static_cast<std::size_t>(i)] = next;
      xr[static_cast<std::size_t>(i)] = next.real();
      xi[static_cast<std::size_t>(i)] = next.imag();
    }
  }
  if (remaining > 0) return false;
  // A member is done when the Newton data of its value pass the test, and then stays: the
  // data are those at the values returned.
  at_z->resize(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) (*at_z)[i] = ratios[i];
  return true;
}

// Given approximations that are conjugate-symmetric (each non-real one with its mirror image
// within tol::kAberthPairing), as the reals followed by the upper members, with coincident ones
// moved apart (as ConditionedStarts does, keeping reals real and upper members above the axis);
// *reals gets their count. False when the set is not symmetric.
bool SymmetricStarts(std::span<const Complex> given, std::vector<Complex>* z, int* reals) {
  z->clear();
  z->reserve(given.size());  // room for the mirror images the caller appends
  std::size_t uppers = 0, lowers = 0;
  for (const Complex& v : given) {
    if (v.imag() == 0.0) {
      z->push_back(v);
    } else {
      ++(v.imag() > 0.0 ? uppers : lowers);
    }
  }
  if (uppers != lowers) return false;
  *reals = static_cast<int>(z->size());
  constexpr double kPairing2 = tol::kAberthPairing * tol::kAberthPairing;
  // Each upper member (in order) with the first unused lower one that mirrors it; the scan
  // starts past the prefix of used or non-lower entries (the same first match).
  SmallBuffer<char, 64> used(given.size());
  std::size_t first = 0;
  for (const Complex& u : given) {
    if (!(u.imag() > 0.0)) continue;
    while (first < given.size() && (!(given[first].imag() < 0.0) || used[first])) ++first;
    std::size_t j = first;
    while (j < given.size() && (!(given[j].imag() < 0.0) || used[j] ||
                                !(Abs2(u - std::conj(given[j])) <= kPairing2 * Abs2(u))))
      ++j;
    if (j == given.size()) return false;
    used[j] = 1;
    z->push_back(u);
  }
  for (std::size_t i = 0; i < z->size(); ++i) {
    Complex& v = (*z)[i];
    const bool real = static_cast<int>(i) < *reals;
    const double scale = kStartOffset * std::max(Abs(v), kStartFloor);
    for (int turn = 1; turn <= 16; ++turn) {
      const double near2 = kStartSame * kStartSame * std::max(Abs2(v), kStartFloor * kStartFloor);
      const bool clash = std::any_of(z->begin(), z->begin() + static_cast<std::ptrdiff_t>(i),
                                     [&](Complex w) { return Abs2(v - w) <= near2; });
      if (!clash) break;
      v += real ? Complex(turn % 2 ? scale : -scale, 0.0) : std::polar(scale, 0.7 + 1.3 * turn);
      if (!real && !(v.imag() > 0.0)) return false;
    }
  }
  return true;
}

}  // namespace

namespace {

// One Horner step for the value v = br + j bi, the derivative d = er + j ei and the sum s at
// x = xr + j xi (|x| = ax), for V = double (one point) or Double4 (four): the same operations in
// both, so HornerLanes' lanes are HornerOne's values. By reference only (a Double4 by value
// would change the calling convention between the AVX2 and baseline clones: -Wpsabi).
template <class V>
inline void HornerStep(const V& xr, const V& xi, const V& ax, double ck, V& br, V& bi, V& er, V& ei,
                       V& s) {
  const V ter = er * xr - ei * xi + br;  // d = d x + v
  const V tei = er * xi + ei * xr + bi;
  const V tbr = br * xr - bi * xi + ck;  // v = v x + c
  const V tbi = br * xi + bi * xr;
  er = ter;
  ei = tei;
  br = tbr;
  bi = tbi;
  s = s * ax + std::abs(ck);
}

// Horner for v = p(x), d = p'(x) and sum|c_k||x|^k over the coefficients first, c[0],
// c[stride], ..., c[(count - 1) stride], last, in real arithmetic (std::complex's multiplication
// checks every product for NaN and would call __muldc3; values here are finite until the final
// test). One point; HornerLanes does the same operations for several.
void HornerOne(double xr, double xi, double ax, double first, const double* c,
               std::ptrdiff_t stride, int count, double last, double* out) {
  double br = first, bi = 0.0, er = 0.0, ei = 0.0;
  double s = std::abs(first);
  for (int k = 0; k < count; ++k) HornerStep(xr, xi, ax, c[k * stride], br, bi, er, ei, s);
  HornerStep(xr, xi, ax, last, br, bi, er, ei, s);
  out[0] = br;
  out[1] = bi;
  out[2] = er;
  out[3] = ei;
  out[4] = s;
}

constexpr int kLanes = 4;

// HornerOne at kLanes points at once (lane p at xr[p] + j xi[p]; out[5 p ..] as HornerOne's): the
// same operations lane by lane (HornerStep on Double4, no fused multiply-add), so the same values
// as one point at a time. The whole state (v, d, the sum, for four points) stays in registers
// with AVX2.
LOCUS_AVX2_CLONES void HornerLanes(const double* xr_in, const double* xi_in, const double* ax_in,
                                   double first, const double* c, std::ptrdiff_t stride, int count,
                                   double last, double* out) {
  static_assert(kLanes == 4, "Double4 holds four lanes");
  Double4 xr, xi, ax;
  std::memcpy(&xr, xr_in, sizeof xr);
  std::memcpy(&xi, xi_in, sizeof xi);
  std::memcpy(&ax, ax_in, sizeof ax);
  const double a0 = std::abs(first);
  Double4 br = {first, first, first, first}, s = {a0, a0, a0, a0};
  Double4 bi = {0.0, 0.0, 0.0, 0.0}, er = bi, ei = bi;
  for (int k = 0; k < count; ++k) HornerStep(xr, xi, ax, c[k * stride], br, bi, er, ei, s);
  HornerStep(xr, xi, ax, last, br, bi, er, ei, s);
  for (int p = 0; p < kLanes; ++p) {
    out[5 * p] = br[p];
    out[5 * p + 1] = bi[p];
    out[5 * p + 2] = er[p];
    out[5 * p + 3] = ei[p];
    out[5 * p + 4] = s[p];
  }
}

// The Newton ratio, backward error and condition parts at z from the Horner values h (v, d, sum)
// of p in z (inner, |z| <= 1) or of the reversed polynomial in y = 1/z.
Newton FinishNewton(int n, bool inner, Complex z, double az2, const double* h) {
  const double vr = h[0], vi = h[1], dr = h[2], di = h[3], abs_sum = h[4];
  Newton out;
  out.backward = abs_sum > 0.0 ? std::sqrt(vr * vr + vi * vi) / abs_sum : 0.0;
  out.abs_sum = abs_sum;
  if (inner) {
    out.deriv_norm = az2 * (dr * dr + di * di);
    if (dr == 0.0 && di == 0.0) return out;
    out.ratio = Div({vr, vi}, {dr, di});
  } else {
    // r(y) = y^n p(1/y) = q_0 y^n + ... + q_{n-1} y + lead, y = 1/z:
    // p(z) / p'(z) = z r(y) / (n r(y) - y r'(y)).
    const Complex y = std::conj(z) / az2;
    const Complex rv(vr, vi);
    const Complex den = static_cast<double>(n) * rv -
                        Complex(y.real() * dr - y.imag() * di, y.real() * di + y.imag() * dr);
    // sum|p_k||z|^k = |z|^n abs_sum and |z| |p'(z)| = |z|^n |den|.
    out.deriv_norm = std::norm(den);
    if (den == 0.0) return out;
    out.ratio = Div(Complex(z.real() * vr - z.imag() * vi, z.real() * vi + z.imag() * vr), den);
  }
  out.ok = std::isfinite(out.ratio.real()) && std::isfinite(out.ratio.imag());
  return out;
}

}  // namespace

namespace {

// NewtonRatios at z[which[k]] into out[which[k]], k < count (without kIndexed: k itself).
template <bool kIndexed>
void NewtonRatiosAt(std::span<const double> q, double lead, const Complex* z,
                    const std::size_t* which, std::size_t count, Newton* out) {
  const int n = static_cast<int>(q.size());
  // p(z) from the leading coefficient down (lead, q[n-1], ..., q[1], then q[0]) for |z| <= 1;
  // the reversed polynomial in 1/z from q_0 up (q[0], q[1], ..., q[n-1], then lead) above.
  for (const bool inner : {true, false}) {
    const double first = inner ? lead : q[0];
    const double* c = inner ? q.data() + (n - 1) : q.data() + 1;
    const std::ptrdiff_t stride = inner ? -1 : 1;
    const double last = inner ? q[0] : lead;
    std::size_t index[kLanes];
    double xr[kLanes], xi[kLanes], ax[kLanes], h[5 * kLanes];
    int m = 0;
    auto flush = [&] {
      if (m == 1) {
        HornerOne(xr[0], xi[0], ax[0], first, c, stride, n - 1, last, h);
      } else if (m > 1) {
        for (int p = m; p < kLanes; ++p) xr[p] = xi[p] = ax[p] = 0.0;
        HornerLanes(xr, xi, ax, first, c, stride, n - 1, last, h);
      }
      for (int p = 0; p < m; ++p) {
        const Complex zp = z[index[p]];
        out[index[p]] = FinishNewton(n, inner, zp, Abs2(zp), h + 5 * p);
      }
      m = 0;
    };
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = kIndexed ? which[k] : k;
      const double az2 = Abs2(z[i]);
      if ((az2 <= 1.0) != inner) continue;
      if (inner) {
        xr[m] = z[i].real();
        xi[m] = z[i].imag();
        ax[m] = std::sqrt(az2);
      } else {
        const Complex y = std::conj(z[i]) / az2;
        xr[m] = y.real();
        xi[m] = y.imag();
        ax[m] = 1.0 / std::sqrt(az2);
      }
      index[m++] = i;
      if (m == kLanes) flush();
    }
    flush();
  }
}

}  // namespace

void NewtonRatios(std::span<const double> q, double lead, std::span<const Complex> z, Newton* out) {
  NewtonRatiosAt<false>(q, lead, z.data(), nullptr, z.size(), out);
}

Newton NewtonRatio(std::span<const double> q, double lead, Complex z) {
  const int n = static_cast<int>(q.size());
  const double az2 = Abs2(z);
  double h[5];
  if (az2 <= 1.0) {
    HornerOne(z.real(), z.imag(), std::sqrt(az2), lead, q.data() + (n - 1), -1, n - 1, q[0], h);
    return FinishNewton(n, true, z, az2, h);
  }
  const Complex y = std::conj(z) / az2;
  HornerOne(y.real(), y.imag(), 1.0 / std::sqrt(az2), q[0], q.data() + 1, 1, n - 1, lead, h);
  return FinishNewton(n, false, z, az2, h);
}

bool AberthRoots(std::span<const double> q, std::vector<Complex>* roots) {
  return Iterate(q, StartingPoints(q), roots);
}

bool AberthRoots(std::span<const double> q, std::span<const Complex> starts,
                 std::vector<Complex>* roots, std::vector<Newton>* at_roots) {
  if (at_roots) at_roots->clear();
  if (starts.size() != q.size()) return false;
  // Symmetric starts (a real polynomial's open-loop poles): first the half-work iteration on the
  // reals and upper members, then, when it does not settle, the full one from the same starts.
  std::vector<Complex> z;
  std::vector<Newton> at_z;
  at_z.reserve(q.size());  // room for the mirror images' data (see below)
  int reals = 0;
  std::vector<Complex> patterned;
  const std::span<const Complex> symmetric_starts =
      RealPatternStarts(q, starts, &patterned) ? std::span<const Complex>(patterned) : starts;
  if (SymmetricStarts(symmetric_starts, &z, &reals) &&
      IterateSymmetric(q, reals, tol::kAberthSymmetricSweeps, &z, &at_z)) {
    // The set is conjugate-symmetric by construction: what MakeConjugateSymmetric would return,
    // in its order, without its pairing search: the reals, the upper members within
    // tol::kRealRoot of the axis snapped to real (twice: for their mirror images), then each
    // other upper member with its mirror image. Assembled in place in z and at_z (their room for
    // n values is reserved): each pair from the last one down goes to slots at or above its own
    // (a pair takes two), so nothing is overwritten before it is read; the snapped values
    // (usually none) are set aside first.
    const std::size_t m = z.size();
    const std::size_t n = q.size();
    const std::size_t first_upper = static_cast<std::size_t>(reals);
    SmallBuffer<char, 64> snap(m);
    std::size_t snapped_count = 0;
    for (std::size_t i = first_upper; i < m; ++i) {
      snap[i] = std::abs(z[i].imag()) <= tol::kRealRoot * Abs(z[i]) ? 1 : 0;
      snapped_count += static_cast<std::size_t>(snap[i]);
    }
    SmallBuffer<Complex, 8> snapped(snapped_count);
    for (std::size_t i = first_upper, k = 0; i < m; ++i) {
      if (snap[i]) snapped[k++] = Complex(z[i].real(), 0.0);
    }
    z.resize(n);
    at_z.resize(n);
    std::size_t w = n;
    for (std::size_t i = m; i-- > first_upper;) {
      if (snap[i]) continue;
      const Complex v = z[i];
      const Newton at_v = at_z[i];
      Newton mirror = at_v;  // q real: q(conj x) = conj q(x)
      mirror.ratio = std::conj(mirror.ratio);
      w -= 2;
      z[w] = v;
      z[w + 1] = std::conj(v);
      at_z[w] = at_v;
      at_z[w + 1] = mirror;
    }
    for (std::size_t copy = 0; copy < 2; ++copy) {
      for (std::size_t k = 0; k < snapped_count; ++k) {
        z[first_upper + copy * snapped_count + k] = snapped[k];
        at_z[first_upper + copy * snapped_count + k] = Newton{};  // a moved value: no data
      }
    }
    *roots = std::move(z);
    if (at_roots) *at_roots = std::move(at_z);
    return true;
  }
  return Iterate(q, ConditionedStarts(starts), roots);
}

}  // namespace locus::detail
