// Certified polynomial roots for the root-locus unit: Aberth-Ehrlich iteration with inclusion
// discs, and the disc test the tracer's checkpoints use. The theorem both rest on:
//
//   Let z_1..z_n be pairwise distinct and W_i = p(z_i) / (lead(p) prod_{j != i} (z_i - z_j))
//   (the Weierstrass corrections). By Lagrange interpolation at the z_i,
//     p(z) / lead(p) = prod_j (z - z_j) + sum_i W_i prod_{j != i} (z - z_j) = det(z I - A),
//   A = diag(z_i) - W 1^T (matrix determinant lemma), so the roots of p are the eigenvalues of A.
//   Row i of A has centre z_i - W_i and off-diagonal sum (n - 1) |W_i|: by Gerschgorin's theorem
//   every root lies in a disc |z - z_i + W_i| <= (n - 1) |W_i|, contained in |z - z_i| <= n |W_i|,
//   and a connected component of k discs holds exactly k roots. Pairwise disjoint discs
//   |z - z_i| <= n |W_i| therefore hold one root each (Braess and Hadeler 1973, Carstensen 1991).
//
// Rounding: |W_i| is bounded from above with the error bound of the evaluation of p(z_i) (Horner:
// gamma_2n sum |a_k| |z|^k; factored form: (n + 2) eps (|D| + |K N|) per term) and of the product,
// so the discs are rigorous for the polynomial as stored (coefficients, or factors).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kAberthSweeps = 60;
// Below this degree the companion eigenvalues of Polynomial::Roots are cheap and stay the method
// (its results are the ones the unit's closed-form tests were written against); from it on the
// O(n^3) eigenvalues dominate the locus and the O(n^2)-per-sweep certified iteration is used.
constexpr int kCertifiedMinDegree = 12;

// p(z), p'(z) and sum |a_k| |z|^k, all divided by z^n when |z| > 1 (no overflow at high degree).
struct Horner {
  Complex value;
  Complex derivative;
  double abs_sum = 0.0;
};

Horner Evaluate(const std::vector<double>& a, Complex z) {
  const int n = static_cast<int>(a.size()) - 1;
  Horner h;
  const double r = Modulus(z);
  if (r <= 1.0) {
    Complex v = a.back(), d = 0.0;
    double s = std::abs(a.back());
    for (int k = n - 1; k >= 0; --k) {
      d = d * z + v;
      v = v * z + a[static_cast<std::size_t>(k)];
      s = s * r + std::abs(a[static_cast<std::size_t>(k)]);
    }
    h.value = v;
    h.derivative = d;
    h.abs_sum = s;
    return h;
  }
  // q(t) = sum_j a_{n-j} t^j = p(z) / z^n, t = 1/z; p'(z) / z^n = (n q(t) - t q'(t)) t.
  const Complex t = 1.0 / z;
  const double rt = 1.0 / r;
  Complex q = a.front(), dq = 0.0;
  double s = std::abs(a.front());
  for (int k = 1; k <= n; ++k) {
    dq = dq * t + q;
    q = q * t + a[static_cast<std::size_t>(k)];
    s = s * rt + std::abs(a[static_cast<std::size_t>(k)]);
  }
  h.value = q;
  h.derivative = (static_cast<double>(n) * q - t * dq) * t;
  h.abs_sum = s;
  return h;
}

// Initial points on circles whose radii come from the upper convex hull of (k, log|a_k|)
// (Bini's Newton-polygon start), rotated off the real axis.
std::vector<Complex> StartPoints(const std::vector<double>& a) {
  const int n = static_cast<int>(a.size()) - 1;
  std::vector<int> hull;
  for (int k = 0; k <= n; ++k) {
    if (a[static_cast<std::size_t>(k)] == 0.0) continue;
    const double y = std::log(std::abs(a[static_cast<std::size_t>(k)]));
    while (hull.size() >= 2) {
      const int i = hull[hull.size() - 2], j = hull.back();
      const double yi = std::log(std::abs(a[static_cast<std::size_t>(i)]));
      const double yj = std::log(std::abs(a[static_cast<std::size_t>(j)]));
      // j is below the segment from i to k: drop it.
      if ((yj - yi) * (k - i) <= (y - yi) * (j - i)) {
        hull.pop_back();
      } else {
        break;
      }
    }
    hull.push_back(k);
  }
  std::vector<Complex> z;
  const double sigma = 0.7;
  for (std::size_t h = 0; h + 1 < hull.size(); ++h) {
    const int i = hull[h], j = hull[h + 1];
    const int len = j - i;
    const double u = std::pow(
        std::abs(a[static_cast<std::size_t>(i)] / a[static_cast<std::size_t>(j)]), 1.0 / len);
    for (int l = 0; l < len; ++l) {
      const double angle = 2.0 * std::numbers::pi * l / len +
                           2.0 * std::numbers::pi * static_cast<double>(h) / n + sigma;
      z.push_back(std::polar(u, angle));
    }
  }
  return z;
}

// |W_i| bound for the expanded polynomial; infinity when two points coincide. For |z_i| > 1 the
// evaluation is p(z_i) / z_i^n and the product prod_{j != i} (z_i - z_j) / z_i, so that
// W_i = (p(z_i) / z_i^n) z_i / (lead prod_{j != i} ((z_i - z_j) / z_i)).
double WeierstrassBound(const std::vector<double>& a, const std::vector<Complex>& z,
                        std::size_t i) {
  const int n = static_cast<int>(a.size()) - 1;
  const Horner h = Evaluate(a, z[i]);
  const double r = Modulus(z[i]);
  const bool scaled = r > 1.0;
  const Complex inv = scaled ? 1.0 / z[i] : Complex(1.0);
  ScaledComplex prod;
  prod.mantissa = a.back();
  for (std::size_t j = 0; j < z.size(); ++j) {
    if (j == i) continue;
    const Complex d = z[i] - z[j];
    if (d == 0.0) return std::numeric_limits<double>::infinity();
    prod.Multiply(scaled ? d * inv : d);
  }
  if (prod.mantissa == 0.0) return std::numeric_limits<double>::infinity();
  const double gamma = 2.0 * n * kEps / (1.0 - 2.0 * n * kEps);
  ScaledComplex num;
  num.mantissa = (Modulus(h.value) + gamma * h.abs_sum) * (scaled ? r : 1.0);
  // Rounding of the product (n - 1 factors, each a subtraction, a multiplication and with the
  // scaling a division): at most 8 n eps relative.
  return Modulus(num.Ratio(prod)) * (1.0 + 8.0 * n * kEps);
}

double BackwardError(const std::vector<double>& a, Complex z) {
  const Horner h = Evaluate(a, z);
  return h.abs_sum > 0.0 ? Modulus(h.value) / h.abs_sum : 0.0;
}

}  // namespace

bool DiscsDisjoint(const std::vector<Complex>& centre, const std::vector<double>& radius) {
  for (std::size_t i = 0; i < centre.size(); ++i) {
    if (!(radius[i] < std::numeric_limits<double>::infinity())) return false;
    for (std::size_t j = i + 1; j < centre.size(); ++j) {
      const Complex d = centre[i] - centre[j];
      const double apart = (radius[i] + radius[j]) * (1.0 + 4.0 * kEps);
      // |d| >= max(|Re d|, |Im d|) as Modulus rounds it too (sqrt(fl(x^2) + y^2) >= |x|): the
      // test passes without the square root when a component alone exceeds the sum.
      if (std::max(std::abs(d.real()), std::abs(d.imag())) > apart) continue;
      if (!(Modulus(d) > apart)) return false;
    }
  }
  return true;
}

std::optional<std::vector<double>> InclusionRadii(const Polynomial& p,
                                                  const std::vector<Complex>& z) {
  const int n = p.Degree();
  if (n < 1 || static_cast<int>(z.size()) != n) return std::nullopt;
  std::vector<double> radius(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    radius[i] = n * WeierstrassBound(p.Ascending(), z, i);
    if (!std::isfinite(radius[i])) return std::nullopt;
  }
  if (!DiscsDisjoint(z, radius)) return std::nullopt;
  return radius;
}

namespace {

// One root-finding problem for the Aberth-Ehrlich core: f/f' at z (converged: at the rounding
// level of f), the bound of |W_i| at the points z, and f/f' on the real axis for the polish.
struct AberthProblem {
  int degree = 0;
  std::function<bool(Complex z, Complex* ratio, bool* converged)> newton;
  std::function<double(const std::vector<Complex>& z, std::size_t i)> weierstrass;
  std::function<double(double x)> backward;  // scale-free size of f(x), for the real polish
  std::function<double(Complex z)> backward_complex;
};

// Aberth-Ehrlich sweeps (Gauss-Seidel order) from `z`, then the inclusion discs, the real and
// conjugate structure decided by the discs, and the discs checked again at the values returned.
// Returns the disc radii (z updated) or nothing.
std::optional<std::vector<double>> SolveCertified(const AberthProblem& p,
                                                  std::vector<Complex>* zp) {
  std::vector<Complex>& z = *zp;
  const int n = p.degree;
  if (static_cast<int>(z.size()) != n || n < 2) return std::nullopt;
  std::vector<char> done(z.size(), 0);
  int left = n;
  for (int sweep = 0; sweep < kAberthSweeps && left > 0; ++sweep) {
    for (std::size_t i = 0; i < z.size(); ++i) {
      if (done[i]) continue;
      Complex ratio;
      bool converged = false;
      if (!p.newton(z[i], &ratio, &converged)) return std::nullopt;
      double sr = 0.0, si = 0.0;  // sum_{j != i} 1 / (z_i - z_j), in real arithmetic
      for (std::size_t j = 0; j < z.size(); ++j) {
        if (j == i) continue;
        const double dr = z[i].real() - z[j].real(), di = z[i].imag() - z[j].imag();
        const double inv = 1.0 / (dr * dr + di * di);
        sr += dr * inv;
        si -= di * inv;
      }
      const Complex step = ratio / (1.0 - ratio * Complex(sr, si));
      if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) return std::nullopt;
      z[i] -= step;
      if (converged || Modulus(step) <= 2.0 * kEps * Modulus(z[i])) {
        done[i] = 1;
        --left;
      }
    }
  }
  if (left > 0) return std::nullopt;
  std::vector<double> radius(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) radius[i] = n * p.weierstrass(z, i);
  if (!DiscsDisjoint(z, radius)) return std::nullopt;
  // Real coefficients: the conjugate of the root in disc i lies in the mirrored disc. A disc
  // that meets the real axis and whose mirror image meets no other disc holds a real root; a
  // disc whose mirror image meets exactly one other disc (and not itself) holds one of a
  // conjugate pair with that disc. Anything else is left to Polynomial::Roots.
  std::vector<int> partner(z.size(), -2);
  for (std::size_t i = 0; i < z.size(); ++i) {
    const Complex m = std::conj(z[i]);
    int hits = 0, other = -1;
    for (std::size_t j = 0; j < z.size(); ++j) {
      if (j == i) continue;
      if (Modulus(m - z[j]) <= (radius[i] + radius[j]) * (1.0 + 4.0 * kEps)) {
        ++hits;
        other = static_cast<int>(j);
      }
    }
    const bool meets_axis = std::abs(z[i].imag()) <= radius[i] * (1.0 + 4.0 * kEps);
    if (hits == 0 && meets_axis) {
      partner[i] = -1;
    } else if (hits == 1 && !meets_axis) {
      partner[i] = other;
    } else {
      return std::nullopt;
    }
  }
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (partner[i] >= 0 && partner[static_cast<std::size_t>(partner[i])] != static_cast<int>(i))
      return std::nullopt;
  }
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (partner[i] == -1) {
      // Newton in real arithmetic while the residual decreases.
      double x = z[i].real();
      double err = p.backward(x);
      for (int it = 0; it < 3 && err > 0.0; ++it) {
        Complex ratio;
        bool converged = false;
        if (!p.newton(x, &ratio, &converged)) break;
        const double next = x - ratio.real();
        const double next_err = p.backward(next);
        if (!(next_err < err)) break;
        x = next;
        err = next_err;
      }
      z[i] = x;
    } else if (z[i].imag() > 0.0) {
      // Newton while the residual decreases, then the partner is the exact conjugate.
      Complex w = z[i];
      double err = p.backward_complex(w);
      for (int it = 0; it < 3 && err > 0.0; ++it) {
        Complex ratio;
        bool converged = false;
        if (!p.newton(w, &ratio, &converged)) break;
        const Complex next = w - ratio;
        const double next_err = p.backward_complex(next);
        if (!(next_err < err)) break;
        w = next;
        err = next_err;
      }
      z[i] = w;
      z[static_cast<std::size_t>(partner[i])] = std::conj(w);
    }
  }
  for (std::size_t i = 0; i < z.size(); ++i) radius[i] = n * p.weierstrass(z, i);
  if (!DiscsDisjoint(z, radius)) return std::nullopt;
  return radius;
}

void SortRoots(RootsResult* r) {
  for (const Root& x : r->roots)
    r->worst_forward_error_estimate =
        std::max(r->worst_forward_error_estimate, x.forward_error_estimate);
  std::sort(r->roots.begin(), r->roots.end(), [](const Root& x, const Root& y) {
    if (x.value.real() != y.value.real()) return x.value.real() > y.value.real();
    return x.value.imag() > y.value.imag();
  });
}

}  // namespace

std::optional<RootsResult> CertifiedRoots(const Polynomial& poly) {
  if (poly.Degree() < 1) return std::nullopt;
  RootsResult result;
  result.zero_roots = poly.LowestPower();
  const std::vector<double>& all = poly.Ascending();
  const std::vector<double> a(all.begin() + result.zero_roots, all.end());
  const int n = static_cast<int>(a.size()) - 1;
  result.degree = n + result.zero_roots;
  if (result.zero_roots > 0) result.roots.push_back({0.0, result.zero_roots, 0.0, false});
  if (n == 1) {
    result.roots.push_back({-a[0] / a[1], 1, 0.0, false});
  } else if (n >= 2) {
    AberthProblem prob;
    prob.degree = n;
    prob.newton = [&](Complex z, Complex* ratio, bool* converged) {
      const Horner h = Evaluate(a, z);
      if (h.derivative == 0.0) return false;
      *ratio = h.value / h.derivative;  // p/p' (the z^n scalings cancel)
      *converged = Modulus(h.value) <= 4.0 * n * kEps * h.abs_sum;
      return true;
    };
    prob.weierstrass = [&](const std::vector<Complex>& z, std::size_t i) {
      return WeierstrassBound(a, z, i);
    };
    prob.backward = [&](double x) { return BackwardError(a, x); };
    prob.backward_complex = [&](Complex x) { return BackwardError(a, x); };
    std::vector<Complex> z = StartPoints(a);
    const std::optional<std::vector<double>> radius = SolveCertified(prob, &z);
    if (!radius) return std::nullopt;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double be = BackwardError(a, z[i]);
      if (!(be <= tol::kRootBackwardError)) return std::nullopt;
      Root r;
      r.value = z[i];
      r.backward_error = be;
      r.forward_error_estimate = (*radius)[i] / std::max(Modulus(z[i]), 1e-300);
      result.roots.push_back(r);
    }
  }
  SortRoots(&result);
  return result;
}

// Starting values for the roots of B = N D' - N' D (degree n + m - 1): they lie among the poles
// and zeros (a root of L = D'/D - N'/N is where the pulls of the poles and zeros balance; a
// pole or zero of multiplicity mu is a root of B of multiplicity mu - 1), so mu starts next to
// each pole and zero of multiplicity mu, a tenth of the way toward the nearest other pole or
// zero (on a small circle when mu > 1), less the one farthest from the constellation's centre
// (n + m starts for n + m - 1 roots). On the order-30 benchmark loop the iteration takes about
// half the sweeps it needs from the Newton-polygon circles (StartPoints). Empty when that does
// not give deg distinct points (StartPoints then).
std::vector<Complex> BreakawayStarts(const LoopData& loop, int deg) {
  std::vector<Complex> sites;
  for (const Factored* f : {&loop.fden, &loop.fnum})
    for (const Factor& r : f->factors) sites.push_back(r.root);
  std::vector<Complex> z;
  Complex centre = 0.0;
  for (Complex s : sites) centre += s;
  if (sites.empty()) return z;
  centre /= static_cast<double>(sites.size());
  for (const Factored* f : {&loop.fden, &loop.fnum}) {
    for (const Factor& r : f->factors) {
      double nearest = std::numeric_limits<double>::infinity();
      Complex toward = r.root + 1.0;
      for (Complex s : sites) {
        const double d = Modulus(s - r.root);  // not hypot: only the nearest is taken
        if (d > 0.0 && d < nearest) {
          nearest = d;
          toward = s;
        }
      }
      const Complex off = 0.1 * (toward - r.root) * Complex(1.0, 0.05);
      for (int k = 0; k < r.multiplicity; ++k)
        z.push_back(r.root + off * std::polar(1.0, 2.0 * std::numbers::pi * k / r.multiplicity));
    }
  }
  while (static_cast<int>(z.size()) > deg) {
    auto far = std::max_element(z.begin(), z.end(), [&](Complex x, Complex y) {
      return Modulus(x - centre) < Modulus(y - centre);  // not hypot: only the farthest counts
    });
    z.erase(far);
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

std::optional<std::vector<Complex>> CertifiedBreakawayRoots(const LoopData& loop,
                                                            const Polynomial& b) {
  // B = N D' - N' D = N D L with L = D'/D - N'/N = sum m/(s - p) - sum m/(s - z), evaluated from
  // the factors (full relative accuracy where the expanded B has lost digits); lead(B) =
  // (n - m) lead(N) lead(D), degree n + m - 1.
  const int q = loop.n - loop.m;
  const int deg = loop.n + loop.m - 1;
  if (loop.delay_s > 0.0 || q < 1 || deg < 2 || b.Degree() != deg) return std::nullopt;
  if (deg < kCertifiedMinDegree) return std::nullopt;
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
  auto simple_terms = [&](Complex z, Complex* l, Complex* l1, double* abs_sum, Complex* log_b1) {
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
  AberthProblem prob;
  prob.degree = deg;
  prob.newton = [&](Complex z, Complex* ratio, bool* converged) {
    Complex l, l1, nd1;
    double abs_sum = 0.0;
    terms(z, &l, &l1, &abs_sum, &nd1);
    if (!std::isfinite(abs_sum) || l == 0.0) return false;
    const Complex inv = nd1 + l1 / l;  // B'/B
    if (inv == 0.0) return false;
    *ratio = 1.0 / inv;
    *converged = Modulus(l) <= 8.0 * (deg + 2) * kEps * abs_sum;
    return std::isfinite(ratio->real()) && std::isfinite(ratio->imag());
  };
  prob.weierstrass = [&](const std::vector<Complex>& z, std::size_t i) {
    Complex l, l1, nd1;
    double abs_sum = 0.0;
    terms(z[i], &l, &l1, &abs_sum, &nd1);
    if (!std::isfinite(abs_sum)) return std::numeric_limits<double>::infinity();
    ScaledComplex nd = loop.fnum.Value(z[i]);
    const ScaledComplex dv = loop.fden.Value(z[i]);
    nd.mantissa *= dv.mantissa;
    nd.exponent += dv.exponent;
    // |B| bound: |N D| (|L| + error of L) with the product's rounding.
    ScaledComplex num;
    num.mantissa = Modulus(nd.mantissa) * (Modulus(l) + 8.0 * (deg + 2) * kEps * abs_sum) *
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
  prob.backward_complex = [&](Complex x) {
    Complex l, l1, nd1;
    double abs_sum = 0.0;
    terms(x, &l, &l1, &abs_sum, &nd1);
    return abs_sum > 0.0 && std::isfinite(abs_sum) ? Modulus(l) / abs_sum : 0.0;
  };
  prob.backward = [&](double x) { return prob.backward_complex(x); };
  std::vector<Complex> z = BreakawayStarts(loop, deg);
  if (static_cast<int>(z.size()) != deg) z = StartPoints(b.Ascending());
  if (!SolveCertified(prob, &z)) return std::nullopt;
  return z;
}

RootsResult LocusRoots(const Polynomial& p) {
  // A polynomial that carries its factors is rooted factor by factor by Polynomial::Roots
  // (closed forms for degrees 1 and 2): cheaper and more accurate than any expanded method.
  if (p.Degree() >= kCertifiedMinDegree && p.FactorCount() == 0) {
    if (std::optional<RootsResult> r = CertifiedRoots(p)) return *std::move(r);
  }
  RootsOptions o;
  o.leading_trim = 0.0;
  return p.Roots(o);
}

}  // namespace locus::detail
