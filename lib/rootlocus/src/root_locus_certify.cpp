// The inclusion certificate of a checkpoint: the n located points of D + K N in n pairwise
// disjoint Weierstrass discs, each of which then holds exactly one root (root_locus_roots.cpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "locus/core/tolerances.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

namespace {

// 2^k as std::ldexp(1.0, k) gives it (from its bits where it is a normal double).
double Pow2(int k) {
  if (k >= -1022 && k <= 1023)
    return std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
  return std::ldexp(1.0, k);
}

// x = m 2^e with m in [0.5, 1), for a normal positive x (from its bits).
double SplitExponent(double x, int* e) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  *e += static_cast<int>((bits >> 52) & 0x7ff) - 1022;
  return std::bit_cast<double>((bits & ~(std::uint64_t{0x7ff} << 52)) |
                               (std::uint64_t{1022} << 52));
}

// |prod_{j != i} (z_i - z_j)| for every i, as modulus[i] 2^exponent[i], from the squared
// distances q_ij = |z_i - z_j|^2 (each formed once for its pair, kept in q as an n x n matrix):
// prod_j q_ij, square-rooted at the end. Where every q_ij is in [2^-64, 2^64] the products run
// in blocks of 8 factors, renormalised after each (no overflow or underflow within a block).
// Rounding: z_i - z_j componentwise, their squares and sum put at most 4 units of rounding
// (u = eps / 2) on each q_ij (with or without a fused multiply-add), the n - 2 products one
// each: after the square root at most (2.5 (n - 1) + 1) u on the modulus, below the 8 n eps
// of Certify's slack. False when a squared distance is not in [2^-64, 2^64] (coincident
// points, distances beyond 2^32 or below 2^-32): the caller then forms the products as
// complex numbers. *closest: the smallest q_ij (i != j; infinity for a single point).
bool PairProducts(const std::vector<Complex>& z, double* q, double* modulus, double* exponent,
                  double* closest) {
  const std::size_t n = z.size();
  double lo = 1.0, hi = 1.0, least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = z[i].real(), yi = z[i].imag();
    q[i * n + i] = 1.0;
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = xi - z[j].real(), dy = yi - z[j].imag();
      const double qq = dx * dx + dy * dy;
      q[i * n + j] = qq;
      q[j * n + i] = qq;
      least = std::min(least, qq);
      hi = std::max(hi, qq);
    }
  }
  lo = std::min(lo, least);
  *closest = least;
  if (!(lo >= 0x1p-64 && hi <= 0x1p64)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = q + i * n;
    double prod = 1.0;
    int e = 0;
    std::size_t j = 0;
    for (; j + 8 <= n; j += 8) {
      prod *= row[j] * row[j + 1] * row[j + 2] * row[j + 3] * row[j + 4] * row[j + 5] * row[j + 6] *
              row[j + 7];
      prod = SplitExponent(prod, &e);
    }
    for (; j < n; ++j) prod *= row[j];
    if (e % 2 != 0) {
      prod *= 2.0;
      e -= 1;
    }
    modulus[i] = std::sqrt(prod);
    exponent[i] = e / 2;  // exact in a double
  }
  return true;
}

// r 2^k (std::ldexp without its call where r 2^k is a normal double for certain).
double Scale2(double r, int k) {
  if (k >= -900 && k <= 900 && r >= 0x1p-100 && r <= 0x1p100) return r * Pow2(k);
  return std::ldexp(r, k);
}

// Whether f.Value(conj z) is conj(f.Value(z)) (up to the signs of zeros) for every z: its
// arithmetic takes each pair of conjugate roots as one real quadratic factor and every other
// root is real, so that each operation on the mirrored operands gives the mirrored result
// (round to nearest is symmetric under negation; the renormalisations read magnitudes only).
bool MirrorsValues(const Factored& f) {
  const std::vector<Factor>& rest = f.paired ? f.singles : f.factors;
  return std::all_of(rest.begin(), rest.end(),
                     [](const Factor& x) { return x.root.imag() == 0.0; });
}

}  // namespace

std::optional<double> Tracer::Certify(double mag, const std::vector<Complex>& at,
                                      const std::vector<PointValue>* values) const {
  // Weierstrass corrections W_i = C(z_i) / (lead(C) prod_{j != i} (z_i - z_j)) of C = D + K N
  // at the located points, C(z_i) in the factored form with its rounding bound; the discs
  // |s - z_i| <= n |W_i|, when pairwise disjoint, hold one root each (root_locus_roots.cpp).
  const int n = loop_.n;
  if (n < 1 || static_cast<int>(at.size()) != n) return std::nullopt;
  const double eps = tol::kEps;
  const double gain = Gain(mag);
  const bool proper = loop_.m == n;
  const double lead = proper ? loop_.fden.lead + gain * loop_.fnum.lead : loop_.fden.lead;
  const double lead_err =
      proper ? 2.0 * eps * (std::abs(loop_.fden.lead) + std::abs(gain * loop_.fnum.lead)) : 0.0;
  if (!(std::abs(lead) > 2.0 * lead_err) || !std::isfinite(lead)) return std::nullopt;
  const double slack = (1.0 + 8.0 * n * eps) / (1.0 - lead_err / std::abs(lead));
  // |lead| = lead_m 2^lead_e, lead_m in [0.5, 1).
  int lead_e = 0;
  const double lead_m = std::frexp(std::abs(lead), &lead_e);
  // One array, kept from call to call: the n x n squared distances, the products' mantissas,
  // exponents and radii, and per point evaluated here its bound on |C| and exponent (NaN: not
  // evaluated here).
  const std::size_t size = at.size();
  std::vector<double>& scratch = Scratch().certify;
  if (scratch.size() < size * size + 5 * size) scratch.resize(size * size + 5 * size);
  double* q = scratch.data();
  double* prod_m = q + size * size;
  double* prod_e = prod_m + size;
  double* radius = prod_e + size;
  double* num_at = radius + size;
  double* e_at = num_at + size;
  double closest = 0.0;
  const bool pairs = PairProducts(at, q, prod_m, prod_e, &closest);
  int mirrors = -1;  // MirrorsValues of D and N (formed when a point first asks)
  for (std::size_t i = 0; i < at.size(); ++i) {
    const Complex z = at[i];
    // D(z) and K N(z) over 2^e: the corrector's values at z where it located z (the same
    // numbers up to an exact power of two), else evaluated here; num bounds |C(z)| 2^-e.
    double num = 0.0;
    int e = 0;
    e_at[i] = std::numeric_limits<double>::quiet_NaN();
    if (values && i < values->size() && (*values)[i].known) {
      const Complex d = (*values)[i].d, k = (*values)[i].kn;
      e = (*values)[i].exponent;
      num = Modulus(d + k) + 4.0 * (n + 2) * eps * (Modulus(d) + Modulus(k));
    } else {
      // The mirror image conj(z) of a point evaluated here (a mirrored branch's node at a sync
      // checkpoint): where D and N evaluate symmetrically, its D and K N are z's conjugated,
      // whose moduli (all that num takes) are z's, and its exponent is z's.
      std::size_t j = i;  // (none)
      if (mirrors != 0 && z.imag() != 0.0) {
        j = 0;
        while (j < i &&
               !(!std::isnan(e_at[j]) && at[j].real() == z.real() && -at[j].imag() == z.imag()))
          ++j;
        if (j < i && mirrors < 0) mirrors = MirrorsValues(loop_.fden) && MirrorsValues(loop_.fnum);
      }
      if (j < i && mirrors == 1) {
        num = num_at[j];
        e = static_cast<int>(e_at[j]);
      } else {
        const ScaledComplex dv = loop_.fden.Value(z);
        ScaledComplex kv = loop_.fnum.Value(z);
        kv.mantissa *= gain;
        e = dv.exponent;
        if (kv.mantissa != 0.0) e = dv.mantissa != 0.0 ? std::max(e, kv.exponent) : kv.exponent;
        const Complex d = dv.mantissa * Pow2(dv.exponent - e);
        const Complex k = kv.mantissa == 0.0 ? Complex(0.0) : kv.mantissa * Pow2(kv.exponent - e);
        num = Modulus(d + k) + 4.0 * (n + 2) * eps * (Modulus(d) + Modulus(k));
        num_at[i] = num;
        e_at[i] = e;
      }
    }
    if (pairs) {
      // n |C(z)| / (|lead| |prod|): the mantissas' quotient (all in moderate ranges) times the
      // power of two; an underflow to below the smallest normal double is bounded by it.
      const double r = n * num / (lead_m * prod_m[i]) * slack;
      radius[i] = std::max(Scale2(r, e - lead_e - static_cast<int>(prod_e[i])),
                           r > 0.0 ? std::numeric_limits<double>::min() : 0.0);
    } else {
      ScaledComplex ratio;
      ratio.mantissa = num;
      ratio.exponent = e;
      ScaledComplex prod;
      prod.mantissa = lead;
      for (std::size_t j = 0; j < at.size(); ++j) {
        if (j == i) continue;
        if (at[j] == z) return std::nullopt;
        prod.Multiply(z - at[j]);
      }
      if (prod.mantissa == 0.0) return std::nullopt;
      radius[i] = n * Modulus(ratio.Ratio(prod)) * slack;
    }
    if (!std::isfinite(radius[i])) return std::nullopt;
  }
  if (pairs) {
    // Disjoint: |z_i - z_j| > (r_i + r_j) (1 + 4 eps) (DiscsDisjoint's test) from the squared
    // distances, with 8 eps more for their rounding: no square root. Every pair passes at once
    // when the closest one passes with twice the largest radius: (r_i + r_j) (1 + 12 eps),
    // rounded, is at most 2 r_max (1 + 12 eps), rounded (sums, products and squares of
    // non-negative doubles round monotonically), and q_ij >= the smallest q (the same
    // decision as testing every pair).
    const double r_max = *std::max_element(radius, radius + size);
    const double apart_max = (r_max + r_max) * (1.0 + 12.0 * eps);
    for (std::size_t i = 0; !(closest > apart_max * apart_max) && i < size; ++i) {
      for (std::size_t j = i + 1; j < size; ++j) {
        const double apart = (radius[i] + radius[j]) * (1.0 + 12.0 * eps);
        if (!(q[i * size + j] > apart * apart)) return std::nullopt;
      }
    }
  } else if (!DiscsDisjoint(at, std::vector<double>(radius, radius + size))) {
    return std::nullopt;
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < at.size(); ++i)
    worst = std::max(worst, radius[i] / loop_.LocalScale(at[i]));
  return worst;
}

}  // namespace locus::detail::trace
