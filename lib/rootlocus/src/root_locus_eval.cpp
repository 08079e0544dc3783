// Factored evaluation of D and N for the root locus: products with a running binary exponent,
// their log-derivative sums, and D + K N with its derivatives (the loop data is prepared in
// root_locus_loop.cpp, the assignment solver is in root_locus_assign.cpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/rootlocus/tolerances.hpp"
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

// Factored::Evaluate's arithmetic for a paired f (inline: EvaluateCharacteristic forms D's and
// N's in its own frame). A conjugate pair (r, conj r) is one factor (see Factored::Evaluate).
LOCUS_NO_SLP [[gnu::always_inline]] inline void PairedProductSums(const Factored& f, double sr,
                                                                  double si, ProductSums* out) {
  double re = f.lead, im = 0.0;
  int exponent = 0;
  double ar = 0.0, ai = 0.0, br = 0.0, bi = 0.0;
  if (f.simple) {
    // Every factor simple: the loops below without multiplicities (the same arithmetic).
    for (const Factor& x : f.singles) {
      const double dr = sr - x.root.real(), di = si - x.root.imag();
      Multiply(&re, &im, &exponent, dr, di);
      const double inv = 1.0 / (dr * dr + di * di);
      const double cr = dr * inv, ci = -di * inv;
      ar += cr;
      ai += ci;
      const double tr = cr * cr - ci * ci, ti = 2.0 * cr * ci;
      br += tr;
      bi += ti;
    }
    for (const Factor& x : f.pairs) {
      const double a = sr - x.root.real();
      const double b = si - x.root.imag(), c = si + x.root.imag();
      const double bc = b + c;
      const double qr = a * a - b * c, qi = a * bc;
      Multiply(&re, &im, &exponent, qr, qi);
      const double inv = 1.0 / (qr * qr + qi * qi);
      const double pr = qr * inv, pi = -qi * inv;
      const double a2 = 2.0 * a;
      const double lr = a2 * pr - bc * pi;
      const double li = a2 * pi + bc * pr;
      ar += lr;
      ai += li;
      const double tr = lr * lr - li * li - 2.0 * pr, ti = 2.0 * lr * li - 2.0 * pi;
      br += tr;
      bi += ti;
    }
  } else {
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
  }
  *out = {re, im, exponent, ar, ai, br, bi};
}

// Factored::Value's arithmetic for a paired f (inline, as PairedProductSums).
[[gnu::always_inline]] inline void PairedProduct(const Factored& f, double sr, double si,
                                                 double* re_out, double* im_out, int* exp_out) {
  double re = f.lead, im = 0.0;
  int exponent = 0;
  if (f.simple) {
    // Every factor simple: the loops below without multiplicities (the same arithmetic).
    for (const Factor& x : f.singles) {
      const double dr = sr - x.root.real(), di = si - x.root.imag();
      Multiply(&re, &im, &exponent, dr, di);
    }
    for (const Factor& x : f.pairs) {
      const double a = sr - x.root.real();
      const double b = si - x.root.imag(), c = si + x.root.imag();
      const double qr = a * a - b * c, qi = a * (b + c);
      Multiply(&re, &im, &exponent, qr, qi);
    }
  } else {
    for (const Factor& x : f.singles)
      MultiplyPower(&re, &im, &exponent, sr - x.root.real(), si - x.root.imag(), x.multiplicity);
    for (const Factor& x : f.pairs) {  // (s - r)(s - conj r), as in Evaluate
      const double a = sr - x.root.real();
      const double b = si - x.root.imag(), c = si + x.root.imag();
      MultiplyPower(&re, &im, &exponent, a * a - b * c, a * (b + c), x.multiplicity);
    }
  }
  *re_out = re;
  *im_out = im;
  *exp_out = exponent;
}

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

LOCUS_NO_SLP [[gnu::always_inline]] inline void RealProductSums(const Factored& f, double sr,
                                                                ProductSums* out) {
  double re = f.lead;
  int exponent = 0;
  double ar = 0.0, br = 0.0;
  for (const Factor& x : f.singles) {
    const double dr = sr - x.root.real();
    for (int k = 0; k < x.multiplicity; ++k) re *= dr;
    RenormalizeReal(&re, &exponent);
    const double cr = dr * (1.0 / (dr * dr));
    const double m = static_cast<double>(x.multiplicity);
    ar += m * cr;
    br += m * (cr * cr);
  }
  for (const Factor& x : f.pairs) {
    const double a = sr - x.root.real();
    const double b = -x.root.imag(), c = x.root.imag();
    const double qr = a * a - b * c;  // (s - r)(s - conj r), real
    for (int k = 0; k < x.multiplicity; ++k) re *= qr;
    RenormalizeReal(&re, &exponent);
    const double pr = qr * (1.0 / (qr * qr));
    const double lr = (2.0 * a) * pr;
    const double m = static_cast<double>(x.multiplicity);
    ar += m * lr;
    br += m * (lr * lr - 2.0 * pr);
  }
  *out = {re, 0.0, exponent, ar, 0.0, br, 0.0};
}

[[gnu::always_inline]] inline void RealProduct(const Factored& f, double sr, double* re_out,
                                               int* exp_out) {
  double re = f.lead;
  int exponent = 0;
  for (const Factor& x : f.singles) {
    const double dr = sr - x.root.real();
    for (int k = 0; k < x.multiplicity; ++k) re *= dr;
    RenormalizeReal(&re, &exponent);
  }
  for (const Factor& x : f.pairs) {
    const double a = sr - x.root.real();
    const double b = -x.root.imag(), c = x.root.imag();
    const double qr = a * a - b * c;
    for (int k = 0; k < x.multiplicity; ++k) re *= qr;
    RenormalizeReal(&re, &exponent);
  }
  *re_out = re;
  *exp_out = exponent;
}

}  // namespace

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
