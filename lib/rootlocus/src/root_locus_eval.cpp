// Factored evaluation of D and N for the root locus and the shared loop data (the assignment
// solver is in root_locus_assign.cpp).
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

// (re + j im) *= (qr + j qi)^m in real arithmetic (no __muldc3), then renormalised (inline, with
// the simple factor, m = 1, without the loop).
inline void MultiplyPower(double* re, double* im, int* exponent, double qr, double qi, int m) {
  double r = *re, i = *im;
  if (m == 1) [[likely]] {
    const double t = r * qr - i * qi;
    i = r * qi + i * qr;
    r = t;
  } else {
    for (int k = 0; k < m; ++k) {
      const double t = r * qr - i * qi;
      i = r * qi + i * qr;
      r = t;
    }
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

Factored MakeFactored(const Polynomial& p, std::vector<std::string>* notes, const char* what) {
  Factored f;
  f.lead = p.Leading();
  f.degree = std::max(0, p.Degree());
  if (p.Degree() <= 0) return f;
  const RootsResult roots = LocusRoots(p);  // no leading trim: the factors keep the degree
  if (!roots.converged && notes) {
    notes->push_back(std::string("the roots of the ") + what +
                     " did not all meet the backward-error test: " + roots.message);
  }
  for (const Root& r : roots.roots) f.factors.push_back({r.value, r.multiplicity});
  return f;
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
  double re = lead, im = 0.0;
  int exponent = 0;
  const double sr = s.real(), si = s.imag();
  if (simple) {
    // Every factor simple: the loops below without multiplicities (the same arithmetic).
    for (const Factor& f : singles) {
      const double dr = sr - f.root.real(), di = si - f.root.imag();
      const double r = re * dr - im * di;
      im = re * di + im * dr;
      re = r;
      Renormalize(&re, &im, &exponent);
    }
    for (const Factor& f : pairs) {
      const double a = sr - f.root.real();
      const double b = si - f.root.imag(), c = si + f.root.imag();
      const double qr = a * a - b * c, qi = a * (b + c);
      const double r = re * qr - im * qi;
      im = re * qi + im * qr;
      re = r;
      Renormalize(&re, &im, &exponent);
    }
    return {Complex(re, im), exponent};
  }
  for (const Factor& f : singles)
    MultiplyPower(&re, &im, &exponent, sr - f.root.real(), si - f.root.imag(), f.multiplicity);
  for (const Factor& f : pairs) {  // (s - r)(s - conj r), as in Evaluate
    const double a = sr - f.root.real();
    const double b = si - f.root.imag(), c = si + f.root.imag();
    MultiplyPower(&re, &im, &exponent, a * a - b * c, a * (b + c), f.multiplicity);
  }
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
}

#if defined(__GNUC__) && !defined(__clang__)
// GCC's SLP vectorizer packs pieces of the pair loop into vector registers with as many shuffles
// as it saves (measured: 85 instructions per pair with it, fewer without).
__attribute__((optimize("no-tree-slp-vectorize")))
#endif
void Factored::Evaluate(Complex s, ScaledComplex* value, Complex* first, Complex* second) const {
  if (!paired) {
    *value = Value(s);
    LogDerivatives(s, first, second);
    return;
  }
  double re = lead, im = 0.0;
  int exponent = 0;
  double ar = 0.0, ai = 0.0, br = 0.0, bi = 0.0;
  const double sr = s.real(), si = s.imag();
  if (simple) {
    // Every factor simple: the loops below without multiplicities (the same arithmetic).
    for (const Factor& f : singles) {
      const double dr = sr - f.root.real(), di = si - f.root.imag();
      const double r = re * dr - im * di;
      im = re * di + im * dr;
      re = r;
      Renormalize(&re, &im, &exponent);
      const double inv = 1.0 / (dr * dr + di * di);
      const double cr = dr * inv, ci = -di * inv;
      ar += cr;
      ai += ci;
      br += cr * cr - ci * ci;
      bi += 2.0 * cr * ci;
    }
    for (const Factor& f : pairs) {
      const double a = sr - f.root.real();
      const double b = si - f.root.imag(), c = si + f.root.imag();
      const double bc = b + c;
      const double qr = a * a - b * c, qi = a * bc;
      const double r = re * qr - im * qi;
      im = re * qi + im * qr;
      re = r;
      Renormalize(&re, &im, &exponent);
      const double inv = 1.0 / (qr * qr + qi * qi);
      const double pr = qr * inv, pi = -qi * inv;
      const double a2 = 2.0 * a;
      const double lr = a2 * pr - bc * pi;
      const double li = a2 * pi + bc * pr;
      ar += lr;
      ai += li;
      br += lr * lr - li * li - 2.0 * pr;
      bi += 2.0 * lr * li - 2.0 * pi;
    }
    *value = {Complex(re, im), exponent};
    *first = Complex(ar, ai);
    *second = Complex(br, bi);
    return;
  }
  // A simple factor (m = 1) adds its terms unscaled (m * x = x exactly).
  for (const Factor& f : singles) {
    const double dr = sr - f.root.real(), di = si - f.root.imag();
    MultiplyPower(&re, &im, &exponent, dr, di, f.multiplicity);
    const double inv = 1.0 / (dr * dr + di * di);
    const double cr = dr * inv, ci = -di * inv;
    const double tr = cr * cr - ci * ci, ti = 2.0 * cr * ci;
    if (f.multiplicity == 1) [[likely]] {
      ar += cr;
      ai += ci;
      br += tr;
      bi += ti;
    } else {
      const double m = static_cast<double>(f.multiplicity);
      ar += m * cr;
      ai += m * ci;
      br += m * tr;
      bi += m * ti;
    }
  }
  for (const Factor& f : pairs) {
    const double a = sr - f.root.real();
    const double b = si - f.root.imag(), c = si + f.root.imag();
    const double bc = b + c;
    const double qr = a * a - b * c, qi = a * bc;  // (s - r)(s - conj r)
    MultiplyPower(&re, &im, &exponent, qr, qi, f.multiplicity);
    const double inv = 1.0 / (qr * qr + qi * qi);
    const double pr = qr * inv, pi = -qi * inv;  // P = 1/q
    const double a2 = 2.0 * a;
    const double lr = a2 * pr - bc * pi;  // L = (2a + j(b + c)) P
    const double li = a2 * pi + bc * pr;
    const double tr = lr * lr - li * li - 2.0 * pr;  // L^2 - 2 P
    const double ti = 2.0 * lr * li - 2.0 * pi;
    if (f.multiplicity == 1) [[likely]] {
      ar += lr;
      ai += li;
      br += tr;
      bi += ti;
    } else {
      const double m = static_cast<double>(f.multiplicity);
      ar += m * lr;
      ai += m * li;
      br += m * tr;
      bi += m * ti;
    }
  }
  *value = {Complex(re, im), exponent};
  *first = Complex(ar, ai);
  *second = Complex(br, bi);
}

std::vector<Complex> Factored::All() const {
  std::vector<Complex> out;
  for (const Factor& f : factors)
    out.insert(out.end(), static_cast<std::size_t>(f.multiplicity), f.root);
  return out;
}

Complex LoopData::GainAt(Complex s) const {
  ScaledComplex d = fden.Value(s);
  const ScaledComplex nv = fnum.Value(s);
  if (nv.mantissa == 0.0) return {std::numeric_limits<double>::infinity(), 0.0};
  if (delay_s > 0.0) {
    // exp(sT) = 2^(Re(s) T / ln 2) exp(j Im(s) T), with the power of two in the exponent.
    const double x = s.real() * delay_s / std::numbers::ln2;
    const double whole = std::floor(x);
    d.mantissa *= std::exp2(x - whole) * std::polar(1.0, s.imag() * delay_s);
    d.exponent += static_cast<int>(whole);
  }
  return -d.Ratio(nv);
}

// Removes one instance of `root` from f (the factor nearest it).
void RemoveOne(Factored* f, Complex root) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < f->factors.size(); ++i)
    if (std::abs(f->factors[i].root - root) < std::abs(f->factors[best].root - root)) best = i;
  if (--f->factors[best].multiplicity == 0)
    f->factors.erase(f->factors.begin() + static_cast<long>(best));
  --f->degree;
}

LoopData PrepareLoop(const TransferFunction& g, bool negative, double cancel_tolerance,
                     std::vector<Complex>* cancelled) {
  LoopData loop;
  loop.num = g.Num();
  loop.den = g.Den();
  loop.delay_s = g.Delay();
  loop.sign = negative ? -1.0 : 1.0;
  loop.fden = MakeFactored(loop.den, &loop.notes, "denominator");
  loop.fnum = MakeFactored(loop.num, &loop.notes, "numerator");
  // Pole/zero cancellation with TransferFunction::Minimal's rule (a zero and its nearest pole
  // closer than tolerance * max(1, |z|, |p|); conjugate pairs together), on these roots.
  std::vector<Complex> removed;
  if (cancel_tolerance > 0.0) {
    for (bool again = true; again;) {
      again = false;
      const std::vector<Complex> zeros = loop.fnum.All(), poles = loop.fden.All();
      for (Complex z : zeros) {
        if (z.imag() < 0.0 || poles.empty()) continue;
        Complex p = poles.front();
        for (Complex q : poles)
          if (std::abs(q - z) < std::abs(p - z)) p = q;
        if (std::abs(p - z) > cancel_tolerance * std::max({1.0, std::abs(z), std::abs(p)}))
          continue;
        const Complex mid = 0.5 * (z + p);
        RemoveOne(&loop.fnum, z);
        RemoveOne(&loop.fden, p);
        removed.push_back(mid);
        if (z.imag() > 0.0) {
          RemoveOne(&loop.fnum, std::conj(z));
          RemoveOne(&loop.fden, std::conj(p));
          removed.push_back(std::conj(mid));
        }
        again = true;
        break;
      }
    }
  }
  if (!removed.empty()) {
    loop.num = Polynomial::FromRoots(loop.fnum.All(), loop.num.Leading());
    loop.den = Polynomial::FromRoots(loop.fden.All(), loop.den.Leading());
  }
  if (cancelled) *cancelled = removed;
  loop.fden.Pair();
  loop.fnum.Pair();
  loop.n = loop.den.Degree();
  loop.m = loop.num.Degree();
  double big = 0.0;
  double small = std::numeric_limits<double>::infinity();
  for (const Factored* f : {&loop.fden, &loop.fnum}) {
    for (const Factor& r : f->factors) {
      const double a = std::abs(r.root);
      big = std::max(big, a);
      if (a > 0.0) small = std::min(small, a);
    }
  }
  const int q = loop.n - loop.m;
  if (q >= 1 && loop.n >= 1) {
    const double sum_p = -loop.den[loop.n - 1] / loop.den[loop.n];
    const double sum_z = loop.m >= 1 ? -loop.num[loop.m - 1] / loop.num[loop.m] : 0.0;
    big = std::max(big, std::abs((sum_p - sum_z) / q));
  }
  loop.scale = big > 0.0 ? big : 1.0;
  loop.scale_floor = std::isfinite(small) ? small : loop.scale;
  return loop;
}

bool IsMultipleRoot(const LoopData& loop, Complex s) {
  // D'/D - N'/N + T = sum m/(s - p) - sum m/(s - z) + T, compared with the sum of the moduli of
  // its terms (the scale of its rounding error).
  Complex gap = loop.delay_s;
  double scale = loop.delay_s;
  for (const Factor& f : loop.fden.factors) {
    const Complex term = static_cast<double>(f.multiplicity) / (s - f.root);
    gap += term;
    scale += Modulus(term);
  }
  for (const Factor& f : loop.fnum.factors) {
    const Complex term = static_cast<double>(f.multiplicity) / (s - f.root);
    gap -= term;
    scale += Modulus(term);
  }
  return std::isfinite(scale) && std::abs(gap) <= tol::kLocusMultipleRoot * scale;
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

void EvaluateCharacteristic(const LoopData& loop, Complex s, double gain, CharValue* into) {
  ScaledComplex dv, kv;
  Complex ld1, ld2, ln1, ln2;
  loop.fden.Evaluate(s, &dv, &ld1, &ld2);
  loop.fnum.Evaluate(s, &kv, &ln1, &ln2);
  kv.mantissa *= gain;
  if (dv.mantissa == 0.0 || kv.mantissa == 0.0) [[unlikely]] {
    EvaluateAtRoot(loop, s, gain, dv, kv, ld1, ld2, ln1, ln2, into);
    return;
  }
  // s at no pole or zero: EvaluateAtRoot's arithmetic without its root cases.
  CharValue& out = *into;
  const int e = std::max(dv.exponent, kv.exponent);
  out.d = Ldexp(dv.mantissa, dv.exponent - e);
  out.kn = Ldexp(kv.mantissa, kv.exponent - e);
  if (out.kn == 0.0) ln1 = ln2 = 0.0;
  out.f = out.d + out.kn;
  const Complex d1 = out.d * ld1;
  const Complex n1 = out.kn * ln1;
  out.f1 = d1 + n1;
  out.f2 = out.d * (ld1 * ld1 - ld2) + out.kn * (ln1 * ln1 - ln2);
  out.kn1 = n1;
  out.exponent = e;
  out.finite = std::isfinite(out.f.real()) && std::isfinite(out.f.imag()) &&
               std::isfinite(out.f1.real()) && std::isfinite(out.f1.imag()) &&
               std::isfinite(out.f2.real()) && std::isfinite(out.f2.imag()) &&
               std::isfinite(n1.real()) && std::isfinite(n1.imag());
}

CharValue EvaluateCharacteristicValue(const LoopData& loop, Complex s, double gain,
                                      const CharValue& near) {
  CharValue out = near;
  EvaluateCharacteristicValue(loop, s, gain, &out);
  return out;
}

void EvaluateCharacteristicValue(const LoopData& loop, Complex s, double gain, CharValue* cv) {
  const ScaledComplex dv = loop.fden.Value(s);
  ScaledComplex kv = loop.fnum.Value(s);
  kv.mantissa *= gain;
  cv->d = Ldexp(dv.mantissa, dv.exponent - cv->exponent);
  cv->kn = kv.mantissa == 0.0 ? Complex(0.0) : Ldexp(kv.mantissa, kv.exponent - cv->exponent);
  cv->f = cv->d + cv->kn;
  if (!std::isfinite(cv->f.real()) || !std::isfinite(cv->f.imag())) cv->finite = false;
}

double NormalizeDeg(double deg) {
  double x = std::fmod(deg, 360.0);
  if (x <= -180.0) x += 360.0;
  if (x > 180.0) x -= 360.0;
  return x;
}

bool GainRange::Contains(double abs_gain) const {
  const double slack = 1e-12;
  if (abs_gain < min * (1.0 - slack)) return false;
  if (max > 0.0 && abs_gain > max * (1.0 + slack)) return false;
  return true;
}

}  // namespace locus::detail
