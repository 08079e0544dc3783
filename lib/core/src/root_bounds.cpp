// Pellet bounds of computed roots in long double (locus/core/root_bounds.hpp).
#include "locus/core/root_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace locus {
namespace {

using LComplex = std::complex<long double>;

// Taylor coefficients of p at z, c_k = p^(k)(z)/k! (k = 0..n), by repeated synthetic division
// in long double, and bounds of their rounding errors: the same recurrence run on |a_j| and
// |z| gives d_k = sum_j |a_j| C(j,k) |z|^(j-k), and the error of c_k is at most
// gamma_{4n+4} d_k in long double (each step adds one product and one sum).
void Taylor(const std::vector<double>& ascending, LComplex z, std::vector<LComplex>* c,
            std::vector<long double>* err) {
  const std::size_t n = ascending.size() - 1;
  std::vector<LComplex> b(ascending.begin(), ascending.end());
  std::vector<long double> d(n + 1);
  for (std::size_t j = 0; j <= n; ++j) d[j] = std::abs(static_cast<long double>(ascending[j]));
  const long double az = std::abs(z);
  c->assign(n + 1, LComplex());
  err->assign(n + 1, 0.0L);
  const long double u = std::numeric_limits<long double>::epsilon() / 2;
  const long double gamma = 4.0L * static_cast<long double>(n + 1) * u /
                            (1.0L - 4.0L * static_cast<long double>(n + 1) * u);
  for (std::size_t k = 0; k <= n; ++k) {
    // Horner on b[k..n] at z: b[j] becomes the coefficients of the quotient.
    for (std::size_t j = n; j-- > k;) {
      b[j] += z * b[j + 1];
      d[j] += az * d[j + 1];
    }
    (*c)[k] = b[k];
    (*err)[k] = gamma * d[k] * 2.0L;  // complex products: twice the real bound
  }
}

}  // namespace

double RootErrorBound(const Polynomial& p, Complex z, int multiplicity) {
  const int n = p.Degree();
  if (n < 1 || n > kRootBoundMaxDegree || multiplicity < 1 || multiplicity > n) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<LComplex> c;
  std::vector<long double> e;
  Taylor(p.Ascending(), LComplex(z.real(), z.imag()), &c, &e);
  const auto m = static_cast<std::size_t>(multiplicity);
  const long double lead = std::abs(c[m]) - e[m];
  const double inf = std::numeric_limits<double>::infinity();
  if (!(lead > 0.0L)) return inf;
  std::vector<long double> upper(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) upper[k] = std::abs(c[k]) + e[k];
  // f(rho) / rho^m = lead - sum_{k != m} upper_k rho^(k - m): increasing in rho for the terms
  // k < m, decreasing for k > m. Scan rho upwards from a lower bound of the first crossing.
  long double rho = 0.0L;
  for (std::size_t k = 0; k < m; ++k) {
    if (upper[k] > 0.0L) {
      const long double r = std::pow(upper[k] / lead, 1.0L / static_cast<long double>(m - k));
      rho = std::max(rho, r);
    }
  }
  const long double top = 1e3L * (1.0L + std::abs(LComplex(z.real(), z.imag())));
  if (rho == 0.0L) rho = std::numeric_limits<double>::min();  // c_0 = ... = c_{m-1} = 0: exact
  // Before the first crossing rest(rho) - lead changes slowly; a scan of 3000 steps covers
  // 63 decades, beyond which no bound is certified.
  for (int step = 0; rho <= top && step < 3000; ++step, rho *= 1.05L) {
    long double rest = 0.0L;
    long double power = 1.0L / std::pow(rho, static_cast<long double>(m));  // rho^(k-m), k = 0
    for (std::size_t k = 0; k < upper.size(); ++k) {
      if (k != m) rest += upper[k] * power;
      power *= rho;
    }
    if (lead > rest) return static_cast<double>(rho);
  }
  return inf;
}

RootsVerification VerifyRoots(const Polynomial& p, const RootsResult& roots) {
  RootsVerification out;
  if (p.Degree() > kRootBoundMaxDegree) {
    out.checked = false;
    return out;
  }
  for (const Root& r : roots.roots) {
    double bound = 0.0;
    if (r.value != Complex(0.0, 0.0) || roots.zero_roots == 0) {
      const double rho = RootErrorBound(p, r.value, r.multiplicity);
      const double scale = std::abs(r.value) > 0.0 ? std::abs(r.value) : 1.0;
      bound = std::isnan(rho) ? std::numeric_limits<double>::infinity() : rho / scale;
    }
    out.relative_bounds.push_back(bound);
    out.worst_relative_bound = std::max(out.worst_relative_bound, bound);
  }
  return out;
}

}  // namespace locus
