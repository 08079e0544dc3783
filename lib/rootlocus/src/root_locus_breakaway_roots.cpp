// The roots of the breakaway polynomial B = N D' - N' D of a delay-free loop, certified from
// its factored form B = N D (D'/D - N'/N) by the Aberth-Ehrlich core (root_locus_aberth.hpp):
// the start points, the evaluation of B'/B and of the |W_i| bound from the factors, and the
// fallback from one start rule to the other.
#include <algorithm>
#include <cmath>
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
  // Kept out of line (GCC otherwise inlines it into each evaluation, and the sweeps took about
  // 8k instructions more a call on row 6).
  auto simple_terms = [&](Complex z, Complex * l, Complex * l1, double* abs_sum, Complex* log_b1)
      __attribute__((noinline)) {
    double lr = 0.0, li = 0.0, sr = 0.0, si = 0.0, qr = 0.0, qi = 0.0, bound = 0.0;
    auto add = [&](const Factored& f, auto plus_minus) {
      for (const Factor& r : f.singles) {
        const auto [cr, ci] = Single(z, r.root);
        lr = plus_minus(lr, cr);
        li = plus_minus(li, ci);
        sr += cr;
        si += ci;
        qr = plus_minus(qr, cr * cr - ci * ci);
        qi = plus_minus(qi, 2.0 * cr * ci);
        bound += std::abs(cr) + std::abs(ci);
      }
      for (const Factor& r : f.pairs) {
        const auto [pr, pi, er, ei, scale] = Pair(z, r.root);
        lr = plus_minus(lr, er);
        li = plus_minus(li, ei);
        sr += er;
        si += ei;
        qr = plus_minus(qr, er * er - ei * ei - 2.0 * pr);
        qi = plus_minus(qi, 2.0 * er * ei - 2.0 * pi);
        bound += scale * (std::abs(pr) + std::abs(pi));
      }
    };
    add(loop.fden, [](double x, double y) { return x + y; });
    add(loop.fnum, [](double x, double y) { return x - y; });
    *l = Complex(lr, li);
    *l1 = Complex(-qr, -qi);
    *abs_sum = bound;
    *log_b1 = Complex(sr, si);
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
  auto evaluate = [&](Complex z) {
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
    ScaledComplex nd = loop.fnum.Value(z[i]);
    const ScaledComplex dv = loop.fden.Value(z[i]);
    nd.mantissa *= dv.mantissa;
    nd.exponent += dv.exponent;
    // |B| bound: |N D| (|L| + error of L) with the product's rounding.
    ScaledComplex num;
    num.mantissa = Modulus(nd.mantissa) * (Modulus(v.l) + 8.0 * (deg + 2) * kEps * v.abs_sum) *
                   (1.0 + 4.0 * (deg + 2) * kEps);
    num.exponent = nd.exponent;
    ScaledComplex prod;
    prod.mantissa = lead;
    for (std::size_t j = 0; j < z.size(); ++j) {
      if (j == i) continue;
      const Complex d = z[i] - z[j];
      if (d == 0.0) return std::numeric_limits<double>::infinity();
      prod.Multiply(d);
    }
    if (prod.mantissa == 0.0) return std::numeric_limits<double>::infinity();
    return Modulus(num.Ratio(prod)) * (1.0 + 8.0 * deg * kEps);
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
