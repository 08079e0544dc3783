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
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "root_locus_aberth.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

using aberth::AberthProblem;
using aberth::kCertifiedMinDegree;
using aberth::kEps;
using aberth::SolveCertified;
using aberth::StartPoints;

namespace {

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
// |W_i| bound for the expanded polynomial; infinity when two points coincide. For |z_i| > 1 the
// evaluation is p(z_i) / z_i^n and the product prod_{j != i} (z_i - z_j) / z_i, so that
// W_i = (p(z_i) / z_i^n) z_i / (lead prod_{j != i} ((z_i - z_j) / z_i)).
double WeierstrassBound(const std::vector<double>& a, const std::vector<Complex>& z, std::size_t i,
                        const Horner& h) {
  const int n = static_cast<int>(a.size()) - 1;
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

double WeierstrassBound(const std::vector<double>& a, const std::vector<Complex>& z,
                        std::size_t i) {
  return WeierstrassBound(a, z, i, Evaluate(a, z[i]));
}

}  // namespace

namespace aberth {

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

}  // namespace aberth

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
    struct Value {
      bool ok = false;
      Complex ratio;
      bool converged = false;
      double backward = 0.0;
      Horner h;
    };
    auto evaluate = [&](Complex z) {
      Value v;
      v.h = Evaluate(a, z);
      v.backward = v.h.abs_sum > 0.0 ? Modulus(v.h.value) / v.h.abs_sum : 0.0;
      v.ok = v.h.derivative != 0.0;
      if (v.ok) {
        v.ratio = v.h.value / v.h.derivative;  // p/p' (the z^n scalings cancel)
        v.converged = Modulus(v.h.value) <= 4.0 * n * kEps * v.h.abs_sum;
      }
      return v;
    };
    auto weierstrass = [&](const std::vector<Complex>& z, std::size_t i, const Value& v) {
      return WeierstrassBound(a, z, i, v.h);
    };
    const AberthProblem prob{n, evaluate, weierstrass};
    std::vector<Complex> z = StartPoints(a);
    const auto solved = SolveCertified(prob, &z);
    if (!solved) return std::nullopt;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double be = solved->at[i].backward;  // BackwardError(a, z[i])
      if (!(be <= tol::kRootBackwardError)) return std::nullopt;
      Root r;
      r.value = z[i];
      r.backward_error = be;
      r.forward_error_estimate = solved->radius[i] / std::max(Modulus(z[i]), 1e-300);
      result.roots.push_back(r);
    }
  }
  SortRoots(&result);
  return result;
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
