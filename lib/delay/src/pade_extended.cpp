// Certified roots of the Pade polynomials in extended precision (see pade_extended.hpp).
#include "pade_extended.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "locus/core/detail/eigenvalues.hpp"
#include "locus/core/error.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus::detail {

namespace {

#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 Extended;
constexpr int kExtendedDigits = 113;  // binary128 significand bits
#else
typedef long double Extended;
constexpr int kExtendedDigits = std::numeric_limits<long double>::digits;
#endif

constexpr int kLongDoubleSweeps = 200;  // Ehrlich-Aberth converges in 10-30 sweeps here
constexpr int kExtendedSweeps = 60;
constexpr double kConvergedStep = 1e-10;
// The evaluation error bounds below are first-order; this factor covers the second-order terms
// and the double-precision arithmetic the bounds themselves are computed in.
constexpr double kBoundSafety = 1.01;

template <typename R>
struct Cx {
  R re;
  R im;
};

template <typename R>
Cx<R> operator+(Cx<R> a, Cx<R> b) {
  return {a.re + b.re, a.im + b.im};
}
template <typename R>
Cx<R> operator-(Cx<R> a, Cx<R> b) {
  return {a.re - b.re, a.im - b.im};
}
template <typename R>
Cx<R> operator*(Cx<R> a, Cx<R> b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <typename R>
Cx<R> operator/(Cx<R> a, Cx<R> b) {
  const R inv = R(1) / (b.re * b.re + b.im * b.im);
  return {(a.re * b.re + a.im * b.im) * inv, (a.im * b.re - a.re * b.im) * inv};
}

template <typename R>
double Abs(Cx<R> z) {
  return std::hypot(static_cast<double>(z.re), static_cast<double>(z.im));
}

template <typename To, typename From>
Cx<To> Convert(Cx<From> z) {
  return {static_cast<To>(z.re), static_cast<To>(z.im)};
}

double UnitRoundoff(int digits) {
  return std::ldexp(1.0, -digits);
}

// Extended-precision coefficients c_0..c_n of P_{n,m} by the recurrence of the header.
std::vector<Extended> Coefficients(int n, int m) {
  std::vector<Extended> c(static_cast<std::size_t>(n) + 1);
  c[0] = 1;
  for (int k = 0; k < n; ++k) {
    const Extended num = static_cast<Extended>(n - k);
    const Extended den = static_cast<Extended>((n + m - k) * (k + 1));
    c[static_cast<std::size_t>(k) + 1] = c[static_cast<std::size_t>(k)] * num / den;
  }
  return c;
}

// Upper bound on |computed P(z) - exact P(z)| for complex Horner in arithmetic with unit
// roundoff u, on coefficients carrying 2k u_c relative error each. Complex multiplication is
// accurate to sqrt(5) u and addition to u, so term k picks up at most (sqrt5 + 1)(k+1) u.
double EvaluationBound(const std::vector<double>& abs_c, double abs_z, double u, double u_c) {
  double bound = 0.0;
  double power = 1.0;
  for (std::size_t k = 0; k < abs_c.size(); ++k) {
    const double kd = static_cast<double>(k);
    bound += ((std::sqrt(5.0) + 1.0) * (kd + 1.0) * u + 2.0 * kd * u_c) * abs_c[k] * power;
    power *= abs_z;
  }
  return kBoundSafety * bound;
}

template <typename R>
Cx<R> HornerValue(const std::vector<R>& c, Cx<R> z) {
  Cx<R> value{c.back(), R(0)};
  for (std::size_t k = c.size() - 1; k-- > 0;) value = value * z + Cx<R>{c[k], R(0)};
  return value;
}

template <typename R>
void Horner(const std::vector<R>& c, Cx<R> z, Cx<R>* p, Cx<R>* dp) {
  Cx<R> value{c.back(), R(0)};
  Cx<R> deriv{R(0), R(0)};
  for (std::size_t k = c.size() - 1; k-- > 0;) {
    deriv = deriv * z + value;
    value = value * z + Cx<R>{c[k], R(0)};
  }
  *p = value;
  *dp = deriv;
}

// Ehrlich-Aberth sweeps (Gauss-Seidel order) until every residual is at the rounding level of
// the evaluation or the last step was below kConvergedStep relative: z_i -= p / (p' - p S_i), S_i =
// sum_{j != i} 1 / (z_i - z_j). P and P' are evaluated in R; S_i, which only deflates the other
// roots, in long double (its error enters the step multiplied by P, so not the limit of accuracy).
// With real_count >= 0 the roots are laid out symmetrically: real_count real ones first (kept
// real), then pairs (upper, lower) of which only the upper is iterated and the lower set to its
// mirror image. real_count < 0: no symmetry. Returns whether all roots got there within max_sweeps.
template <typename R>
bool AberthSweeps(const std::vector<R>& c, const std::vector<double>& abs_c, double u, double u_c,
                  int max_sweeps, int real_count, std::vector<Cx<R>>* roots, int* sweeps) {
  std::vector<Cx<R>>& z = *roots;
  const std::size_t n = z.size();
  const bool symmetric = real_count >= 0;
  const std::size_t reals = symmetric ? static_cast<std::size_t>(real_count) : n;
  std::vector<Cx<long double>> shadow(n);
  for (std::size_t i = 0; i < n; ++i) shadow[i] = Convert<long double>(z[i]);
  std::vector<char> done(n, 0);
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool all_done = true;
    for (std::size_t i = 0; i < n; ++i) {
      const bool mirror = symmetric && i >= reals && (i - reals) % 2 == 1;
      if (done[i] || mirror) continue;
      Cx<R> p;
      Cx<R> dp;
      Horner(c, z[i], &p, &dp);
      if (Abs(p) <= EvaluationBound(abs_c, Abs(shadow[i]), u, u_c)) {
        done[i] = 1;
        continue;
      }
      all_done = false;
      Cx<long double> sum{0, 0};
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const Cx<long double> w = shadow[i] - shadow[j];
        const long double inv = 1 / (w.re * w.re + w.im * w.im);
        sum.re += w.re * inv;
        sum.im -= w.im * inv;
      }
      const Cx<R> denominator = dp - p * Convert<R>(sum);
      if (denominator.re == R(0) && denominator.im == R(0)) continue;
      const Cx<R> step = p / denominator;
      z[i] = z[i] - step;
      if (symmetric && i < reals) z[i].im = R(0);
      // Near a simple root the iteration converges at least quadratically: after a step below
      // kConvergedStep the error left is of order its square, far below double precision.
      // The inclusion test measures it rigorously afterwards.
      if (Abs(step) <= kConvergedStep * Abs(z[i])) done[i] = 1;
      shadow[i] = Convert<long double>(z[i]);
      if (symmetric && i >= reals) {
        z[i + 1] = {z[i].re, -z[i].im};
        shadow[i + 1] = Convert<long double>(z[i + 1]);
      }
    }
    ++*sweeps;
    if (all_done) return true;
  }
  return false;
}

// Starting values: eigenvalues of the companion matrix of P(rho y), rho = (c_0/c_n)^(1/n) the
// geometric mean of the root moduli, so that the matrix entries are of moderate size. Real
// eigenvalues get a small imaginary offset, alternating in sign, so that a pair of real
// approximations to a complex pair can leave the real axis.
std::vector<Cx<long double>> StartingValues(const std::vector<Extended>& c) {
  const int n = static_cast<int>(c.size()) - 1;
  const long double rho =
      std::exp(std::log(static_cast<long double>(c[0]) / static_cast<long double>(c.back())) /
               static_cast<long double>(n));
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  const Extended lead = c.back() * static_cast<Extended>(std::pow(rho, n));
  Extended rho_k = 1;
  for (int k = 0; k < n; ++k) {
    companion(k, n - 1) = -static_cast<double>(c[static_cast<std::size_t>(k)] * rho_k / lead);
    if (k > 0) companion(k, k - 1) = 1.0;
    rho_k *= static_cast<Extended>(rho);
  }
  std::vector<std::complex<double>> eig;
  (void)detail::Eigenvalues(companion, &eig);  // Newton in extended precision certifies each
  std::vector<Cx<long double>> z(static_cast<std::size_t>(n));
  long double offset_sign = 1;
  for (int k = 0; k < n; ++k) {
    Cx<long double> v{static_cast<long double>(eig[k].real()) * rho,
                      static_cast<long double>(eig[k].imag()) * rho};
    if (v.im == 0 && n > 1) {
      v.im = offset_sign * 1e-2L * std::abs(v.re);
      offset_sign = -offset_sign;
    }
    z[static_cast<std::size_t>(k)] = v;
  }
  return z;
}

// Conjugate-symmetric layout of a set of roots: the real ones first (sorted), then pairs
// (upper, lower) by increasing imaginary part, the lower the exact mirror of the upper.
template <typename R>
struct Symmetric {
  std::vector<Cx<R>> roots;
  int real_count = 0;
};

// Pairs every root below the real axis with the nearest mirror image of an unpaired root above
// it (or the other way round, from the smaller side), replacing both by the mirrored mean; the
// roots left over become real. No threshold: a wrong split is caught later (the symmetric
// iteration does not converge, or the inclusion test fails).
template <typename R>
Symmetric<R> Symmetrized(const std::vector<Cx<R>>& z) {
  std::vector<Cx<R>> real;
  std::vector<Cx<R>> upper;
  std::vector<Cx<R>> lower;  // mirrored into the upper half plane
  for (const auto& r : z) {
    if (r.im > 0) {
      upper.push_back(r);
    } else if (r.im < 0) {
      lower.push_back({r.re, -r.im});
    } else {
      real.push_back(r);
    }
  }
  std::vector<Cx<R>>& many = upper.size() >= lower.size() ? upper : lower;
  const std::vector<Cx<R>>& few = upper.size() >= lower.size() ? lower : upper;
  std::vector<char> used(many.size(), 0);
  std::vector<Cx<R>> pairs;
  for (const auto& f : few) {
    std::size_t best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < many.size(); ++j) {
      const double d = Abs(f - many[j]);
      if (!used[j] && d < best_distance) {
        best_distance = d;
        best = j;
      }
    }
    used[best] = 1;
    pairs.push_back({(f.re + many[best].re) / 2, (f.im + many[best].im) / 2});
  }
  for (std::size_t j = 0; j < many.size(); ++j) {
    if (!used[j]) real.push_back({many[j].re, R(0)});
  }
  std::sort(real.begin(), real.end(), [](const auto& a, const auto& b) { return a.re < b.re; });
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.im < b.im; });
  Symmetric<R> out;
  out.real_count = static_cast<int>(real.size());
  out.roots = real;
  for (const auto& p : pairs) {
    out.roots.push_back(p);
    out.roots.push_back({p.re, -p.im});
  }
  return out;
}

// The inclusion test of the header on a symmetric layout (a lower root's disk is the mirror of
// its upper's). Returns the certified relative error bound; throws NumericalError when no bound
// follows (overlapping disks).
double Certify(const std::vector<Extended>& c, const std::vector<double>& abs_c,
               const Symmetric<Extended>& symmetric, int n, int m) {
  const double u = UnitRoundoff(kExtendedDigits);
  const std::vector<Cx<Extended>>& z = symmetric.roots;
  const std::size_t count = z.size();
  const std::size_t reals = static_cast<std::size_t>(symmetric.real_count);
  std::vector<double> w(count);
  // Distances in long double: their relative error (1e-19) is covered by kBoundSafety.
  std::vector<Cx<long double>> z_long(count);
  for (std::size_t i = 0; i < count; ++i) z_long[i] = Convert<long double>(z[i]);
  std::vector<double> distance(count * count, 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = 0; j < count; ++j) {
      if (i != j) distance[i * count + j] = Abs(z_long[i] - z_long[j]);
    }
  }
  const double abs_lead = static_cast<double>(c.back());
  for (std::size_t i = 0; i < count; ++i) {
    if (i >= reals && (i - reals) % 2 == 1) {
      w[i] = w[i - 1];  // the mirror image
      continue;
    }
    const Cx<Extended> p = HornerValue(c, z[i]);
    double denominator = abs_lead * (1.0 - 2.0 * static_cast<double>(n) * u);
    for (std::size_t j = 0; j < count; ++j) {
      if (j != i) denominator *= distance[i * count + j];
    }
    const double residual = Abs(p) + EvaluationBound(abs_c, Abs(z[i]), u, u);
    w[i] = kBoundSafety * residual / denominator;
  }
  const std::string which = "Pade polynomial P_" + std::to_string(n) + "," + std::to_string(m);
  std::vector<double> e(count);
  double worst = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    double sigma = 0.0;
    for (std::size_t j = 0; j < count; ++j) {
      if (j == i) continue;
      const double gap = distance[i * count + j] - 2.0 * w[i];
      if (!(gap > 0.0)) throw NumericalError(which + ": root inclusion disks overlap");
      sigma += w[j] / gap;
    }
    if (!(sigma < 0.5)) throw NumericalError(which + ": root inclusion test failed");
    const double r = kBoundSafety * w[i] * sigma / (1.0 - sigma);
    e[i] = w[i] + r;
    const double abs_z = Abs(z[i]);
    worst = std::max(worst, e[i] / (abs_z - e[i]));
    if (!(abs_z > e[i])) throw NumericalError(which + ": a root could not be separated from 0");
  }
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = i + 1; j < count; ++j) {
      if (!(distance[i * count + j] > e[i] + e[j])) {
        throw NumericalError(which + ": two computed roots share an inclusion disk");
      }
    }
  }
  return worst;
}

// P(j y) for real coefficients: real part sum_i c_{2i} t^i, imaginary part y sum_i c_{2i+1} t^i
// with t = -y^2, both by Horner in R.
template <typename R>
std::complex<long double> AtImaginaryPoint(const std::vector<R>& c, long double y) {
  const R yr = static_cast<R>(y);
  const R t = -yr * yr;
  R even = 0;
  R odd = 0;
  for (std::size_t k = c.size(); k-- > 0;) {
    if (k % 2 == 0) {
      even = even * t + c[k];
    } else {
      odd = odd * t + c[k];
    }
  }
  return {static_cast<long double>(even), static_cast<long double>(odd * yr)};
}

// The band criterion, evaluated in R.
template <typename R>
class BandCriterion {
 public:
  BandCriterion(const std::vector<Extended>& num, const std::vector<Extended>& den, bool magnitude,
                long double bound_rad)
      : num_(num.begin(), num.end()),
        den_(den.begin(), den.end()),
        magnitude_(magnitude),
        bound_(bound_rad) {}

  // R(j y) = P_{m,n}(-j y) / P_{n,m}(j y) = conj(P_{m,n}(j y)) / P_{n,m}(j y).
  bool Exceeded(long double y) const {
    const std::complex<long double> r =
        std::conj(AtImaginaryPoint(num_, y)) / AtImaginaryPoint(den_, y);
    // Principal argument: below the first crossing |error| <= bound_ <= pi/2, no wrap.
    const long double phase_error = std::arg(r * std::polar(1.0L, y));
    if (std::abs(phase_error) > bound_) return true;
    return magnitude_ && std::abs(std::abs(r) - 1) > bound_;
  }

 private:
  std::vector<R> num_;
  std::vector<R> den_;
  bool magnitude_;
  long double bound_;
};

// Narrows a bracket [lo, hi] (criterion holds at lo, fails at hi) by bisection.
template <typename Criterion>
void Bisect(const Criterion& criterion, long double relative_width, long double* lo,
            long double* hi) {
  while (*hi - *lo > relative_width * *hi) {
    const long double mid = (*lo + *hi) / 2;
    (criterion.Exceeded(mid) ? *hi : *lo) = mid;
  }
}

constexpr long double kBandScanStart = 1e-2L;
constexpr long double kBandScanFactor = 1.05L;
constexpr long double kBandScanLimit = 1e7L;
constexpr long double kBandScanFloor = 1e-250L;
// Relative width of the long double bracket (and the margin added before the extended check).
constexpr long double kRoughBandWidth = 1e-7L;

}  // namespace

double AccurateBandX(int m, int n, double bound_rad) {
  const std::vector<Extended> num = Coefficients(m, n);
  const std::vector<Extended> den = Coefficients(n, m);
  const long double bound = static_cast<long double>(bound_rad);
  // Scan and first bisection in long double (cheap; its rounding error, amplified by the
  // evaluation's conditioning, only moves the bracket), then the bracket is checked and
  // narrowed in extended precision.
  const BandCriterion<long double> rough(num, den, m != n, bound);
  const BandCriterion<Extended> fine(num, den, m != n, bound);
  const std::string which = "Pade [" + std::to_string(m) + "/" + std::to_string(n) + "]";
  long double lo = kBandScanStart;
  while (rough.Exceeded(lo)) {
    lo /= 10;
    if (lo < kBandScanFloor) {
      throw NumericalError(which + ": no accurate band found above omega*T = 1e-250");
    }
  }
  long double hi = lo * kBandScanFactor;
  while (!rough.Exceeded(hi)) {
    lo = hi;
    hi *= kBandScanFactor;
    if (hi > kBandScanLimit) {
      throw NumericalError(which + ": the error stays within the bound up to omega*T = 1e7");
    }
  }
  Bisect(rough, kRoughBandWidth, &lo, &hi);
  lo *= 1 - kRoughBandWidth;
  hi *= 1 + kRoughBandWidth;
  while (fine.Exceeded(lo)) {
    hi = lo;
    lo /= kBandScanFactor;
  }
  while (!fine.Exceeded(hi)) {
    lo = hi;
    hi *= kBandScanFactor;
  }
  Bisect(fine, static_cast<long double>(tol::kPadeBandRelative), &lo, &hi);
  return static_cast<double>((lo + hi) / 2);
}

double ExtendedUnitRoundoff() {
  return UnitRoundoff(kExtendedDigits);
}

std::vector<double> PadeCoefficientsScaled(int n, int m, double t) {
  const std::vector<Extended> c = Coefficients(n, m);
  std::vector<double> out(c.size());
  Extended t_k = 1;
  for (std::size_t k = 0; k < c.size(); ++k) {
    out[k] = static_cast<double>(c[k] * t_k);
    t_k *= static_cast<Extended>(t);
  }
  return out;
}

PadeRoots CertifiedPadeRoots(int n, int m) {
  LOCUS_ASSERT(n >= 1 && m >= 0, "Pade polynomial orders out of range");
  const std::vector<Extended> c = Coefficients(n, m);
  std::vector<double> abs_c(c.size());
  std::vector<long double> c_long(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    abs_c[k] = static_cast<double>(c[k]);  // all positive
    c_long[k] = static_cast<long double>(c[k]);
  }
  const double u_extended = UnitRoundoff(kExtendedDigits);
  const double u_long = UnitRoundoff(std::numeric_limits<long double>::digits);

  PadeRoots out;
  std::vector<Cx<long double>> z_long = StartingValues(c);
  // The long double phase only brings the roots close (it may stall at its own noise level).
  AberthSweeps(c_long, abs_c, u_long, u_long, kLongDoubleSweeps, -1, &z_long, &out.sweeps);
  // Extended phase on the upper half plane only, the lower half mirrored.
  const Symmetric<long double> paired = Symmetrized(z_long);
  Symmetric<Extended> z;
  z.real_count = paired.real_count;
  for (const auto& r : paired.roots) z.roots.push_back(Convert<Extended>(r));
  if (!AberthSweeps(c, abs_c, u_extended, u_extended, kExtendedSweeps, z.real_count, &z.roots,
                    &out.sweeps)) {
    // A wrong real/complex split cannot converge: iterate every root without symmetry, then pair.
    std::vector<Cx<Extended>> all;
    for (const auto& r : z_long) all.push_back(Convert<Extended>(r));
    AberthSweeps(c, abs_c, u_extended, u_extended, kExtendedSweeps, -1, &all, &out.sweeps);
    z = Symmetrized(all);
  }
  out.relative_error_bound = Certify(c, abs_c, z, n, m);
  out.roots.reserve(z.roots.size());
  for (const auto& r : z.roots) {
    out.roots.emplace_back(static_cast<long double>(r.re), static_cast<long double>(r.im));
  }
  return out;
}

}  // namespace locus::detail
