// The roots of the breakaway polynomial B = N D' - N' D of a delay-free loop, certified from
// its factored form B = N D (D'/D - N'/N) by the Aberth-Ehrlich core (root_locus_aberth.hpp):
// the start points, the evaluation of B'/B and of the |W_i| bound from the factors (two points
// at a time), the fallback from one start rule to the other, and the values at the roots that
// FindBreakawayCandidates reuses (root_locus_breakaway_roots.hpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "root_locus_aberth.hpp"
#include "root_locus_breakaway_roots.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

using aberth::AberthPairProblem;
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

// Every factor simple and paired (CertifiedBreakawayRootsFrom): the terms at two points at once,
// one point in each lane of a vector of two doubles (the same operations on each lane as on the
// scalars, so the same doubles), summed in the order of the factors, each lane a sum of its own.
// The roots of each group (D's singles, D's pairs, N's singles, N's pairs) as {Re r, Re r},
// {Im r, Im r}. Single and Pair above are the general path's. On row 6 an evaluation (with its
// B'/B) took 538 instructions with two factors in the lanes and the sums taken lane by lane
// (b9ca0fd), 430 a point so (860 a call of two points).
using V2i = std::int64_t __attribute__((vector_size(16)));

inline V2 Abs(V2 x) {
  const V2i mask = {std::numeric_limits<std::int64_t>::max(),
                    std::numeric_limits<std::int64_t>::max()};
  return std::bit_cast<V2>(std::bit_cast<V2i>(x) & mask);
}

// The same doubles (the signs of zeros too).
inline bool SameBits(Complex a, Complex b) {
  return std::bit_cast<std::uint64_t>(a.real()) == std::bit_cast<std::uint64_t>(b.real()) &&
         std::bit_cast<std::uint64_t>(a.imag()) == std::bit_cast<std::uint64_t>(b.imag());
}

// L, (N D)'/(N D), -L' and the bound of sum |terms| at the two points.
struct TermSums {
  V2 lr = {0.0, 0.0}, li = {0.0, 0.0};
  V2 sr = {0.0, 0.0}, si = {0.0, 0.0};
  V2 qr = {0.0, 0.0}, qi = {0.0, 0.0};
  V2 bound = {0.0, 0.0};
  // One term (xr, xi), (tr, ti), b: L += sign x (an addition or a subtraction),
  // (N D)'/(N D) += x, -L' += sign t, the bound += b.
  template <bool kPlus>
  void Add(V2 xr, V2 xi, V2 tr, V2 ti, V2 b) {
    lr = kPlus ? lr + xr : lr - xr;
    li = kPlus ? li + xi : li - xi;
    sr += xr;
    si += xi;
    qr = kPlus ? qr + tr : qr - tr;
    qi = kPlus ? qi + ti : qi - ti;
    bound += b;
  }
};

struct SimpleRoots {
  std::vector<V2> v;  // per group and root: {Re, Re}, {Im, Im}
  std::size_t count[4] = {0, 0, 0, 0};
  SimpleRoots() = default;
  explicit SimpleRoots(const LoopData& loop) {
    const std::vector<Factor>* groups[4] = {&loop.fden.singles, &loop.fden.pairs,
                                            &loop.fnum.singles, &loop.fnum.pairs};
    std::size_t size = 0;
    for (const std::vector<Factor>* g : groups) size += 2 * g->size();
    v.reserve(size);
    for (int k = 0; k < 4; ++k) {
      const std::vector<Factor>& g = *groups[k];
      count[k] = g.size();
      for (const Factor& f : g) {
        v.push_back(V2{f.root.real(), f.root.real()});
        v.push_back(V2{f.root.imag(), f.root.imag()});
      }
    }
  }
};

// Single's terms: 1/(s - r) = (cr, ci), its square (tr, ti), |cr| + |ci|.
template <bool kPlus>
inline const V2* AddSingles(const V2* r, std::size_t count, V2 zr, V2 zi, TermSums* s) {
  for (std::size_t k = 0; k < count; ++k, r += 2) {
    const V2 dr = zr - r[0], di = zi - r[1];
    const V2 inv = 1.0 / (dr * dr + di * di);
    const V2 cr = dr * inv, ci = -di * inv;
    const V2 tr = cr * cr - ci * ci, ti = 2.0 * cr * ci;
    s->Add<kPlus>(cr, ci, tr, ti, Abs(cr) + Abs(ci));
  }
  return r;
}

// Pair's terms: the reciprocals' sum (er, ei), the squares' sum minus 2 P (tr, ti), the moduli's
// bound.
template <bool kPlus>
inline const V2* AddPairs(const V2* r, std::size_t count, V2 zr, V2 zi, TermSums* s) {
  for (std::size_t k = 0; k < count; ++k, r += 2) {
    const V2 a = zr - r[0];
    const V2 bi = zi - r[1], ci = zi + r[1];
    const V2 bc = bi + ci;
    const V2 gr = a * a - bi * ci, gi = a * bc;
    const V2 inv = 1.0 / (gr * gr + gi * gi);
    const V2 pr = gr * inv, pi = -gi * inv;
    const V2 er = 2.0 * a * pr - bc * pi, ei = 2.0 * a * pi + bc * pr;
    const V2 tr = er * er - ei * ei - 2.0 * pr, ti = 2.0 * er * ei - 2.0 * pi;
    const V2 scale = 2.0 * Abs(a) + Abs(bi) + Abs(ci);
    s->Add<kPlus>(er, ei, tr, ti, scale * (Abs(pr) + Abs(pi)));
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

// Two such products, one in each lane (each lane renormalised as the scalar product is).
struct Product2 {
  V2 re, im = {0.0, 0.0};
  int exponent[2] = {0, 0};
  explicit Product2(double start) : re{start, start} {}
  void Multiply(V2 qr, V2 qi) {
    const V2 r = re * qr - im * qi;
    const V2 i = re * qi + im * qr;
    re = r;
    im = i;
    for (int k = 0; k < 2; ++k) {
      const double mag = std::max(std::abs(r[k]), std::abs(i[k]));
      if (mag > 0x1p200 || mag < 0x1p-200) [[unlikely]] {
        const ScaledComplex s = Renormalized(r[k], i[k], exponent[k]);
        re[k] = s.mantissa.real();
        im[k] = s.mantissa.imag();
        exponent[k] = s.exponent;
      }
    }
  }
  ScaledComplex Scaled(int k) const {
    ScaledComplex s;
    s.mantissa = Complex(re[k], im[k]);
    s.exponent = exponent[k];
    return s;
  }
};

// Factored::Value of D or N (every factor simple and paired) from its groups in SimpleRoots: the
// same factors s - r and q = (s - r)(s - conj r), multiplied in the same order with the same
// renormalisation (Factored::Value's step is ScaledComplex::Multiply's), at the two points.
inline const V2* MultiplySingles(const V2* r, std::size_t count, V2 zr, V2 zi, Product2* p) {
  for (std::size_t k = 0; k < count; ++k, r += 2) p->Multiply(zr - r[0], zi - r[1]);
  return r;
}

inline const V2* MultiplyPairs(const V2* r, std::size_t count, V2 zr, V2 zi, Product2* p) {
  for (std::size_t k = 0; k < count; ++k, r += 2) {
    const V2 a = zr - r[0];
    const V2 b = zi - r[1], c = zi + r[1];
    p->Multiply(a * a - b * c, a * (b + c));
  }
  return r;
}

}  // namespace

namespace {

// CertifiedBreakawayRootsFrom; with `values`, also what the last Weierstrass bounds computed at
// each point (values->size() == starts.size()).
std::optional<std::vector<Complex>> SolveBreakaway(const LoopData& loop,
                                                   std::vector<Complex> starts,
                                                   std::vector<BreakawayRootValue>* values) {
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
  // The general path: the terms one factor at a time, with the multiplicities.
  auto general_terms = [&](Complex z, Complex* l, Complex* l1, double* abs_sum, Complex* log_b1) {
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
  // The value from L, L', the bound of L's terms and (N D)'/(N D) at a point.
  auto finish = [&](Complex l, Complex l1, double abs_sum, Complex nd1)
      __attribute__((always_inline)) {
    Value v;
    v.l = l;
    v.abs_sum = abs_sum;
    v.backward = abs_sum > 0.0 && std::isfinite(abs_sum) ? Modulus(l) / abs_sum : 0.0;
    if (!std::isfinite(abs_sum) || l == 0.0) return v;
    const Complex inv = nd1 + l1 / l;  // B'/B
    if (inv == 0.0) return v;
    v.ratio = 1.0 / inv;
    v.converged = Modulus(l) <= 8.0 * (deg + 2) * kEps * abs_sum;
    v.ok = std::isfinite(v.ratio.real()) && std::isfinite(v.ratio.imag());
    return v;
  };
  auto general = [&](Complex z) {
    Complex l, l1, nd1;
    double abs_sum = 0.0;
    general_terms(z, &l, &l1, &abs_sum, &nd1);
    return finish(l, l1, abs_sum, nd1);
  };
  // Every factor simple and paired: the two points a and b in the lanes.
  auto simple_pair = [&](Complex a, Complex b, Value * va, Value * vb)
      __attribute__((always_inline)) {
    TermSums s;
    const V2 zr = {a.real(), b.real()}, zi = {a.imag(), b.imag()};
    const V2* r = roots.v.data();
    r = AddSingles<true>(r, roots.count[0], zr, zi, &s);
    r = AddPairs<true>(r, roots.count[1], zr, zi, &s);
    r = AddSingles<false>(r, roots.count[2], zr, zi, &s);
    AddPairs<false>(r, roots.count[3], zr, zi, &s);
    *va = finish(Complex(s.lr[0], s.li[0]), Complex(-s.qr[0], -s.qi[0]), s.bound[0],
                 Complex(s.sr[0], s.si[0]));
    *vb = finish(Complex(s.lr[1], s.li[1]), Complex(-s.qr[1], -s.qi[1]), s.bound[1],
                 Complex(s.sr[1], s.si[1]));
  };
  // Kept out of line (one copy each: GCC otherwise inlines each evaluation into SolveCertified,
  // and the sweeps took about 8k instructions more a call on row 6).
  auto evaluate = [&](Complex z) __attribute__((noinline)) {
    if (!simple) return general(z);
    Value v, w;
    simple_pair(z, z, &v, &w);
    return v;
  };
  auto evaluate2 = [&](Complex a, Complex b, Value * va, Value * vb) __attribute__((noinline)) {
    if (simple) {
      simple_pair(a, b, va, vb);
      return;
    }
    *va = general(a);
    *vb = general(b);
  };
  // The bound of |W_i| from |N D| at z_i (nd, the product of N's and D's values) and v there.
  auto bound = [&](ScaledComplex nd, const ScaledComplex& dv, const Value& v, const Product2& prod,
                   int k) __attribute__((always_inline)) {
    nd.mantissa *= dv.mantissa;
    nd.exponent += dv.exponent;
    // |B| bound: |N D| (|L| + error of L) with the product's rounding.
    ScaledComplex num;
    num.mantissa = Modulus(nd.mantissa) * (Modulus(v.l) + 8.0 * (deg + 2) * kEps * v.abs_sum) *
                   (1.0 + 4.0 * (deg + 2) * kEps);
    num.exponent = nd.exponent;
    if (prod.re[k] == 0.0 && prod.im[k] == 0.0) return std::numeric_limits<double>::infinity();
    return Modulus(num.Ratio(prod.Scaled(k))) * (1.0 + 8.0 * deg * kEps);
  };
  // The point each values entry was computed at (the last bound at a point is the one at the
  // root returned, except at a mirrored point, which has no bound of its own).
  std::vector<Complex> values_at;
  if (values) values_at.assign(starts.size(), Complex(std::numeric_limits<double>::quiet_NaN()));
  auto record = [&](Complex at, std::size_t i, const ScaledComplex& dv, const ScaledComplex& nd,
                    const Value& v) {
    values_at[i] = at;
    (*values)[i] = {true, dv, nd, v.l, v.abs_sum};
  };
  auto weierstrass = [&](const std::vector<Complex>& z, std::size_t i, const Value& v) {
    if (!std::isfinite(v.abs_sum)) return std::numeric_limits<double>::infinity();
    const ScaledComplex nd = loop.fnum.Value(z[i]), dv = loop.fden.Value(z[i]);
    if (values) record(z[i], i, dv, nd, v);
    Product2 prod{lead};
    for (std::size_t j = 0; j < z.size(); ++j) {
      if (j == i) continue;
      const Complex d = z[i] - z[j];
      if (d == 0.0) return std::numeric_limits<double>::infinity();
      prod.Multiply(V2{d.real(), d.real()}, V2{d.imag(), d.imag()});
    }
    return bound(nd, dv, v, prod, 0);
  };
  // The bounds at z_i and z_j (every factor simple and paired: the products in the lanes).
  auto weierstrass2 = [&](const std::vector<Complex>& z, std::size_t i, std::size_t j,
                          const Value& vi, const Value& vj, double* wi, double* wj) {
    if (!simple) {
      *wi = weierstrass(z, i, vi);
      *wj = weierstrass(z, j, vj);
      return;
    }
    const V2 zr = {z[i].real(), z[j].real()}, zi = {z[i].imag(), z[j].imag()};
    const V2* r = roots.v.data();
    Product2 dp{loop.fden.lead}, np{loop.fnum.lead};
    r = MultiplySingles(r, roots.count[0], zr, zi, &dp);
    r = MultiplyPairs(r, roots.count[1], zr, zi, &dp);
    r = MultiplySingles(r, roots.count[2], zr, zi, &np);
    MultiplyPairs(r, roots.count[3], zr, zi, &np);
    // prod_{k != i} (z_i - z_k) in lane 0, prod_{k != j} (z_j - z_k) in lane 1, in that order.
    Product2 prod{lead};
    bool coincide[2] = {false, false};
    for (std::size_t t = 0; t + 1 < z.size(); ++t) {
      const Complex a = z[t + (t >= i ? 1 : 0)], b = z[t + (t >= j ? 1 : 0)];
      V2 dr = zr - V2{a.real(), b.real()}, di = zi - V2{a.imag(), b.imag()};
      const V2i zero = (dr == 0.0) & (di == 0.0);
      if (zero[0] | zero[1]) [[unlikely]] {
        for (int k = 0; k < 2; ++k) {
          if (!zero[k]) continue;
          coincide[k] = true;
          dr[k] = 1.0;  // the bound is infinite; the lane's product goes on finite
          di[k] = 0.0;
        }
      }
      prod.Multiply(dr, di);
    }
    const Value* v[2] = {&vi, &vj};
    if (values) {
      record(z[i], i, dp.Scaled(0), np.Scaled(0), vi);
      record(z[j], j, dp.Scaled(1), np.Scaled(1), vj);
    }
    double w[2];
    for (int k = 0; k < 2; ++k) {
      w[k] = !std::isfinite(v[k]->abs_sum) || coincide[k]
                 ? std::numeric_limits<double>::infinity()
                 : bound(np.Scaled(k), dp.Scaled(k), *v[k], prod, k);
    }
    *wi = w[0];
    *wj = w[1];
  };
  const AberthPairProblem prob{deg, evaluate, evaluate2, weierstrass, weierstrass2};
  if (!SolveCertified(prob, &starts)) return std::nullopt;
  if (values) {
    // A mirrored root, conj of another's: where every factor is real or one of a pair (taken as
    // one factor q = (s - r)(s - conj r)), D, N and L there are the conjugates of the values at
    // the other, the same doubles (each factor's value and term has its parts' signs flipped,
    // and the products and sums take them in the same order), and the bound is the same.
    const bool mirrored =
        loop.fden.paired && loop.fnum.paired && loop.fden.real_singles && loop.fnum.real_singles;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      if (SameBits(values_at[k], starts[k])) continue;
      (*values)[k].known = false;
      if (!mirrored) continue;
      for (std::size_t i = 0; i < starts.size(); ++i) {
        if (!SameBits(starts[k], std::conj(starts[i])) || !SameBits(values_at[i], starts[i]))
          continue;
        const BreakawayRootValue& w = (*values)[i];
        ScaledComplex d = w.d, n = w.n;
        d.mantissa = std::conj(d.mantissa);
        n.mantissa = std::conj(n.mantissa);
        (*values)[k] = {true, d, n, std::conj(w.l), w.abs_sum};
        break;
      }
    }
  }
  return starts;  // the roots
}

}  // namespace

std::optional<std::vector<Complex>> CertifiedBreakawayRootsFrom(const LoopData& loop,
                                                                std::vector<Complex> starts) {
  return SolveBreakaway(loop, std::move(starts), nullptr);
}

std::optional<BreakawayRoots> CertifiedBreakawayRootValues(const LoopData& loop,
                                                           const Polynomial& b) {
  const int deg = loop.n + loop.m - 1;
  if (loop.delay_s > 0.0 || loop.n <= loop.m || deg < 2 || b.Degree() != deg) return std::nullopt;
  if (deg < kCertifiedMinDegree) return std::nullopt;
  // The local starts first. When the iteration from them fails, the one from the starts of the
  // rule before session 19 (or the Newton-polygon circles): the earlier computation (the same
  // operations, except that the polish now stops before a step across the real axis), so that a
  // loop certified before is certified still. Either way every root returned is certified by its
  // disc (root_locus_aberth.hpp): deg B disjoint discs, one root of B each, so none is missed.
  BreakawayRoots out;
  out.values.resize(static_cast<std::size_t>(deg));
  std::vector<Complex> z = BreakawayStarts(loop, deg, true);
  std::optional<std::vector<Complex>> r;
  if (static_cast<int>(z.size()) == deg) r = SolveBreakaway(loop, std::move(z), &out.values);
  if (!r) {
    z = BreakawayStarts(loop, deg, false);
    if (static_cast<int>(z.size()) != deg) z = StartPoints(b.Ascending());
    r = SolveBreakaway(loop, std::move(z), &out.values);
  }
  if (!r) return std::nullopt;
  out.roots = std::move(*r);
  return out;
}

std::optional<std::vector<Complex>> CertifiedBreakawayRoots(const LoopData& loop,
                                                            const Polynomial& b) {
  std::optional<BreakawayRoots> r = CertifiedBreakawayRootValues(loop, b);
  if (!r) return std::nullopt;
  return std::move(r->roots);
}

}  // namespace locus::detail
