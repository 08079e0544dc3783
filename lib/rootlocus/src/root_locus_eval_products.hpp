// The factored products of the root locus's evaluation (root_locus_eval.cpp, which alone
// includes this header): products with a running binary exponent and their log-derivative sums,
// factor by factor and, for a Factored whose factors are all simple, two factors at a time in
// the lanes of a vector of two doubles (the same doubles as factor by factor).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "root_locus_detail.hpp"

namespace locus::detail {

namespace {

constexpr double kRenormHigh = 0x1p200;
constexpr double kRenormLow = 0x1p-200;

// Moves the binary exponent of max(|re|, |im|) into *exponent (the slow path, out of line, the
// parts by value so that the caller's stay in registers): e as frexp gives it, read from the bits
// of a normal mag, and the product by 2^-e exact (or correctly rounded where a part becomes
// subnormal), as ldexp's, while 2^-e is a normal double; frexp and ldexp beyond (subnormal mag,
// e > 1022).
[[gnu::noinline]] Complex Rescale(double re, double im, int* exponent, double mag) {
  if (!(mag > 0.0) || !std::isfinite(mag)) return {re, im};
  if (mag >= std::numeric_limits<double>::min()) {
    const int e = static_cast<int>((std::bit_cast<std::uint64_t>(mag) >> 52) & 0x7ff) - 1022;
    if (e <= 1022) {
      const double p = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - e) << 52);
      *exponent += e;
      return {re * p, im * p};
    }
  }
  int e = 0;
  std::frexp(mag, &e);
  *exponent += e;
  return {std::ldexp(re, -e), std::ldexp(im, -e)};
}

// Keeps re + j im within [2^-200, 2^200] by moving a power of two into *exponent (inline: two
// comparisons per factor on the common path).
inline void Renormalize(double* re, double* im, int* exponent) {
  const double mag = std::max(std::abs(*re), std::abs(*im));
  if (mag > kRenormHigh || mag < kRenormLow) [[unlikely]] {
    const Complex z = Rescale(*re, *im, exponent, mag);
    *re = z.real();
    *im = z.imag();
  }
}

void Renormalize(ScaledComplex* z) {
  double re = z->mantissa.real();
  double im = z->mantissa.imag();
  Renormalize(&re, &im, &z->exponent);
  z->mantissa = Complex(re, im);
}

// (re + j im) *= (qr + j qi) in real arithmetic (no __muldc3), then renormalised.
[[gnu::always_inline]] inline void Multiply(double* re, double* im, int* exponent, double qr,
                                            double qi) {
  const double r = *re * qr - *im * qi;
  *im = *re * qi + *im * qr;
  *re = r;
  Renormalize(re, im, exponent);
}

// (re + j im) *= (qr + j qi)^m, then renormalised (inline; the simple factor, m = 1, is Multiply).
inline void MultiplyPower(double* re, double* im, int* exponent, double qr, double qi, int m) {
  if (m == 1) [[likely]] {
    Multiply(re, im, exponent, qr, qi);
    return;
  }
  double r = *re, i = *im;
  for (int k = 0; k < m; ++k) {
    const double t = r * qr - i * qi;
    i = r * qi + i * qr;
    r = t;
  }
  Renormalize(&r, &i, exponent);
  *re = r;
  *im = i;
}

Complex Ldexp(Complex z, int e) {
  // z 2^e: a product by an exact power of two (one correctly rounded multiplication, as
  // ldexp) while 2^e is a normal double; ldexp beyond.
  if (e == 0) return z;
  if (e >= -1022 && e <= 1023) {
    const double p = std::bit_cast<double>(static_cast<std::uint64_t>(e + 1023) << 52);
    return {z.real() * p, z.imag() * p};
  }
  return {std::ldexp(z.real(), e), std::ldexp(z.imag(), e)};
}

#if defined(__GNUC__) && !defined(__clang__)
// GCC's SLP vectorizer packs pieces of the pair loop into vector registers with as many shuffles
// as it saves (measured: 85 instructions per pair with it, fewer without).
#define LOCUS_NO_SLP __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define LOCUS_NO_SLP
#endif

// A paired Factored's product (mantissa re + j im times 2^exponent) and its log-derivative sums
// sum m / (s - r) = a and sum m / (s - r)^2 = b.
struct ProductSums {
  double re = 0.0, im = 0.0;
  int exponent = 0;
  double ar = 0.0, ai = 0.0, br = 0.0, bi = 0.0;
};

// A simple f (every multiplicity 1: PairedProductSums' and the others' loops below without the
// multiplicities, the same arithmetic) two factors at a time. The terms of factors k and k + 1 of
// a group (f's singles, f's pairs) are formed in the two lanes of a vector of two doubles (the
// roots from Factored::RootLanes; an odd group's last lane a copy of its other, formed and not
// used), each lane by the same IEEE operations as the scalar loops (GCC vector extensions; SSE2
// on x86-64, no contraction), so the same doubles; the sums and the product take lane 0 then
// lane 1, in the order of the factors, the sums (ar, ai) and (br, bi) as the lanes of one vector
// each and the product in scalars. The product's renormalisation is Renormalize's, in line where
// Rescale needs no call (RescaleInline); where it does, the first path (in line in
// EvaluateCharacteristic) stops at that factor and an out-of-line one renormalises and goes on
// (ProductSumsFrom and the like): no call in the first path's loops, whose invariants then stay
// in registers. An evaluation of D + K N, callees included: row 6 707 instructions before, 655
// so; order 30 1414 before, 1147 so.
using V2 = double __attribute__((vector_size(16)));

// Two doubles at p, 16-byte aligned (RootLanes is): GCC is told so (one aligned load); clang 14
// is not (its code generation for __builtin_assume_aligned crashes under
// -fsanitize=alignment, the fuzzers' build).
inline V2 LoadLanes(const double* p) {
  V2 v;
#if defined(__clang__)
  std::memcpy(&v, p, sizeof v);
#else
  std::memcpy(&v, __builtin_assume_aligned(p, 16), sizeof v);
#endif
  return v;
}

inline V2 LaneRe(const Factored::RootLanes& l) {
  return LoadLanes(l.re);
}

inline V2 LaneIm(const Factored::RootLanes& l) {
  return LoadLanes(l.im);
}

// The range test of Renormalize on the bit patterns (shifted left by one: the sign bit out, the
// order of the magnitudes kept): the same answer for every pair of numbers, and "out of range"
// also where a part is NaN (RescaleInline or Renormalize then decide, as Renormalize does). In
// general registers: it leaves the vector registers to the terms (row 6: 1% of a RootLocus call
// less than with Renormalize's comparisons).
constexpr std::uint64_t kRenormLowBits = std::bit_cast<std::uint64_t>(kRenormLow) << 1;
constexpr std::uint64_t kRenormSpanBits =
    (std::bit_cast<std::uint64_t>(kRenormHigh) << 1) - kRenormLowBits;

[[gnu::always_inline]] inline bool InRange(double re, double im) {
  const std::uint64_t x =
      std::max(std::bit_cast<std::uint64_t>(re) << 1, std::bit_cast<std::uint64_t>(im) << 1);
  return x - kRenormLowBits <= kRenormSpanBits;
}

// Renormalize where Rescale needs no call: a normal mag below 2^1022 (the product by the power of
// two 2^-e of Rescale, the same doubles). False, the parts unchanged, where Rescale's other cases
// are (zero, subnormal, huge or non-finite mag).
[[gnu::always_inline]] inline bool RescaleInline(double* re, double* im, int* exponent) {
  const double mag = std::max(std::abs(*re), std::abs(*im));
  if (!(mag > kRenormHigh || mag < kRenormLow)) return true;  // a NaN part: as Renormalize
  if (!(mag >= std::numeric_limits<double>::min() && mag < 0x1p1022)) return false;
  const int e = static_cast<int>((std::bit_cast<std::uint64_t>(mag) >> 52) & 0x7ff) - 1022;
  const double p = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - e) << 52);
  *exponent += e;
  *re *= p;
  *im *= p;
  return true;
}

// Multiply: false where its renormalisation needs Rescale's call (the parts as Multiply forms
// them before it).
[[gnu::always_inline]] inline bool MultiplyInRange(double* re, double* im, int* exponent, double qr,
                                                   double qi) {
  const double r = *re * qr - *im * qi;
  *im = *re * qi + *im * qr;
  *re = r;
  if (InRange(*re, *im)) [[likely]]
    return true;
  return RescaleInline(re, im, exponent);
}

[[gnu::always_inline]] inline bool MultiplyRealInRange(double* re, int* exponent, double q) {
  *re *= q;
  if ((std::bit_cast<std::uint64_t>(*re) << 1) - kRenormLowBits <= kRenormSpanBits) [[likely]]
    return true;
  double im = 0.0;
  return RescaleInline(re, &im, exponent);
}

struct SingleLanes {
  V2 dr, di, cr, ci, tr, ti;
};
[[gnu::always_inline]] inline SingleLanes SingleTerms(const Factored::RootLanes& l, V2 sr, V2 si) {
  const V2 dr = sr - LaneRe(l), di = si - LaneIm(l);
  const V2 inv = 1.0 / (dr * dr + di * di);
  const V2 cr = dr * inv, ci = -di * inv;
  return {dr, di, cr, ci, cr * cr - ci * ci, 2.0 * cr * ci};
}

struct PairLanes {
  V2 qr, qi, lr, li, tr, ti;
};
[[gnu::always_inline]] inline PairLanes PairTerms(const Factored::RootLanes& l, V2 sr, V2 si) {
  const V2 a = sr - LaneRe(l);
  const V2 b = si - LaneIm(l), c = si + LaneIm(l);
  const V2 bc = b + c;
  const V2 qr = a * a - b * c, qi = a * bc;
  const V2 inv = 1.0 / (qr * qr + qi * qi);
  const V2 pr = qr * inv, pi = -qi * inv;
  const V2 a2 = 2.0 * a;
  const V2 lr = a2 * pr - bc * pi;
  const V2 li = a2 * pi + bc * pr;
  return {qr, qi, lr, li, lr * lr - li * li - 2.0 * pr, 2.0 * lr * li - 2.0 * pi};
}

// PairedProductSums of a simple f up to the first factor whose renormalisation needs Rescale's
// call: its index (its terms summed, *out's product as Multiply forms it before renormalising),
// or the number of factors when none does (*out complete).
[[gnu::always_inline]] inline std::size_t LaneProductSums(const Factored& f, double sr, double si,
                                                          ProductSums* out) {
  const V2 vr = {sr, sr}, vi = {si, si};
  double re = f.lead, im = 0.0;
  int exponent = 0;
  V2 a = {0.0, 0.0}, b = {0.0, 0.0};  // (ar, ai), (br, bi)
  const std::size_t ns = f.singles.size(), np = f.pairs.size();
  auto stop = [&](std::size_t at) __attribute__((always_inline)) {
    *out = {re, im, exponent, a[0], a[1], b[0], b[1]};
    return at;
  };
  const Factored::RootLanes* begin = f.single_lanes.data();
  const Factored::RootLanes* l = begin;
  for (const Factored::RootLanes* end = begin + ns / 2; l != end; ++l) {
    const SingleLanes t = SingleTerms(*l, vr, vi);
    a += V2{t.cr[0], t.ci[0]};
    b += V2{t.tr[0], t.ti[0]};
    if (!MultiplyInRange(&re, &im, &exponent, t.dr[0], t.di[0])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin));
    a += V2{t.cr[1], t.ci[1]};
    b += V2{t.tr[1], t.ti[1]};
    if (!MultiplyInRange(&re, &im, &exponent, t.dr[1], t.di[1])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (ns % 2 != 0) {
    const SingleLanes t = SingleTerms(*l, vr, vi);
    a += V2{t.cr[0], t.ci[0]};
    b += V2{t.tr[0], t.ti[0]};
    if (!MultiplyInRange(&re, &im, &exponent, t.dr[0], t.di[0])) [[unlikely]]
      return stop(ns - 1);
  }
  begin = f.pair_lanes.data();
  l = begin;
  for (const Factored::RootLanes* end = begin + np / 2; l != end; ++l) {
    const PairLanes t = PairTerms(*l, vr, vi);
    a += V2{t.lr[0], t.li[0]};
    b += V2{t.tr[0], t.ti[0]};
    if (!MultiplyInRange(&re, &im, &exponent, t.qr[0], t.qi[0])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin));
    a += V2{t.lr[1], t.li[1]};
    b += V2{t.tr[1], t.ti[1]};
    if (!MultiplyInRange(&re, &im, &exponent, t.qr[1], t.qi[1])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (np % 2 != 0) {
    const PairLanes t = PairTerms(*l, vr, vi);
    a += V2{t.lr[0], t.li[0]};
    b += V2{t.tr[0], t.ti[0]};
    if (!MultiplyInRange(&re, &im, &exponent, t.qr[0], t.qi[0])) [[unlikely]]
      return stop(ns + np - 1);
  }
  return stop(ns + np);
}

// After LaneProductSums stopped at factor k: Renormalize there (Rescale's call), then the lanes
// from factor k + 1 on (entering a lane at its second factor where k + 1 is odd in its group),
// as often as that recurs (out of line; the parts by value: the caller's stay in registers).
[[gnu::noinline]] ProductSums ProductSumsFrom(const Factored& f, double sr, double si,
                                              std::size_t k, double re, double im, int exponent,
                                              double ar, double ai, double br, double bi) {
  const V2 vr = {sr, sr}, vi = {si, si};
  V2 a = {ar, ai}, b = {br, bi};
  const std::size_t ns = f.singles.size(), n = ns + f.pairs.size();
  // The lanes from factor i on (entering a lane at its second factor where i is odd in its
  // group): the index of the next factor whose renormalisation is due, or n.
  auto lanes = [&](std::size_t i) __attribute__((always_inline)) {
    while (i < ns) {
      const SingleLanes t = SingleTerms(f.single_lanes[i / 2], vr, vi);
      if (i % 2 == 0) {
        a += V2{t.cr[0], t.ci[0]};
        b += V2{t.tr[0], t.ti[0]};
        if (!MultiplyInRange(&re, &im, &exponent, t.dr[0], t.di[0])) return i;
        if (++i == ns) break;
      }
      a += V2{t.cr[1], t.ci[1]};
      b += V2{t.tr[1], t.ti[1]};
      if (!MultiplyInRange(&re, &im, &exponent, t.dr[1], t.di[1])) return i;
      ++i;
    }
    while (i < n) {
      const std::size_t j = i - ns;
      const PairLanes t = PairTerms(f.pair_lanes[j / 2], vr, vi);
      if (j % 2 == 0) {
        a += V2{t.lr[0], t.li[0]};
        b += V2{t.tr[0], t.ti[0]};
        if (!MultiplyInRange(&re, &im, &exponent, t.qr[0], t.qi[0])) return i;
        if (++i == n) break;
      }
      a += V2{t.lr[1], t.li[1]};
      b += V2{t.tr[1], t.ti[1]};
      if (!MultiplyInRange(&re, &im, &exponent, t.qr[1], t.qi[1])) return i;
      ++i;
    }
    return n;
  };
  do {
    Renormalize(&re, &im, &exponent);
    k = lanes(k + 1);
  } while (k < n);
  return {re, im, exponent, a[0], a[1], b[0], b[1]};
}

// Factored::Evaluate's arithmetic for a paired f (inline: EvaluateCharacteristic forms D's and
// N's in its own frame). A conjugate pair (r, conj r) is one factor (see Factored::Evaluate).
LOCUS_NO_SLP [[gnu::always_inline]] inline void PairedProductSums(const Factored& f, double sr,
                                                                  double si, ProductSums* out) {
  if (f.factors.empty()) {  // a constant (an all-pole loop's N)
    *out = {f.lead, 0.0, 0, 0.0, 0.0, 0.0, 0.0};
    return;
  }
  if (f.simple) [[likely]] {
    // Every factor simple: the loops below without multiplicities (the same arithmetic), two
    // factors at a time.
    const std::size_t k = LaneProductSums(f, sr, si, out);
    if (k < f.singles.size() + f.pairs.size()) [[unlikely]]
      *out = ProductSumsFrom(f, sr, si, k, out->re, out->im, out->exponent, out->ar, out->ai,
                             out->br, out->bi);
    return;
  }
  double re = f.lead, im = 0.0;
  int exponent = 0;
  double ar = 0.0, ai = 0.0, br = 0.0, bi = 0.0;
  // Each term times its multiplicity (m * x = x exactly for a simple factor).
  for (const Factor& x : f.singles) {
    const double dr = sr - x.root.real(), di = si - x.root.imag();
    MultiplyPower(&re, &im, &exponent, dr, di, x.multiplicity);
    const double inv = 1.0 / (dr * dr + di * di);
    const double cr = dr * inv, ci = -di * inv;
    const double tr = cr * cr - ci * ci, ti = 2.0 * cr * ci;
    const double m = static_cast<double>(x.multiplicity);
    ar += m * cr;
    ai += m * ci;
    br += m * tr;
    bi += m * ti;
  }
  for (const Factor& x : f.pairs) {
    const double a = sr - x.root.real();
    const double b = si - x.root.imag(), c = si + x.root.imag();
    const double bc = b + c;
    const double qr = a * a - b * c, qi = a * bc;  // (s - r)(s - conj r)
    MultiplyPower(&re, &im, &exponent, qr, qi, x.multiplicity);
    const double inv = 1.0 / (qr * qr + qi * qi);
    const double pr = qr * inv, pi = -qi * inv;  // P = 1/q
    const double a2 = 2.0 * a;
    const double lr = a2 * pr - bc * pi;  // L = (2a + j(b + c)) P
    const double li = a2 * pi + bc * pr;
    const double tr = lr * lr - li * li - 2.0 * pr;  // L^2 - 2 P
    const double ti = 2.0 * lr * li - 2.0 * pi;
    const double m = static_cast<double>(x.multiplicity);
    ar += m * lr;
    ai += m * li;
    br += m * tr;
    bi += m * ti;
  }
  *out = {re, im, exponent, ar, ai, br, bi};
}

// PairedProduct of a simple f two factors at a time, as LaneProductSums (the product alone).
[[gnu::always_inline]] inline std::size_t LaneProduct(const Factored& f, double sr, double si,
                                                      ProductSums* out) {
  const V2 vr = {sr, sr}, vi = {si, si};
  double re = f.lead, im = 0.0;
  int exponent = 0;
  const std::size_t ns = f.singles.size(), np = f.pairs.size();
  auto stop = [&](std::size_t at) __attribute__((always_inline)) {
    out->re = re;
    out->im = im;
    out->exponent = exponent;
    return at;
  };
  const Factored::RootLanes* begin = f.single_lanes.data();
  const Factored::RootLanes* l = begin;
  for (const Factored::RootLanes* end = begin + ns / 2; l != end; ++l) {
    const V2 dr = vr - LaneRe(*l), di = vi - LaneIm(*l);
    if (!MultiplyInRange(&re, &im, &exponent, dr[0], di[0])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin));
    if (!MultiplyInRange(&re, &im, &exponent, dr[1], di[1])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (ns % 2 != 0) {
    const V2 dr = vr - LaneRe(*l), di = vi - LaneIm(*l);
    if (!MultiplyInRange(&re, &im, &exponent, dr[0], di[0])) [[unlikely]]
      return stop(ns - 1);
  }
  begin = f.pair_lanes.data();
  l = begin;
  auto q = [&](V2 * qr, V2 * qi) __attribute__((always_inline)) {
    const V2 a = vr - LaneRe(*l);
    const V2 b = vi - LaneIm(*l), c = vi + LaneIm(*l);
    *qr = a * a - b * c;
    *qi = a * (b + c);
  };
  for (const Factored::RootLanes* end = begin + np / 2; l != end; ++l) {
    V2 qr, qi;
    q(&qr, &qi);
    if (!MultiplyInRange(&re, &im, &exponent, qr[0], qi[0])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin));
    if (!MultiplyInRange(&re, &im, &exponent, qr[1], qi[1])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (np % 2 != 0) {
    V2 qr, qi;
    q(&qr, &qi);
    if (!MultiplyInRange(&re, &im, &exponent, qr[0], qi[0])) [[unlikely]]
      return stop(ns + np - 1);
  }
  return stop(ns + np);
}

[[gnu::noinline]] ProductSums ProductFrom(const Factored& f, double sr, double si, std::size_t k,
                                          double re, double im, int exponent) {
  const V2 vr = {sr, sr}, vi = {si, si};
  const std::size_t ns = f.singles.size(), n = ns + f.pairs.size();
  auto lanes = [&](std::size_t i) __attribute__((always_inline)) {
    while (i < ns) {
      const Factored::RootLanes& l = f.single_lanes[i / 2];
      const V2 dr = vr - LaneRe(l), di = vi - LaneIm(l);
      if (i % 2 == 0) {
        if (!MultiplyInRange(&re, &im, &exponent, dr[0], di[0])) return i;
        if (++i == ns) break;
      }
      if (!MultiplyInRange(&re, &im, &exponent, dr[1], di[1])) return i;
      ++i;
    }
    while (i < n) {
      const std::size_t j = i - ns;
      const Factored::RootLanes& l = f.pair_lanes[j / 2];
      const V2 a = vr - LaneRe(l);
      const V2 b = vi - LaneIm(l), c = vi + LaneIm(l);
      const V2 qr = a * a - b * c, qi = a * (b + c);
      if (j % 2 == 0) {
        if (!MultiplyInRange(&re, &im, &exponent, qr[0], qi[0])) return i;
        if (++i == n) break;
      }
      if (!MultiplyInRange(&re, &im, &exponent, qr[1], qi[1])) return i;
      ++i;
    }
    return n;
  };
  do {
    Renormalize(&re, &im, &exponent);
    k = lanes(k + 1);
  } while (k < n);
  return {re, im, exponent};
}

// Factored::Value's arithmetic for a paired f (inline, as PairedProductSums).
[[gnu::always_inline]] inline void PairedProduct(const Factored& f, double sr, double si,
                                                 double* re_out, double* im_out, int* exp_out) {
  if (f.factors.empty()) {  // a constant
    *re_out = f.lead;
    *im_out = 0.0;
    *exp_out = 0;
    return;
  }
  if (f.simple) [[likely]] {
    // Every factor simple: the loop below without multiplicities (the same arithmetic), two
    // factors at a time.
    ProductSums x;
    const std::size_t k = LaneProduct(f, sr, si, &x);
    if (k < f.singles.size() + f.pairs.size()) [[unlikely]]
      x = ProductFrom(f, sr, si, k, x.re, x.im, x.exponent);
    *re_out = x.re;
    *im_out = x.im;
    *exp_out = x.exponent;
    return;
  }
  double re = f.lead, im = 0.0;
  int exponent = 0;
  for (const Factor& x : f.singles)
    MultiplyPower(&re, &im, &exponent, sr - x.root.real(), si - x.root.imag(), x.multiplicity);
  for (const Factor& x : f.pairs) {  // (s - r)(s - conj r), as in Evaluate
    const double a = sr - x.root.real();
    const double b = si - x.root.imag(), c = si + x.root.imag();
    MultiplyPower(&re, &im, &exponent, a * a - b * c, a * (b + c), x.multiplicity);
  }
  *re_out = re;
  *im_out = im;
  *exp_out = exponent;
}

}  // namespace

}  // namespace locus::detail
