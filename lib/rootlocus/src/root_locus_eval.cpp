// Factored evaluation of D and N for the root locus: products with a running binary exponent,
// their log-derivative sums, and D + K N with its derivatives (the loop data is prepared in
// root_locus_loop.cpp, the assignment solver is in root_locus_assign.cpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_detail.hpp"
#include "root_locus_eval_products.hpp"
#include "root_locus_eval_real.hpp"

namespace locus::detail {

void ScaledComplex::Rescale() {
  Renormalize(this);
}

void ScaledComplex::Divide(Complex z) {
  mantissa /= z;
  Renormalize(this);
}

Complex ScaledComplex::Value() const {
  return Ldexp(mantissa, exponent);
}

Complex ScaledComplex::Ratio(const ScaledComplex& other) const {
  return Ldexp(mantissa / other.mantissa, exponent - other.exponent);
}

double ScaledComplex::Log2Abs() const {
  return std::log2(std::abs(mantissa)) + static_cast<double>(exponent);
}

ScaledComplex Factored::Value(Complex s) const {
  if (!paired) return ValueWithout(s, factors.size());
  double re = 0.0, im = 0.0;
  int exponent = 0;
  PairedProduct(*this, s.real(), s.imag(), &re, &im, &exponent);
  return {Complex(re, im), exponent};
}

ScaledComplex Factored::ValueWithout(Complex s, std::size_t skip) const {
  // Renormalised by a power of two when the value leaves [2^-200, 2^200].
  double re = lead, im = 0.0;
  int exponent = 0;
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (i == skip) continue;
    const double dr = s.real() - factors[i].root.real(), di = s.imag() - factors[i].root.imag();
    MultiplyPower(&re, &im, &exponent, dr, di, factors[i].multiplicity);
  }
  return {Complex(re, im), exponent};
}

void Factored::LogDerivatives(Complex s, Complex* first, Complex* second) const {
  double ar = 0.0, ai = 0.0, br = 0.0, bi = 0.0;
  for (const Factor& f : factors) {
    const double dr = s.real() - f.root.real(), di = s.imag() - f.root.imag();
    const double inv = 1.0 / (dr * dr + di * di);
    const double cr = dr * inv, ci = -di * inv;  // 1 / (s - r)
    const double m = static_cast<double>(f.multiplicity);
    ar += m * cr;
    ai += m * ci;
    br += m * (cr * cr - ci * ci);
    bi += m * (2.0 * cr * ci);
  }
  *first = Complex(ar, ai);
  *second = Complex(br, bi);
}

void Factored::Pair() {
  singles.clear();
  pairs.clear();
  std::vector<char> used(factors.size(), 0);
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (used[i]) continue;
    used[i] = 1;
    const Factor& f = factors[i];
    if (f.root.imag() != 0.0) {
      std::size_t j = i + 1;
      while (j < factors.size() && (used[j] || factors[j].root != std::conj(f.root) ||
                                    factors[j].multiplicity != f.multiplicity))
        ++j;
      if (j < factors.size()) {
        used[j] = 1;
        pairs.push_back({f.root.imag() > 0.0 ? f.root : std::conj(f.root), f.multiplicity});
        continue;
      }
    }
    singles.push_back(f);
  }
  paired = true;
  simple = std::all_of(factors.begin(), factors.end(),
                       [](const Factor& f) { return f.multiplicity == 1; });
  real_singles = std::all_of(singles.begin(), singles.end(),
                             [](const Factor& f) { return f.root.imag() == 0.0; });
  single_lanes.clear();
  pair_lanes.clear();
  if (!simple) return;
  for (auto [group, lanes] : {std::pair{&singles, &single_lanes}, std::pair{&pairs, &pair_lanes}}) {
    for (std::size_t i = 0; i < group->size(); i += 2) {
      const Complex a = (*group)[i].root, b = (*group)[i + 1 < group->size() ? i + 1 : i].root;
      lanes->push_back({{a.real(), b.real()}, {a.imag(), b.imag()}});
    }
  }
}

LOCUS_NO_SLP void Factored::Evaluate(Complex s, ScaledComplex* value, Complex* first,
                                     Complex* second) const {
  if (!paired) {
    *value = Value(s);
    LogDerivatives(s, first, second);
    return;
  }
  ProductSums x;
  PairedProductSums(*this, s.real(), s.imag(), &x);
  *value = {Complex(x.re, x.im), x.exponent};
  *first = Complex(x.ar, x.ai);
  *second = Complex(x.br, x.bi);
}

std::vector<Complex> Factored::All() const {
  std::vector<Complex> out;
  for (const Factor& f : factors)
    out.insert(out.end(), static_cast<std::size_t>(f.multiplicity), f.root);
  return out;
}

namespace {

// p' and p'' at s when s is exactly a root of p = lead prod (s - r)^m (the product is 0 and the
// log-derivative sums are infinite there): with p = (s - r_i)^m p_1, p' = p_1 and p'' = 2 p_1
// sum_{j != i} m_j / (s - r_j) for m = 1; p' = 0 and p'' = 2 p_1 for m = 2; both 0 beyond. False
// when s is none of the roots (the product vanished otherwise).
bool DerivativesAtRoot(const Factored& f, Complex s, ScaledComplex* first, ScaledComplex* second) {
  std::size_t hit = f.factors.size();
  for (std::size_t i = 0; i < f.factors.size(); ++i)
    if (f.factors[i].root == s) hit = i;
  if (hit == f.factors.size()) return false;
  const int m = f.factors[hit].multiplicity;
  const ScaledComplex rest = f.ValueWithout(s, hit);
  Complex sum = 0.0;
  for (std::size_t j = 0; j < f.factors.size(); ++j)
    if (j != hit) sum += static_cast<double>(f.factors[j].multiplicity) / (s - f.factors[j].root);
  *first = {m == 1 ? rest.mantissa : Complex(0.0), rest.exponent};
  *second = {m == 1 ? 2.0 * rest.mantissa * sum : (m == 2 ? 2.0 * rest.mantissa : Complex(0.0)),
             rest.exponent};
  return true;
}

}  // namespace

CharValue EvaluateCharacteristic(const LoopData& loop, Complex s, double gain) {
  CharValue out;
  EvaluateCharacteristic(loop, s, gain, &out);
  return out;
}

namespace {

// EvaluateCharacteristic where D(s) or K N(s) is zero (out of line: the common path stays short).
[[gnu::noinline]] void EvaluateAtRoot(const LoopData& loop, Complex s, double gain,
                                      const ScaledComplex& dv, const ScaledComplex& kv, Complex ld1,
                                      Complex ld2, Complex ln1, Complex ln2, CharValue* into) {
  CharValue& out = *into;
  out.finite = true;
  // s exactly at a pole (a branch that has not moved off its start pole by a representable
  // amount) or a zero: the derivatives from the remaining factors, not 0 times an infinite sum.
  ScaledComplex dd1, dd2, nd1, nd2;
  const bool d_root = dv.mantissa == 0.0 && DerivativesAtRoot(loop.fden, s, &dd1, &dd2);
  const bool n_root =
      kv.mantissa == 0.0 && gain != 0.0 && DerivativesAtRoot(loop.fnum, s, &nd1, &nd2);
  nd1.mantissa *= gain;
  nd2.mantissa *= gain;
  int e = dv.exponent;
  if (kv.mantissa != 0.0) e = dv.mantissa != 0.0 ? std::max(e, kv.exponent) : kv.exponent;
  if (d_root) e = kv.mantissa != 0.0 ? std::max(kv.exponent, dd1.exponent) : dd1.exponent;
  if (n_root) e = std::max(d_root ? e : dv.exponent, nd1.exponent);
  out.d = Ldexp(dv.mantissa, dv.exponent - e);
  out.kn = kv.mantissa == 0.0 ? Complex(0.0) : Ldexp(kv.mantissa, kv.exponent - e);
  if (out.kn == 0.0 && !n_root) ln1 = ln2 = 0.0;
  out.f = out.d + out.kn;
  const Complex d1 = d_root ? Ldexp(dd1.mantissa, dd1.exponent - e) : out.d * ld1;
  const Complex d2 = d_root ? Ldexp(dd2.mantissa, dd2.exponent - e) : out.d * (ld1 * ld1 - ld2);
  const Complex n1 = n_root ? Ldexp(nd1.mantissa, nd1.exponent - e) : out.kn * ln1;
  const Complex n2 = n_root ? Ldexp(nd2.mantissa, nd2.exponent - e) : out.kn * (ln1 * ln1 - ln2);
  out.f1 = d1 + n1;
  out.f2 = d2 + n2;
  out.kn1 = n1;
  out.exponent = e;
  for (Complex z : {out.f, out.f1, out.f2, out.kn1}) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) out.finite = false;
  }
}

}  // namespace

LOCUS_NO_SLP void EvaluateCharacteristic(const LoopData& loop, Complex s, double gain,
                                         CharValue* into) {
  if (!loop.fden.paired || !loop.fnum.paired) [[unlikely]] {
    ScaledComplex dv, kv;
    Complex ld1, ld2, ln1, ln2;
    loop.fden.Evaluate(s, &dv, &ld1, &ld2);
    loop.fnum.Evaluate(s, &kv, &ln1, &ln2);
    kv.mantissa *= gain;
    EvaluateAtRoot(loop, s, gain, dv, kv, ld1, ld2, ln1, ln2, into);
    return;
  }
  ProductSums dp, np;
  if (s.imag() == 0.0 && loop.fden.real_singles && loop.fnum.real_singles) {
    RealProductSums(loop.fden, s.real(), &dp);
    RealProductSums(loop.fnum, s.real(), &np);
  } else {
    PairedProductSums(loop.fden, s.real(), s.imag(), &dp);
    PairedProductSums(loop.fnum, s.real(), s.imag(), &np);
  }
  const double knr = np.re * gain, kni = np.im * gain;
  if ((dp.re == 0.0 && dp.im == 0.0) || (knr == 0.0 && kni == 0.0)) [[unlikely]] {
    EvaluateAtRoot(loop, s, gain, {Complex(dp.re, dp.im), dp.exponent},
                   {Complex(knr, kni), np.exponent}, Complex(dp.ar, dp.ai), Complex(dp.br, dp.bi),
                   Complex(np.ar, np.ai), Complex(np.br, np.bi), into);
    return;
  }
  // s at no pole or zero: EvaluateAtRoot's arithmetic without its root cases, in real
  // arithmetic (the products as std::complex forms them for finite operands).
  CharValue& out = *into;
  const int e = std::max(dp.exponent, np.exponent);
  const Complex d = Ldexp(Complex(dp.re, dp.im), dp.exponent - e);
  const Complex kn = Ldexp(Complex(knr, kni), np.exponent - e);
  const double dr = d.real(), di = d.imag(), kr = kn.real(), ki = kn.imag();
  if (loop.fnum.factors.empty()) {
    // N constant (an all-pole loop): its log-derivative sums are zeros, and so are K N' and
    // K N'' below; the same values without the products by those zeros.
    const double d1r = dr * dp.ar - di * dp.ai, d1i = dr * dp.ai + di * dp.ar;
    const double qdr = (dp.ar * dp.ar - dp.ai * dp.ai) - dp.br;
    const double qdi = (dp.ar * dp.ai + dp.ai * dp.ar) - dp.bi;
    const double f2r = dr * qdr - di * qdi, f2i = dr * qdi + di * qdr;
    out.d = d;
    out.kn = kn;
    out.f = Complex(dr + kr, di + ki);
    out.f1 = Complex(d1r, d1i);
    out.f2 = Complex(f2r, f2i);
    out.kn1 = Complex(0.0, 0.0);
    out.exponent = e;
    out.finite = std::isfinite(dr + kr) && std::isfinite(di + ki) && std::isfinite(d1r) &&
                 std::isfinite(d1i) && std::isfinite(f2r) && std::isfinite(f2i);
    return;
  }
  double n1r = np.ar, n1i = np.ai, n2r = np.br, n2i = np.bi;
  if (kr == 0.0 && ki == 0.0) n1r = n1i = n2r = n2i = 0.0;
  // D'/D = a, D''/D = a^2 - b (and N's), times D / S and K N / S.
  const double d1r = dr * dp.ar - di * dp.ai, d1i = dr * dp.ai + di * dp.ar;
  const double k1r = kr * n1r - ki * n1i, k1i = kr * n1i + ki * n1r;
  const double qdr = (dp.ar * dp.ar - dp.ai * dp.ai) - dp.br;
  const double qdi = (dp.ar * dp.ai + dp.ai * dp.ar) - dp.bi;
  const double qnr = (n1r * n1r - n1i * n1i) - n2r;
  const double qni = (n1r * n1i + n1i * n1r) - n2i;
  const double k2r = kr * qnr - ki * qni, k2i = kr * qni + ki * qnr;
  const double f2r = (dr * qdr - di * qdi) + k2r, f2i = (dr * qdi + di * qdr) + k2i;
  out.d = d;
  out.kn = kn;
  out.f = Complex(dr + kr, di + ki);
  out.f1 = Complex(d1r + k1r, d1i + k1i);
  out.f2 = Complex(f2r, f2i);
  out.kn1 = Complex(k1r, k1i);
  out.exponent = e;
  out.finite = std::isfinite(dr + kr) && std::isfinite(di + ki) && std::isfinite(d1r + k1r) &&
               std::isfinite(d1i + k1i) && std::isfinite(f2r) && std::isfinite(f2i) &&
               std::isfinite(k1r) && std::isfinite(k1i);
}

CharValue EvaluateCharacteristicValue(const LoopData& loop, Complex s, double gain,
                                      const CharValue& near) {
  CharValue out = near;
  EvaluateCharacteristicValue(loop, s, gain, &out);
  return out;
}

void EvaluateCharacteristicValue(const LoopData& loop, Complex s, double gain, CharValue* cv) {
  double dr = 0.0, di = 0.0, nr = 0.0, ni = 0.0;
  int de = 0, ne = 0;
  if (loop.fden.paired && loop.fnum.paired) [[likely]] {
    if (s.imag() == 0.0 && loop.fden.real_singles && loop.fnum.real_singles) {
      RealProduct(loop.fden, s.real(), &dr, &de);
      RealProduct(loop.fnum, s.real(), &nr, &ne);
    } else {
      PairedProduct(loop.fden, s.real(), s.imag(), &dr, &di, &de);
      PairedProduct(loop.fnum, s.real(), s.imag(), &nr, &ni, &ne);
    }
  } else {
    const ScaledComplex dv = loop.fden.Value(s), nv = loop.fnum.Value(s);
    dr = dv.mantissa.real();
    di = dv.mantissa.imag();
    de = dv.exponent;
    nr = nv.mantissa.real();
    ni = nv.mantissa.imag();
    ne = nv.exponent;
  }
  const double kr = nr * gain, ki = ni * gain;
  cv->d = Ldexp(Complex(dr, di), de - cv->exponent);
  cv->kn = kr == 0.0 && ki == 0.0 ? Complex(0.0) : Ldexp(Complex(kr, ki), ne - cv->exponent);
  cv->f = Complex(cv->d.real() + cv->kn.real(), cv->d.imag() + cv->kn.imag());
  if (!std::isfinite(cv->f.real()) || !std::isfinite(cv->f.imag())) cv->finite = false;
}

}  // namespace locus::detail
