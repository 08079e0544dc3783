// The real-axis variants of root_locus_eval_products.hpp's products (root_locus_eval.cpp, which
// alone includes this header, after that one): at a real s, the same doubles from the real parts.
#pragma once

#include <cmath>
#include <cstddef>

#include "root_locus_eval_products.hpp"

namespace locus::detail {

namespace {

// PairedProductSums and PairedProduct at a real s (si = 0) of an f whose singles are all real
// (Factored::real_singles): every imaginary part there is a zero (a single's s - r and a pair's
// q = (s - r)(s - conj r) are real, b + c = 0 exactly), so these are the same operations on the
// real parts with the terms that multiply or add those zeros left out (x - 0 = x, x * 0 = 0
// exactly): the same doubles, at about half the cost (real-axis stretches of branches).
inline void RenormalizeReal(double* re, int* exponent) {
  const double mag = std::abs(*re);
  if (mag > kRenormHigh || mag < kRenormLow) [[unlikely]]
    *re = Rescale(*re, 0.0, exponent, mag).real();
}

// RealProductSums of a simple f (m = 1: one product per factor and m x = x) two factors at a
// time, as LaneProductSums; the sums (ar, br) as the lanes of one vector.
[[gnu::always_inline]] inline std::size_t LaneRealProductSums(const Factored& f, double sr,
                                                              ProductSums* out) {
  const V2 vr = {sr, sr};
  double re = f.lead;
  int exponent = 0;
  V2 s = {0.0, 0.0};  // (ar, br)
  const std::size_t ns = f.singles.size(), np = f.pairs.size();
  auto stop = [&](std::size_t at) __attribute__((always_inline)) {
    *out = {re, 0.0, exponent, s[0], 0.0, s[1], 0.0};
    return at;
  };
  const Factored::RootLanes* begin = f.single_lanes.data();
  const Factored::RootLanes* l = begin;
  auto single = [&](V2 * dr, V2 * cr, V2 * sq) __attribute__((always_inline)) {
    *dr = vr - LaneRe(*l);
    *cr = *dr * (1.0 / (*dr * *dr));
    *sq = *cr * *cr;
  };
  for (const Factored::RootLanes* end = begin + ns / 2; l != end; ++l) {
    V2 dr, cr, sq;
    single(&dr, &cr, &sq);
    s += V2{cr[0], sq[0]};
    if (!MultiplyRealInRange(&re, &exponent, dr[0])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin));
    s += V2{cr[1], sq[1]};
    if (!MultiplyRealInRange(&re, &exponent, dr[1])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (ns % 2 != 0) {
    V2 dr, cr, sq;
    single(&dr, &cr, &sq);
    s += V2{cr[0], sq[0]};
    if (!MultiplyRealInRange(&re, &exponent, dr[0])) [[unlikely]]
      return stop(ns - 1);
  }
  begin = f.pair_lanes.data();
  l = begin;
  auto pair = [&](V2 * qr, V2 * lr, V2 * tr) __attribute__((always_inline)) {
    const V2 a = vr - LaneRe(*l);
    const V2 b = -LaneIm(*l), c = LaneIm(*l);
    *qr = a * a - b * c;
    const V2 pr = *qr * (1.0 / (*qr * *qr));
    *lr = (2.0 * a) * pr;
    *tr = *lr * *lr - 2.0 * pr;
  };
  for (const Factored::RootLanes* end = begin + np / 2; l != end; ++l) {
    V2 qr, lr, tr;
    pair(&qr, &lr, &tr);
    s += V2{lr[0], tr[0]};
    if (!MultiplyRealInRange(&re, &exponent, qr[0])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin));
    s += V2{lr[1], tr[1]};
    if (!MultiplyRealInRange(&re, &exponent, qr[1])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (np % 2 != 0) {
    V2 qr, lr, tr;
    pair(&qr, &lr, &tr);
    s += V2{lr[0], tr[0]};
    if (!MultiplyRealInRange(&re, &exponent, qr[0])) [[unlikely]]
      return stop(ns + np - 1);
  }
  return stop(ns + np);
}

// RealProductSums' general loops (any multiplicities) from factor `from` on.
[[gnu::always_inline]] inline void RealProductSumsFrom(const Factored& f, double sr,
                                                       std::size_t from, ProductSums* x) {
  double re = x->re;
  int exponent = x->exponent;
  double ar = x->ar, br = x->br;
  const std::size_t ns = f.singles.size();
  for (std::size_t i = from; i < ns; ++i) {
    const Factor& r = f.singles[i];
    const double dr = sr - r.root.real();
    for (int k = 0; k < r.multiplicity; ++k) re *= dr;
    RenormalizeReal(&re, &exponent);
    const double cr = dr * (1.0 / (dr * dr));
    const double m = static_cast<double>(r.multiplicity);
    ar += m * cr;
    br += m * (cr * cr);
  }
  for (std::size_t i = from > ns ? from - ns : 0; i < f.pairs.size(); ++i) {
    const Factor& r = f.pairs[i];
    const double a = sr - r.root.real();
    const double b = -r.root.imag(), c = r.root.imag();
    const double qr = a * a - b * c;  // (s - r)(s - conj r), real
    for (int k = 0; k < r.multiplicity; ++k) re *= qr;
    RenormalizeReal(&re, &exponent);
    const double pr = qr * (1.0 / (qr * qr));
    const double lr = (2.0 * a) * pr;
    const double m = static_cast<double>(r.multiplicity);
    ar += m * lr;
    br += m * (lr * lr - 2.0 * pr);
  }
  *x = {re, 0.0, exponent, ar, 0.0, br, 0.0};
}

[[gnu::noinline]] ProductSums RealProductSumsAfter(const Factored& f, double sr, std::size_t k,
                                                   double re, int exponent, double ar, double br) {
  const V2 vr = {sr, sr};
  V2 s = {ar, br};
  const std::size_t ns = f.singles.size(), n = ns + f.pairs.size();
  auto lanes = [&](std::size_t i) __attribute__((always_inline)) {
    while (i < ns) {
      const V2 dr = vr - LaneRe(f.single_lanes[i / 2]);
      const V2 cr = dr * (1.0 / (dr * dr)), sq = cr * cr;
      if (i % 2 == 0) {
        s += V2{cr[0], sq[0]};
        if (!MultiplyRealInRange(&re, &exponent, dr[0])) return i;
        if (++i == ns) break;
      }
      s += V2{cr[1], sq[1]};
      if (!MultiplyRealInRange(&re, &exponent, dr[1])) return i;
      ++i;
    }
    while (i < n) {
      const std::size_t j = i - ns;
      const Factored::RootLanes& l = f.pair_lanes[j / 2];
      const V2 a = vr - LaneRe(l);
      const V2 b = -LaneIm(l), c = LaneIm(l);
      const V2 qr = a * a - b * c;
      const V2 pr = qr * (1.0 / (qr * qr));
      const V2 lr = (2.0 * a) * pr;
      const V2 tr = lr * lr - 2.0 * pr;
      if (j % 2 == 0) {
        s += V2{lr[0], tr[0]};
        if (!MultiplyRealInRange(&re, &exponent, qr[0])) return i;
        if (++i == n) break;
      }
      s += V2{lr[1], tr[1]};
      if (!MultiplyRealInRange(&re, &exponent, qr[1])) return i;
      ++i;
    }
    return n;
  };
  do {
    RenormalizeReal(&re, &exponent);
    k = lanes(k + 1);
  } while (k < n);
  return {re, 0.0, exponent, s[0], 0.0, s[1], 0.0};
}

LOCUS_NO_SLP [[gnu::always_inline]] inline void RealProductSums(const Factored& f, double sr,
                                                                ProductSums* out) {
  if (f.factors.empty()) {
    *out = {f.lead, 0.0, 0, 0.0, 0.0, 0.0, 0.0};
    return;
  }
  if (f.simple) [[likely]] {
    const std::size_t k = LaneRealProductSums(f, sr, out);
    if (k < f.singles.size() + f.pairs.size()) [[unlikely]]
      *out = RealProductSumsAfter(f, sr, k, out->re, out->exponent, out->ar, out->br);
    return;
  }
  *out = {f.lead, 0.0, 0, 0.0, 0.0, 0.0, 0.0};
  RealProductSumsFrom(f, sr, 0, out);
}

// RealProduct of a simple f two factors at a time, as LaneProductSums.
[[gnu::always_inline]] inline std::size_t LaneRealProduct(const Factored& f, double sr,
                                                          ProductSums* out) {
  const V2 vr = {sr, sr};
  double re = f.lead;
  int exponent = 0;
  const std::size_t ns = f.singles.size(), np = f.pairs.size();
  auto stop = [&](std::size_t at) __attribute__((always_inline)) {
    out->re = re;
    out->exponent = exponent;
    return at;
  };
  const Factored::RootLanes* begin = f.single_lanes.data();
  const Factored::RootLanes* l = begin;
  for (const Factored::RootLanes* end = begin + ns / 2; l != end; ++l) {
    const V2 dr = vr - LaneRe(*l);
    if (!MultiplyRealInRange(&re, &exponent, dr[0])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin));
    if (!MultiplyRealInRange(&re, &exponent, dr[1])) [[unlikely]]
      return stop(2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (ns % 2 != 0) {
    const V2 dr = vr - LaneRe(*l);
    if (!MultiplyRealInRange(&re, &exponent, dr[0])) [[unlikely]]
      return stop(ns - 1);
  }
  begin = f.pair_lanes.data();
  l = begin;
  auto q = [&]() __attribute__((always_inline)) {
    const V2 a = vr - LaneRe(*l);
    const V2 b = -LaneIm(*l), c = LaneIm(*l);
    return a * a - b * c;
  };
  for (const Factored::RootLanes* end = begin + np / 2; l != end; ++l) {
    const V2 qr = q();
    if (!MultiplyRealInRange(&re, &exponent, qr[0])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin));
    if (!MultiplyRealInRange(&re, &exponent, qr[1])) [[unlikely]]
      return stop(ns + 2 * static_cast<std::size_t>(l - begin) + 1);
  }
  if (np % 2 != 0) {
    const V2 qr = q();
    if (!MultiplyRealInRange(&re, &exponent, qr[0])) [[unlikely]]
      return stop(ns + np - 1);
  }
  return stop(ns + np);
}

// RealProduct's general loops (any multiplicities) from factor `from` on.
[[gnu::always_inline]] inline void RealProductFrom(const Factored& f, double sr, std::size_t from,
                                                   ProductSums* x) {
  double re = x->re;
  int exponent = x->exponent;
  const std::size_t ns = f.singles.size();
  for (std::size_t i = from; i < ns; ++i) {
    const Factor& r = f.singles[i];
    const double dr = sr - r.root.real();
    for (int k = 0; k < r.multiplicity; ++k) re *= dr;
    RenormalizeReal(&re, &exponent);
  }
  for (std::size_t i = from > ns ? from - ns : 0; i < f.pairs.size(); ++i) {
    const Factor& r = f.pairs[i];
    const double a = sr - r.root.real();
    const double b = -r.root.imag(), c = r.root.imag();
    const double qr = a * a - b * c;
    for (int k = 0; k < r.multiplicity; ++k) re *= qr;
    RenormalizeReal(&re, &exponent);
  }
  x->re = re;
  x->exponent = exponent;
}

[[gnu::noinline]] ProductSums RealProductAfter(const Factored& f, double sr, std::size_t k,
                                               double re, int exponent) {
  const V2 vr = {sr, sr};
  const std::size_t ns = f.singles.size(), n = ns + f.pairs.size();
  auto lanes = [&](std::size_t i) __attribute__((always_inline)) {
    while (i < ns) {
      const V2 dr = vr - LaneRe(f.single_lanes[i / 2]);
      if (i % 2 == 0) {
        if (!MultiplyRealInRange(&re, &exponent, dr[0])) return i;
        if (++i == ns) break;
      }
      if (!MultiplyRealInRange(&re, &exponent, dr[1])) return i;
      ++i;
    }
    while (i < n) {
      const std::size_t j = i - ns;
      const Factored::RootLanes& l = f.pair_lanes[j / 2];
      const V2 a = vr - LaneRe(l);
      const V2 b = -LaneIm(l), c = LaneIm(l);
      const V2 qr = a * a - b * c;
      if (j % 2 == 0) {
        if (!MultiplyRealInRange(&re, &exponent, qr[0])) return i;
        if (++i == n) break;
      }
      if (!MultiplyRealInRange(&re, &exponent, qr[1])) return i;
      ++i;
    }
    return n;
  };
  do {
    RenormalizeReal(&re, &exponent);
    k = lanes(k + 1);
  } while (k < n);
  ProductSums x;
  x.re = re;
  x.exponent = exponent;
  return x;
}

[[gnu::always_inline]] inline void RealProduct(const Factored& f, double sr, double* re_out,
                                               int* exp_out) {
  if (f.factors.empty()) {  // a constant
    *re_out = f.lead;
    *exp_out = 0;
    return;
  }
  ProductSums x;
  if (f.simple) [[likely]] {
    const std::size_t k = LaneRealProduct(f, sr, &x);
    if (k < f.singles.size() + f.pairs.size()) [[unlikely]]
      x = RealProductAfter(f, sr, k, x.re, x.exponent);
  } else {
    x.re = f.lead;
    x.exponent = 0;
    RealProductFrom(f, sr, 0, &x);
  }
  *re_out = x.re;
  *exp_out = x.exponent;
}

}  // namespace

}  // namespace locus::detail
