// The loop data every part of the root-locus unit shares: the factors of D and N, pole/zero
// cancellation, the scales, K at a point and the multiple-root test (the factored evaluation is in
// root_locus_eval.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

namespace {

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
