// Polynomial::RootsFromFactors, the closed-form roots of degree 1 and 2 (SmallRoots) that root
// most factors and small polynomials, and the closed-form starting values of a cubic: detail of
// Polynomial::Roots (polynomial_roots.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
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

// |z| as detail::Abs gives it, with the tiny moduli (a residual near a root, whose squares
// underflow) scaled by an exact power of two instead of glibc's hypot; huge ones still by
// std::abs.
double SmallAbs(Complex z) {
  const double n = z.real() * z.real() + z.imag() * z.imag();
  if (n > 1e-300 && n < 1e300) return std::sqrt(n);
  if (!(n < 1e300)) return std::abs(z);
  const double big = 0x1p600;
  const double sr = z.real() * big, si = z.imag() * big;
  return std::sqrt(sr * sr + si * si) * 0x1p-600;
}

// Roots of a polynomial of degree 1 or 2 without a zero root, when they are simple, well
// separated and plainly within range: the closed form, one Newton step, and the same acceptance
// figures as the general path, without its allocations. False leaves the case to the general
// path (near-double roots, wide ratios that trimming would handle, failed acceptance). Complex
// values in real arithmetic (std::complex's division calls __divdc3).
bool SmallRoots(std::span<const double> a, const RootsOptions& o, RootsResult* out) {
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
    // A conjugate pair's moduli are the same (the same squares).
    const double a0 = SmallAbs(z[0]);
    const double a1 = z[1] == std::conj(z[0]) ? a0 : SmallAbs(z[1]);
    const double big = std::max(a0, a1);
    const double small = std::min(a0, a1);
    if (!(SmallAbs(z[0] - z[1]) > o.cluster * big) || !(big <= 1e6 * small)) return false;
  }
  const double eps = std::numeric_limits<double>::epsilon();
  const bool pair = n == 2 && z[0].imag() != 0.0;
  out->roots.clear();
  // v = p(x), d = p'(x) by Horner, in real arithmetic.
  auto eval = [&](double xr, double xi, double* vr, double* vi, double* dr, double* di) {
    double br = a[static_cast<std::size_t>(n)], bi = 0.0, er = 0.0, ei = 0.0;
    for (int k = n - 1; k >= 0; --k) {
      const double ter = er * xr - ei * xi + br;
      ei = er * xi + ei * xr + bi;
      er = ter;
      const double tbr = br * xr - bi * xi + a[static_cast<std::size_t>(k)];
      bi = br * xi + bi * xr;
      br = tbr;
    }
    *vr = br;
    *vi = bi;
    *dr = er;
    *di = ei;
  };
  // A pair: the upper root, then its conjugate (after the loop).
  const int solved = pair ? 1 : n;
  for (int i = 0; i < solved; ++i) {
    double rr = z[i].real(), ri = z[i].imag();
    double vr, vi, dr, di;
    eval(rr, ri, &vr, &vi, &dr, &di);
    const double d2 = dr * dr + di * di;
    if (d2 > 0.0) {
      // v / d
      const double qr = (vr * dr + vi * di) / d2;
      const double qi = (vi * dr - vr * di) / d2;
      const double nr = rr - qr;
      const double ni = pair ? ri - qi : 0.0;
      double wr, wi, er, ei;
      eval(nr, ni, &wr, &wi, &er, &ei);
      if (std::isfinite(qr) && std::isfinite(qi) && SmallAbs({wr, wi}) < SmallAbs({vr, vi})) {
        rr = nr;
        ri = ni;
        vr = wr;
        vi = wi;
        dr = er;
        di = ei;
      }
    }
    const Complex r(rr, ri);
    const double ar = SmallAbs(r);
    double abs_sum = 0.0;
    for (int k = n; k >= 0; --k) abs_sum = abs_sum * ar + std::abs(a[static_cast<std::size_t>(k)]);
    const double be = abs_sum > 0.0 ? SmallAbs({vr, vi}) / abs_sum : 0.0;
    const double fe = eps * abs_sum / (ar * SmallAbs({dr, di}));
    if (!(be <= o.backward_error) || !(fe <= tol::kRootForwardErrorWarn)) return false;
    out->roots.push_back({r, 1, be, false, fe});
    out->worst_forward_error_estimate = std::max(out->worst_forward_error_estimate, fe);
  }
  if (pair) {
    Root conjugate = out->roots.front();
    conjugate.value = std::conj(conjugate.value);
    out->roots.push_back(conjugate);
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
  // The distinct roots so far as arrays (Re, Im, |r|^2) for the vectorised merge test, in one
  // buffer (on the stack for up to 32 roots); `distinct` of them are filled.
  const std::size_t most = static_cast<std::size_t>(std::max(Degree(), 0));
  detail::SmallBuffer<double, 96> parts(3 * most);
  double* const re = parts.data();
  double* const im = re + most;
  double* const abs2 = im + most;
  std::size_t distinct = 0;
  result.roots.reserve(most + 1);  // and the zero root
  RootsResult part;                // one buffer for every factor's roots
  for (const Polynomial& f : *factors_) {
    // A factor of degree 1 or 2 (most of them) by SmallRoots straight into the buffer, after its
    // zero roots (as the general path takes them out); a monomial c s^k needs no root finding.
    // Either gives what f.Roots would (the zero roots are counted, not listed, below).
    part.roots.clear();
    part.zero_roots = 0;
    part.trimmed_leading = 0;
    part.degree = 0;
    part.converged = true;
    part.accurate = true;
    part.worst_forward_error_estimate = 0.0;
    part.message.clear();
    const int low = f.factors_ ? 0 : f.LowestPower();
    const int rest = f.Degree() - low;
    const std::span<const double> upper(f.a_.data() + low, f.a_.size() - low);
    if (!f.factors_ && low < static_cast<int>(f.a_.size()) && rest == 0) {
      part.zero_roots = low;
      part.degree = low;
    } else if (!f.factors_ && rest <= 2 && detail::SmallRoots(upper, per_factor, &part)) {
      part.zero_roots = low;
      part.degree += low;
    } else {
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
      if (MergeCloseCount(re, im, abs2, distinct, rr, ri, ra, kMerge2) > 0) {
        for (std::size_t k = 0; k < distinct; ++k) {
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
        if (distinct == most) return result;  // more roots than the degree: not a valid split
        result.roots.push_back(r);
        re[distinct] = rr;
        im[distinct] = ri;
        abs2[distinct] = ra;
        ++distinct;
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
