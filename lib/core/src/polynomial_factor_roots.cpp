// Polynomial::RootsFromFactors, the closed-form roots of degree 1 and 2 (SmallRoots) that root
// most factors and small polynomials, and the closed-form starting values of a cubic: detail of
// Polynomial::Roots (polynomial_roots.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/detail/vector_math.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/core/tolerances.hpp"
#include "polynomial_roots_detail.hpp"

namespace locus {

namespace detail {

// The two roots of a0 + a1 s + a2 s^2 (a0 != 0) in closed form, with the larger root from the
// cancellation-free formula and the smaller from the product of the roots. False when the
// scaled coefficients overflow (the companion solver handles those).
bool QuadraticRoots(double a0, double a1, double a2, Complex z[2]) {
  const double h = 0.5 * a1 / a2;
  const double c = a0 / a2;
  const double disc = h * h - c;
  if (!std::isfinite(h) || !std::isfinite(c) || !std::isfinite(disc) || c == 0.0) return false;
  if (disc >= 0.0) {
    const double q = -(h + std::copysign(std::sqrt(disc), h));
    if (q == 0.0) return false;
    z[0] = Complex(q, 0.0);
    z[1] = Complex(c / q, 0.0);
  } else {
    const double im = std::sqrt(-disc);
    z[0] = Complex(-h, im);
    z[1] = Complex(-h, -im);
  }
  return true;
}

// Starting values for the three roots of the monic cubic q0 + q1 x + q2 x^2 + x^3 in closed
// form: x = y - q2/3 with y^3 + P y + Q = 0; Cardano's formula with the cancellation-free cube
// root when the discriminant (Q/2)^2 + (P/3)^3 is positive (one real root and a pair), the
// trigonometric form otherwise (three real roots). The caller polishes, clusters and accepts
// them exactly as eigenvalues. False (leave it to the companion matrix) when a value is not
// finite or its backward error |q(x)| / sum |q_k| |x|^k exceeds tol::kCubicStartBackward: the
// shift loses the small roots of widely spread cubics, which the eigenvalues keep.
bool CubicRoots(const double q[3], Complex z[3]) {
  const double a = q[2], b = q[1], c = q[0];
  const double shift = a / 3.0;
  const double pp = b - a * shift;
  const double qq = (2.0 * shift * shift - b) * shift + c;
  const double disc = 0.25 * qq * qq + pp * pp * pp / 27.0;
  if (!std::isfinite(pp) || !std::isfinite(qq) || !std::isfinite(disc)) return false;
  if (disc > 0.0) {
    const double w = std::cbrt(-0.5 * qq - std::copysign(std::sqrt(disc), qq));
    const double u = w, v = w != 0.0 ? -pp / (3.0 * w) : 0.0;
    z[0] = Complex(u + v - shift, 0.0);
    z[1] = Complex(-0.5 * (u + v) - shift, 0.5 * std::sqrt(3.0) * (u - v));
    z[2] = std::conj(z[1]);
  } else if (pp < 0.0) {
    const double r = 2.0 * std::sqrt(-pp / 3.0);
    const double arg = std::clamp(3.0 * qq / (pp * r), -1.0, 1.0);
    const double phi = std::acos(arg) / 3.0;
    for (int k = 0; k < 3; ++k) {
      z[k] = Complex(r * std::cos(phi - 2.0 * std::numbers::pi * k / 3.0) - shift, 0.0);
    }
  } else {
    z[0] = z[1] = z[2] = Complex(-shift, 0.0);  // P = Q = 0: a triple root
  }
  for (int k = 0; k < 3; ++k) {
    const Complex x = z[k];
    const Complex v = ((x + a) * x + b) * x + c;
    const double ax = std::abs(x);
    const double size = ((ax + std::abs(a)) * ax + std::abs(b)) * ax + std::abs(c);
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag()) || !(size > 0.0) ||
        !(std::abs(v) <= tol::kCubicStartBackward * size)) {
      return false;
    }
  }
  return true;
}

// Roots of a polynomial of degree 1 or 2 without a zero root, when they are simple, well
// separated and plainly within range: the closed form, one Newton step, and the same acceptance
// figures as the general path, without its allocations. False leaves the case to the general
// path (near-double roots, wide ratios that trimming would handle, failed acceptance).
bool SmallRoots(const std::vector<double>& a, const RootsOptions& o, RootsResult* out) {
  const int n = static_cast<int>(a.size()) - 1;
  if (n < 1 || n > 2 || a[0] == 0.0) return false;
  for (double c : a) {
    if (!(std::abs(c) >= 1e-100 && std::abs(c) <= 1e100)) return false;
  }
  Complex z[2];
  if (n == 1) {
    z[0] = -a[0] / a[1];
  } else {
    if (!QuadraticRoots(a[0], a[1], a[2], z)) return false;
    if (z[1].real() > z[0].real()) std::swap(z[0], z[1]);
    const double big = std::max(detail::Abs(z[0]), detail::Abs(z[1]));
    const double small = std::min(detail::Abs(z[0]), detail::Abs(z[1]));
    if (!(detail::Abs(z[0] - z[1]) > o.cluster * big) || !(big <= 1e6 * small)) return false;
  }
  const double eps = std::numeric_limits<double>::epsilon();
  const bool pair = n == 2 && z[0].imag() != 0.0;
  out->roots.clear();
  for (int i = 0; i < n; ++i) {
    if (pair && i == 1) {
      Root r = out->roots.front();
      r.value = std::conj(r.value);
      out->roots.push_back(r);
      break;
    }
    Complex r = z[i];
    auto eval = [&](Complex x, Complex* d) {
      Complex v = a[static_cast<std::size_t>(n)];
      Complex dv = 0.0;
      for (int k = n - 1; k >= 0; --k) {
        dv = dv * x + v;
        v = v * x + a[static_cast<std::size_t>(k)];
      }
      *d = dv;
      return v;
    };
    Complex d;
    Complex v = eval(r, &d);
    if (d != 0.0) {
      const Complex next = pair ? r - v / d : Complex(r.real() - (v / d).real(), 0.0);
      Complex dn;
      const Complex vn = eval(next, &dn);
      if (detail::Abs(vn) < detail::Abs(v)) {
        r = next;
        v = vn;
        d = dn;
      }
    }
    const double ar = detail::Abs(r);
    double abs_sum = 0.0;
    for (int k = n; k >= 0; --k) abs_sum = abs_sum * ar + std::abs(a[static_cast<std::size_t>(k)]);
    const double be = abs_sum > 0.0 ? detail::Abs(v) / abs_sum : 0.0;
    const double fe = eps * abs_sum / (ar * detail::Abs(d));
    if (!(be <= o.backward_error) || !(fe <= tol::kRootForwardErrorWarn)) return false;
    out->roots.push_back({r, 1, be, false, fe});
    out->worst_forward_error_estimate = std::max(out->worst_forward_error_estimate, fe);
  }
  out->degree = n;
  return true;
}

}  // namespace detail

namespace {

// detail::CountCloseBody, compiled for AVX2 and the baseline (see there).
LOCUS_AVX2_CLONES int MergeCloseCount(const double* re, const double* im, const double* abs2,
                                      std::size_t n, double vr, double vi, double va, double c2) {
  return detail::CountCloseBody(re, im, abs2, n, vr, vi, va, c2);
}

}  // namespace

RootsResult Polynomial::RootsFromFactors(const RootsOptions& options, bool* ok) const {
  RootsResult result;
  *ok = false;
  int degree = 0;
  constexpr double kMerge2 = tol::kFactorRootMerge * tol::kFactorRootMerge;
  RootsOptions per_factor = options;
  per_factor.starting_points.clear();  // they are the whole product's
  // The distinct roots so far as arrays (Re, Im, |r|^2) for the vectorised merge test.
  std::vector<double> re, im, abs2;
  const std::size_t most = static_cast<std::size_t>(std::max(Degree(), 0));
  re.reserve(most);
  im.reserve(most);
  abs2.reserve(most);
  result.roots.reserve(most + 1);  // and the zero root
  RootsResult part;                // one buffer for every factor's roots
  for (const Polynomial& f : *factors_) {
    // A factor of degree 1 or 2 (most of them) by SmallRoots straight into the buffer.
    std::vector<Root> buffer = std::move(part.roots);
    part = RootsResult{};
    part.roots = std::move(buffer);
    if (f.factors_ || f.Degree() > 2 || !detail::SmallRoots(f.a_, per_factor, &part)) {
      part = f.Roots(per_factor);
    }
    if (part.trimmed_leading > 0) return result;
    degree += part.degree;
    result.zero_roots += part.zero_roots;
    result.converged = result.converged && part.converged;
    result.accurate = result.accurate && part.accurate;
    result.worst_forward_error_estimate =
        std::max(result.worst_forward_error_estimate, part.worst_forward_error_estimate);
    if (!part.message.empty() && result.message.find(part.message) == std::string::npos) {
      if (!result.message.empty()) result.message += "; ";
      result.message += part.message;
    }
    for (const Root& r : part.roots) {
      if (r.value == Complex(0.0, 0.0)) continue;  // counted in zero_roots
      // The first earlier root within kFactorRootMerge (relative to the larger modulus).
      Root* same = nullptr;
      const double rr = r.value.real(), ri = r.value.imag(), ra = rr * rr + ri * ri;
      if (MergeCloseCount(re.data(), im.data(), abs2.data(), re.size(), rr, ri, ra, kMerge2) > 0) {
        for (std::size_t k = 0; k < re.size(); ++k) {
          const double dr = re[k] - rr, di = im[k] - ri;
          if (dr * dr + di * di <= kMerge2 * std::max(abs2[k], ra)) {
            same = &result.roots[k];
            break;
          }
        }
      }
      if (same) {
        same->multiplicity += r.multiplicity;
        same->backward_error = std::max(same->backward_error, r.backward_error);
        same->forward_error_estimate =
            std::max(same->forward_error_estimate, r.forward_error_estimate);
        same->clustered = same->clustered || r.clustered;
      } else {
        result.roots.push_back(r);
        re.push_back(rr);
        im.push_back(ri);
        abs2.push_back(ra);
      }
    }
  }
  // The expansion underflowed or lost a term: root the coefficients instead.
  if (degree != Degree() || result.zero_roots != LowestPower()) return result;
  if (result.zero_roots > 0) result.roots.push_back({0.0, result.zero_roots, 0.0, false});
  result.degree = degree;
  std::sort(result.roots.begin(), result.roots.end(), [](const Root& x, const Root& y) {
    if (x.value.real() != y.value.real()) return x.value.real() > y.value.real();
    return x.value.imag() > y.value.imag();
  });
  *ok = true;
  return result;
}

}  // namespace locus
