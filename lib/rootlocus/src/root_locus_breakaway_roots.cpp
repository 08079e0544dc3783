// The roots of the breakaway polynomial B = N D' - N' D of a delay-free loop, certified from
// its factored form B = N D (D'/D - N'/N) by the Aberth-Ehrlich core (root_locus_aberth.hpp):
// the start points, the evaluation of B'/B and of the |W_i| bound from the factors, and the
// fallback from one start rule to the other.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "root_locus_aberth.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

using aberth::AberthProblem;
using aberth::kCertifiedMinDegree;
using aberth::kEps;
using aberth::SolveCertified;
using aberth::StartPoints;
using aberth::V2;

// Starting values for the roots of B = N D' - N' D (degree n + m - 1). They lie among the poles
// and zeros: a root of L = D'/D - N'/N = sum_k w_k / (s - r_k) (w_k = +mu_k at a pole, -mu_k at a
// zero) is where the pulls of the sites balance, and a site of multiplicity mu is a root of B of
// multiplicity mu - 1. Two rules (`local` chooses), each giving n + m starts for the n + m - 1
// roots, less one:
// - local: near a simple site r_k, w_k / (s - r_k) balances the pull of the others,
//   R_k(s) = sum_{j != k} w_j / (s - r_j), at s = r_k - w_k / R_k(r_k); that start is taken when
//   it stays within half the distance to the nearest other site (turned by 0.05 rad, so that a
//   real start does not stay on the real axis), else the tenth-of-the-way start below. The least
//   local start is left out: the largest |w_k / R_k| over the nearest distance, a tenth-of-the-way
//   start counting as 1, the first among equals.
// - not local (the rule before session 19): mu starts a tenth of the way toward the nearest other
//   site (turned by 0.05 rad; on a small circle when mu > 1), less the one farthest from the
//   constellation's centre.
// On the row-6 peer loop the local rule takes the iteration from 91 to 70 evaluations (order 30:
// 144 to 115); the Newton-polygon circles of StartPoints take about twice as many as the second.
// Empty when the rule does not give deg distinct points.
std::vector<Complex> BreakawayStarts(const LoopData& loop, int deg, bool local) {
  struct Site {
    Complex root;
    double weight;  // +multiplicity at a pole, -multiplicity at a zero
    int multiplicity;
  };
  std::vector<Site> sites;
  sites.reserve(loop.fden.factors.size() + loop.fnum.factors.size());
  for (const Factor& r : loop.fden.factors)
    sites.push_back({r.root, 1.0 * r.multiplicity, r.multiplicity});
  for (const Factor& r : loop.fnum.factors)
    sites.push_back({r.root, -1.0 * r.multiplicity, r.multiplicity});
  std::vector<Complex> z;
  if (sites.empty()) return z;
  std::vector<double>
      reach;  // local: |step| / nearest distance of each start (1: tenth-of-the-way)
  z.reserve(static_cast<std::size_t>(loop.n + loop.m));
  reach.reserve(z.capacity());
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const Site& site = sites[k];
    double nearest = std::numeric_limits<double>::infinity();
    Complex toward = site.root + 1.0;
    double rr = 0.0, ri = 0.0;  // R_k(r_k)
    for (std::size_t j = 0; j < sites.size(); ++j) {
      const Complex d = site.root - sites[j].root;
      const double dm = Modulus(d);  // not hypot: only the nearest is taken
      if (dm > 0.0 && dm < nearest) {
        nearest = dm;
        toward = sites[j].root;
      }
      if (!local || j == k) continue;
      const Complex inv = Reciprocal(d);
      rr += sites[j].weight * inv.real();
      ri += sites[j].weight * inv.imag();
    }
    if (local && site.multiplicity == 1) {
      const Complex step = -site.weight * Reciprocal(Complex(rr, ri));
      const double step_reach = Modulus(step) / nearest;
      if (step_reach < 0.5) {  // false for NaN
        z.push_back(site.root + step * Complex(1.0, 0.05));
        reach.push_back(step_reach);
        continue;
      }
    }
    const Complex off = 0.1 * (toward - site.root) * Complex(1.0, 0.05);
    if (site.multiplicity == 1) {
      // off times polar(1, 0) = (1, +0), the product written out (the same doubles).
      z.push_back(site.root + Complex(off.real() * 1.0 - off.imag() * 0.0,
                                      off.real() * 0.0 + off.imag() * 1.0));
      reach.push_back(1.0);
      continue;
    }
    for (int i = 0; i < site.multiplicity; ++i) {
      z.push_back(site.root +
                  off * std::polar(1.0, 2.0 * std::numbers::pi * i / site.multiplicity));
      reach.push_back(1.0);
    }
  }
  if (!local) {
    Complex centre = 0.0;
    for (const Site& s : sites) centre += s.root;
    centre /= static_cast<double>(sites.size());
    for (std::size_t i = 0; i < z.size(); ++i) reach[i] = Modulus(z[i] - centre);
  }
  while (static_cast<int>(z.size()) > deg) {
    std::size_t drop = 0;
    for (std::size_t i = 1; i < z.size(); ++i)
      if (reach[i] > reach[drop]) drop = i;
    z.erase(z.begin() + static_cast<std::ptrdiff_t>(drop));
    reach.erase(reach.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  for (std::size_t i = 0; i < z.size(); ++i)
    for (std::size_t j = i + 1; j < z.size(); ++j)
      if (z[i] == z[j]) return {};
  if (static_cast<int>(z.size()) != deg) return {};
  return z;
}

namespace {

// 1/(z - r) of a single root r.
struct SingleTerm {
  double cr, ci;
};
inline SingleTerm Single(Complex z, Complex root) {
  const double dr = z.real() - root.real(), di = z.imag() - root.imag();
  const double inv = 1.0 / (dr * dr + di * di);
  return {dr * inv, -di * inv};
}

// A conjugate pair r, conj r at z (CertifiedBreakawayRoots' comment): P = 1/q = (pr, pi), the
// sum of the two reciprocals (er, ei) and the scale 2 |a| + |b| + |c| of their moduli' bound.
struct PairTerm {
  double pr, pi, er, ei, scale;
};
inline PairTerm Pair(Complex z, Complex root) {
  const double a = z.real() - root.real();
  const double bi = z.imag() - root.imag(), ci = z.imag() + root.imag();
  const double gr = a * a - bi * ci, gi = a * (bi + ci);
  const double inv = 1.0 / (gr * gr + gi * gi);
  const double pr = gr * inv, pi = -gi * inv;
  return {pr, pi, 2.0 * a * pr - (bi + ci) * pi, 2.0 * a * pi + (bi + ci) * pr,
          2.0 * std::abs(a) + std::abs(bi) + std::abs(ci)};
}

// Every factor simple and paired (CertifiedBreakawayRootsFrom): the terms two at a time, one in
// each lane of a vector of two doubles (the same operations on each lane as on the scalars, so
// the same doubles), summed in the order of the factors. The roots of each group (D's singles,
// D's pairs, N's singles, N's pairs) as {Re r_k, Re r_k+1}, {Im r_k, Im r_k+1}, an odd group's
// last lane a copy of its other (computed, not summed). Single and Pair above are the general
// path's. On row 6 an evaluation took 485 instructions with GCC's own vectorisation of the scalar
// loops over the Factors, 390 so.
using V2i = std::int64_t __attribute__((vector_size(16)));

inline V2 Abs(V2 x) {
  const V2i mask = {std::numeric_limits<std::int64_t>::max(),
                    std::numeric_limits<std::int64_t>::max()};
  return std::bit_cast<V2>(std::bit_cast<V2i>(x) & mask);
}

struct TermSums {
  V2 l = {0.0, 0.0};   // L
  V2 s = {0.0, 0.0};   // (N D)'/(N D)
  V2 q = {0.0, 0.0};   // -L'
  double bound = 0.0;  // the bound of sum |terms|
  // One term x (its real and imaginary parts), t, b: L += sign x (an addition or a
  // subtraction), (N D)'/(N D) += x, -L' += sign t, the bound += b.
  template <bool kPlus>
  void Add(V2 x, V2 t, double b) {
    l = kPlus ? l + x : l - x;
    s += x;
    q = kPlus ? q + t : q - t;
    bound += b;
  }
};

struct SimpleRoots {
  std::vector<V2> v;  // per group and two roots: {Re, Re}, {Im, Im}
  std::size_t count[4] = {0, 0, 0, 0};
  SimpleRoots() = default;
  explicit SimpleRoots(const LoopData& loop) {
    const std::vector<Factor>* groups[4] = {&loop.fden.singles, &loop.fden.pairs,
                                            &loop.fnum.singles, &loop.fnum.pairs};
    std::size_t size = 0;
    for (const std::vector<Factor>* g : groups) size += g->size() + 1;
    v.reserve(size);
    for (int k = 0; k < 4; ++k) {
      const std::vector<Factor>& g = *groups[k];
      count[k] = g.size();
      for (std::size_t i = 0; i < g.size(); i += 2) {
        const Complex a = g[i].root, b = g[i + 1 < g.size() ? i + 1 : i].root;
        v.push_back(V2{a.real(), b.real()});
        v.push_back(V2{a.imag(), b.imag()});
      }
    }
  }
};

// Single's terms of two roots: 1/(s - r) = (cr, ci), its square (tr, ti), |cr| + |ci|.
template <bool kPlus>
inline const V2* AddSingles(const V2* r, std::size_t count, V2 zr, V2 zi, TermSums* s) {
  for (std::size_t k = 0; k < count; k += 2, r += 2) {
    const V2 dr = zr - r[0], di = zi - r[1];
    const V2 inv = 1.0 / (dr * dr + di * di);
    const V2 cr = dr * inv, ci = -di * inv;
    const V2 tr = cr * cr - ci * ci, ti = 2.0 * cr * ci;
    const V2 b = Abs(cr) + Abs(ci);
    s->Add<kPlus>(V2{cr[0], ci[0]}, V2{tr[0], ti[0]}, b[0]);
    if (k + 1 < count) s->Add<kPlus>(V2{cr[1], ci[1]}, V2{tr[1], ti[1]}, b[1]);
  }
  return r;
}

// Pair's terms of two conjugate pairs: the reciprocals' sum (er, ei), the squares' sum minus 2 P
// (tr, ti), the moduli's bound.
template <bool kPlus>
inline const V2* AddPairs(const V2* r, std::size_t count, V2 zr, V2 zi, TermSums* s) {
  for (std::size_t k = 0; k < count; k += 2, r += 2) {
    const V2 a = zr - r[0];
    const V2 bi = zi - r[1], ci = zi + r[1];
    const V2 bc = bi + ci;
    const V2 gr = a * a - bi * ci, gi = a * bc;
    const V2 inv = 1.0 / (gr * gr + gi * gi);
    const V2 pr = gr * inv, pi = -gi * inv;
    const V2 er = 2.0 * a * pr - bc * pi, ei = 2.0 * a * pi + bc * pr;
    const V2 tr = er * er - ei * ei - 2.0 * pr, ti = 2.0 * er * ei - 2.0 * pi;
    const V2 scale = 2.0 * Abs(a) + Abs(bi) + Abs(ci);
    const V2 b = scale * (Abs(pr) + Abs(pi));
    s->Add<kPlus>(V2{er[0], ei[0]}, V2{tr[0], ti[0]}, b[0]);
    if (k + 1 < count) s->Add<kPlus>(V2{er[1], ei[1]}, V2{tr[1], ti[1]}, b[1]);
  }
  return r;
}

// A ScaledComplex product in registers: ScaledComplex::Multiply's arithmetic, its renormalisation
// (rare) out of line with the parts by value (through a ScaledComplex in memory, GCC kept the
// mantissa there at every factor: about 55 instructions a factor of the Weierstrass products).
[[gnu::noinline]] ScaledComplex Renormalized(double re, double im, int exponent) {
  ScaledComplex s;
  s.mantissa = Complex(re, im);
  s.exponent = exponent;
  s.Rescale();
  return s;
}

struct Product {
  double re = 1.0, im = 0.0;
  int exponent = 0;
  void Multiply(double qr, double qi) {
    const double r = re * qr - im * qi;
    const double i = re * qi + im * qr;
    re = r;
    im = i;
    const double mag = std::max(std::abs(r), std::abs(i));
    if (mag > 0x1p200 || mag < 0x1p-200) [[unlikely]] {
      const ScaledComplex s = Renormalized(re, im, exponent);
      re = s.mantissa.real();
      im = s.mantissa.imag();
      exponent = s.exponent;
    }
  }
  ScaledComplex Scaled() const {
    ScaledComplex s;
    s.mantissa = Complex(re, im);
    s.exponent = exponent;
    return s;
  }
};

// Factored::Value of D or N (every factor simple and paired) from its groups in SimpleRoots: the
// same factors s - r and q = (s - r)(s - conj r), formed two at a time, multiplied in the same
// order with the same renormalisation (Factored::Value's step is ScaledComplex::Multiply's).
inline const V2* MultiplySingles(const V2* r, std::size_t count, V2 zr, V2 zi, Product* p) {
  for (std::size_t k = 0; k < count; k += 2, r += 2) {
    const V2 dr = zr - r[0], di = zi - r[1];
    p->Multiply(dr[0], di[0]);
    if (k + 1 < count) p->Multiply(dr[1], di[1]);
  }
  return r;
}

inline const V2* MultiplyPairs(const V2* r, std::size_t count, V2 zr, V2 zi, Product* p) {
  for (std::size_t k = 0; k < count; k += 2, r += 2) {
    const V2 a = zr - r[0];
    const V2 b = zi - r[1], c = zi + r[1];
    const V2 qr = a * a - b * c, qi = a * (b + c);
    p->Multiply(qr[0], qi[0]);
    if (k + 1 < count) p->Multiply(qr[1], qi[1]);
  }
  return r;
}

}  // namespace

std::optional<std::vector<Complex>> CertifiedBreakawayRootsFrom(const LoopData& loop,
                                                                std::vector<Complex> starts) {
  // B = N D' - N' D = N D L with L = D'/D - N'/N = sum m/(s - p) - sum m/(s - z), evaluated from
  // the factors (full relative accuracy where the expanded B has lost digits); lead(B) =
  // (n - m) lead(N) lead(D), degree n + m - 1.
  const int q = loop.n - loop.m;
  const int deg = loop.n + loop.m - 1;
  if (loop.delay_s > 0.0 || q < 1 || deg < 2 || static_cast<int>(starts.size()) != deg) {
    return std::nullopt;
  }
  const double lead = q * loop.fnum.lead * loop.fden.lead;
  // One pass over the factors: L, L', (N D)'/(N D) and an upper bound of sum m/|s - r| (the
  // scale of the rounding error of L), |1/(s - r)| <= |Re| + |Im| of 1/(s - r). A conjugate
  // pair (Factored::Pair) is one term: with q = (s - r)(s - conj r) = (a^2 - b c) + j a (b + c)
  // (a = Re(s - r), b = Im s - Im r, c = Im s + Im r) and P = 1/q, the two reciprocals sum to
  // (2 a + j (b + c)) P and their squares to that squared minus 2 P; their moduli add up to
  // (|s - r| + |s - conj r|) |P| <= (2 |a| + |b| + |c|) (|Re P| + |Im P|).
  // Every factor simple and paired: the same sums with the multiplicity 1 and the sign +-1 of
  // each term applied as an addition or a subtraction (1 x = x and x + (-y) = x - y exactly: the
  // same doubles without the multiplications), in the same order (D's singles and pairs, then N's).
  const bool simple = loop.fden.paired && loop.fnum.paired && loop.fden.simple && loop.fnum.simple;
  const SimpleRoots roots = simple ? SimpleRoots(loop) : SimpleRoots();
  // Inlined into `evaluate`, which is kept out of line (one copy of it: GCC otherwise inlines
  // each evaluation into SolveCertified, and the sweeps took about 8k instructions more a call on
  // row 6).
  auto simple_terms = [&](Complex z, Complex * l, Complex * l1, double* abs_sum, Complex* log_b1)
      __attribute__((always_inline)) {
    TermSums s;
    const V2 zr = {z.real(), z.real()}, zi = {z.imag(), z.imag()};
    const V2* r = roots.v.data();
    r = AddSingles<true>(r, roots.count[0], zr, zi, &s);
    r = AddPairs<true>(r, roots.count[1], zr, zi, &s);
    r = AddSingles<false>(r, roots.count[2], zr, zi, &s);
    AddPairs<false>(r, roots.count[3], zr, zi, &s);
    *l = Complex(s.l[0], s.l[1]);
    *l1 = Complex(-s.q[0], -s.q[1]);
    *abs_sum = s.bound;
    *log_b1 = Complex(s.s[0], s.s[1]);
  };
  auto terms = [&](Complex z, Complex* l, Complex* l1, double* abs_sum, Complex* log_b1) {
    if (simple) {
      simple_terms(z, l, l1, abs_sum, log_b1);
      return;
    }
    double lr = 0.0, li = 0.0, sr = 0.0, si = 0.0, qr = 0.0, qi = 0.0, bound = 0.0;
    for (const Factored* f : {&loop.fden, &loop.fnum}) {
      const double sign = f == &loop.fden ? 1.0 : -1.0;
      for (const Factor& r : f->paired ? f->singles : f->factors) {
        const auto [cr, ci] = Single(z, r.root);
        const double m = r.multiplicity;
        lr += sign * m * cr;
        li += sign * m * ci;
        sr += m * cr;
        si += m * ci;
        qr += sign * m * (cr * cr - ci * ci);
        qi += sign * m * (2.0 * cr * ci);
        bound += m * (std::abs(cr) + std::abs(ci));
      }
      if (!f->paired) continue;
      for (const Factor& r : f->pairs) {
        const auto [pr, pi, er, ei, scale] = Pair(z, r.root);
        const double m = r.multiplicity;
        lr += sign * m * er;
        li += sign * m * ei;
        sr += m * er;
        si += m * ei;
        qr += sign * m * (er * er - ei * ei - 2.0 * pr);
        qi += sign * m * (2.0 * er * ei - 2.0 * pi);
        bound += m * scale * (std::abs(pr) + std::abs(pi));
      }
    }
    *l = Complex(lr, li);
    *l1 = Complex(-qr, -qi);  // L' = -sum m/(s - p)^2 + sum m/(s - z)^2
    *abs_sum = bound;
    *log_b1 = Complex(sr, si);  // (N D)'/(N D)
  };
  struct Value {
    bool ok = false;
    Complex ratio;
    bool converged = false;
    double backward = 0.0;
    Complex l;
    double abs_sum = 0.0;
  };
  auto evaluate = [&](Complex z) __attribute__((noinline)) {
    Value v;
    Complex l1, nd1;
    terms(z, &v.l, &l1, &v.abs_sum, &nd1);
    const Complex l = v.l;
    const double abs_sum = v.abs_sum;
    v.backward = abs_sum > 0.0 && std::isfinite(abs_sum) ? Modulus(l) / abs_sum : 0.0;
    if (!std::isfinite(abs_sum) || l == 0.0) return v;
    const Complex inv = nd1 + l1 / l;  // B'/B
    if (inv == 0.0) return v;
    v.ratio = 1.0 / inv;
    v.converged = Modulus(l) <= 8.0 * (deg + 2) * kEps * abs_sum;
    v.ok = std::isfinite(v.ratio.real()) && std::isfinite(v.ratio.imag());
    return v;
  };
  auto weierstrass = [&](const std::vector<Complex>& z, std::size_t i, const Value& v) {
    if (!std::isfinite(v.abs_sum)) return std::numeric_limits<double>::infinity();
    ScaledComplex nd, dv;
    if (simple) {
      const V2 zr = {z[i].real(), z[i].real()}, zi = {z[i].imag(), z[i].imag()};
      const V2* r = roots.v.data();
      Product dp{loop.fden.lead}, np{loop.fnum.lead};
      r = MultiplySingles(r, roots.count[0], zr, zi, &dp);
      r = MultiplyPairs(r, roots.count[1], zr, zi, &dp);
      r = MultiplySingles(r, roots.count[2], zr, zi, &np);
      MultiplyPairs(r, roots.count[3], zr, zi, &np);
      dv = dp.Scaled();
      nd = np.Scaled();
    } else {
      nd = loop.fnum.Value(z[i]);
      dv = loop.fden.Value(z[i]);
    }
    nd.mantissa *= dv.mantissa;
    nd.exponent += dv.exponent;
    // |B| bound: |N D| (|L| + error of L) with the product's rounding.
    ScaledComplex num;
    num.mantissa = Modulus(nd.mantissa) * (Modulus(v.l) + 8.0 * (deg + 2) * kEps * v.abs_sum) *
                   (1.0 + 4.0 * (deg + 2) * kEps);
    num.exponent = nd.exponent;
    Product prod{lead};
    for (std::size_t j = 0; j < z.size(); ++j) {
      if (j == i) continue;
      const Complex d = z[i] - z[j];
      if (d == 0.0) return std::numeric_limits<double>::infinity();
      prod.Multiply(d.real(), d.imag());
    }
    if (prod.re == 0.0 && prod.im == 0.0) return std::numeric_limits<double>::infinity();
    return Modulus(num.Ratio(prod.Scaled())) * (1.0 + 8.0 * deg * kEps);
  };
  const AberthProblem prob{deg, evaluate, weierstrass};
  if (!SolveCertified(prob, &starts)) return std::nullopt;
  return starts;  // the roots
}

std::optional<std::vector<Complex>> CertifiedBreakawayRoots(const LoopData& loop,
                                                            const Polynomial& b) {
  const int deg = loop.n + loop.m - 1;
  if (loop.delay_s > 0.0 || loop.n <= loop.m || deg < 2 || b.Degree() != deg) return std::nullopt;
  if (deg < kCertifiedMinDegree) return std::nullopt;
  // The local starts first. When the iteration from them fails, the one from the starts of the
  // rule before session 19 (or the Newton-polygon circles): the earlier computation (the same
  // operations, except that the polish now stops before a step across the real axis), so that a
  // loop certified before is certified still. Either way every root returned is certified by its
  // disc (root_locus_aberth.hpp): deg B disjoint discs, one root of B each, so none is missed.
  std::vector<Complex> z = BreakawayStarts(loop, deg, true);
  if (static_cast<int>(z.size()) == deg) {
    if (std::optional<std::vector<Complex>> r = CertifiedBreakawayRootsFrom(loop, std::move(z)))
      return r;
  }
  z = BreakawayStarts(loop, deg, false);
  if (static_cast<int>(z.size()) != deg) z = StartPoints(b.Ascending());
  return CertifiedBreakawayRootsFrom(loop, std::move(z));
}

}  // namespace locus::detail
