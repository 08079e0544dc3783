// Polynomial::Roots: starting approximations (Aberth-Ehrlich, or balanced companion eigenvalues),
// Newton polishing, backward-error acceptance, and multiple-root detection by cluster analysis.
//
// Method.
//  0. A product that carries its factors is rooted factor by factor (RootsFromFactors), and a
//     polynomial of degree 1 or 2 with simple, well-separated roots in closed form (SmallRoots;
//     both in polynomial_factor_roots.cpp).
//  1. Exact zero roots (trailing zero coefficients) are taken out; negligible leading
//     coefficients are trimmed (Polynomial::Trimmed) and counted.
//  2. The rest, of degree n, is scaled s = alpha x with alpha = |a0/an|^(1/n) (a power of two
//     near it, so the scaling is exact) and made monic. For n >= tol::kAberthMinDegree the
//     Aberth-Ehrlich iteration gives the starting values (polynomial_aberth.hpp), from
//     RootsOptions::starting_points when there is one per root (then already for n >= 3, after
//     the closed form of a cubic), else
//     from circles of the Newton polygon's radii; otherwise, or
//     when it does not settle, the companion matrix is balanced (Parlett-Reinsch, radix 2) and
//     its eigenvalues come from Eigen's real Schur solver. A degree-2 rest uses the closed form,
//     a degree-3 rest Cardano's or the trigonometric form when their backward errors are small
//     (detail::CubicRoots; a triple root costs Eigen's QR dozens of sweeps).
//     Steps 3 to 5 treat both kinds of starting values alike ("eigenvalues" below).
//  3. Each eigenvalue is polished by Newton's method on p itself (scaled evaluation, a step is
//     kept only while |p| decreases).
//  4. Eigenvalues within RootsOptions::cluster of each other (relative) form clusters. A cluster
//     of m values is an m-fold root when its centre, refined as a simple root of p^(m-1), makes
//     p, p', ..., p^(m-2) vanish within multiple_root_factor times their rounding-error bounds
//     (n eps sum |a^(j)_k| |c|^k). Otherwise its members are separate roots, polished one by one
//     and marked `clustered`.
//  5. Each root is accepted when its backward error |q(r)| / sum |q_k| |r|^k (q = p^(m-1)) is at
//     most RootsOptions::backward_error; otherwise RootsResult::converged is false and
//     RootsResult::message says which root failed.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>

#include "locus/core/detail/eigenvalues.hpp"
#include "locus/core/detail/vector_math.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/core/tolerances.hpp"
#include "polynomial_aberth.hpp"
#include "polynomial_roots_detail.hpp"

namespace locus {

namespace {

// The Newton ratio p(s)/p'(s) and the backward error |p(s)| / sum |a_k| |s|^k in one scaled
// Horner pass (in 1/s for |s| > 1: no overflow at high degree).
detail::Newton Horner(const Polynomial& p, Complex s) {
  const std::vector<double>& a = p.Ascending();
  return detail::NewtonRatio(std::span<const double>(a.data(), a.size() - 1), a.back(), s);
}

double BackwardError(const Polynomial& p, Complex s) {
  return p.Degree() <= 0 ? 0.0 : Horner(p, s).backward;
}

// Newton's method from each job's s for many starting values at once (the Horner passes of a
// round are shared: detail::NewtonRatios). A step is kept only while the backward error
// decreases, and taken only while it exceeds eps |s| (a smaller one moves s by rounding at most)
// and the backward error exceeds tol::kPolishBackwardFloor (below it, the computed value is
// itself rounding). Each job's `here` ends as the Newton data at the value returned (its
// backward error, condition).
struct PolishJob {
  Complex s;
  bool real = false;
  bool clustered = false;  // from a cluster of close eigenvalues
  bool known = false;      // `here` already holds the Newton data at s (not evaluated again)
  detail::Newton here;
};

void PolishAll(const Polynomial& p, int iterations, std::vector<PolishJob>* jobs) {
  std::vector<PolishJob>& js = *jobs;
  if (p.Degree() <= 0) {
    for (PolishJob& j : js) j.here = detail::Newton{};
    return;
  }
  const std::vector<double>& a = p.Ascending();
  const std::span<const double> q(a.data(), a.size() - 1);
  const std::size_t m = js.size();
  detail::SmallBuffer<Complex, 32> points(m);
  detail::SmallBuffer<detail::Newton, 32> values(m);
  detail::SmallBuffer<std::size_t, 64> indices(2 * m);  // the pending ones, then the active ones
  std::size_t* pending = indices.data();
  std::size_t* active = pending + m;
  std::size_t pending_count = 0;
  for (std::size_t k = 0; k < m; ++k) {
    if (js[k].known) continue;
    points[pending_count] = js[k].s;
    pending[pending_count++] = k;
  }
  detail::NewtonRatios(q, a.back(), std::span<const Complex>(points.data(), pending_count),
                       values.data());
  for (std::size_t t = 0; t < pending_count; ++t) js[pending[t]].here = values[t];
  std::size_t active_count = m;
  std::iota(active, active + m, 0);
  for (int it = 0; it < iterations && active_count > 0; ++it) {
    pending_count = 0;
    for (std::size_t i = 0; i < active_count; ++i) {
      const std::size_t k = active[i];
      const PolishJob& j = js[k];
      if (!(j.here.backward > tol::kPolishBackwardFloor && j.here.ok)) continue;
      const Complex step = j.real ? Complex(j.here.ratio.real(), 0.0) : j.here.ratio;
      if (std::norm(step) <= tol::kEps * tol::kEps * std::norm(j.s)) continue;
      const Complex next = j.s - step;
      if (!std::isfinite(next.real()) || !std::isfinite(next.imag())) continue;
      points[pending_count] = next;
      pending[pending_count++] = k;
    }
    detail::NewtonRatios(q, a.back(), std::span<const Complex>(points.data(), pending_count),
                         values.data());
    active_count = 0;
    for (std::size_t t = 0; t < pending_count; ++t) {
      PolishJob& j = js[pending[t]];
      const detail::Newton& there = values[t];
      if (!(there.backward < j.here.backward)) {
        if (there.backward == j.here.backward) j.s = points[t];
        continue;
      }
      j.s = points[t];
      j.here = there;
      active[active_count++] = pending[t];
    }
  }
}

// PolishAll for one starting value; *backward gets the backward error at the value returned.
Complex Polish(const Polynomial& p, Complex s, int iterations, bool real, double* backward) {
  std::vector<PolishJob> job = {{s, real, false, false, {}}};
  PolishAll(p, iterations, &job);
  *backward = job.front().here.backward;
  return job.front().s;
}

// Parlett-Reinsch balancing of a square matrix in place, radix 2 (exact scalings).
void Balance(Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(a(j, i));
        r += std::abs(a(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double g = r / 2.0, f = 1.0;
      const double s = c + r;
      while (c < g) {
        f *= 2.0;
        c *= 4.0;
      }
      g = r * 2.0;
      while (c > g) {
        f /= 2.0;
        c /= 4.0;
      }
      if ((c + r) / f < 0.95 * s) {
        converged = false;
        a.row(i) /= f;
        a.col(i) *= f;
      }
    }
  }
}

// starts: approximations of p's roots (used when there are Degree() of them).
std::vector<Complex> CompanionEigenvalues(const Polynomial& p, std::vector<Complex> starts,
                                          double* alpha_out, std::vector<detail::Newton>* at_z) {
  at_z->clear();
  const int n = p.Degree();
  const auto& a = p.Ascending();
  // Scale s = alpha x, alpha a power of two near |a0/an|^(1/n).
  const double ratio = std::abs(a.front() / a.back());
  int exponent = 0;
  std::frexp(std::pow(ratio, 1.0 / n), &exponent);
  const double alpha = std::ldexp(1.0, exponent - 1);
  *alpha_out = alpha;
  // Monic scaled coefficients q_k = a_k alpha^k / (a_n alpha^n).
  detail::SmallBuffer<double, 32> q(static_cast<std::size_t>(n));
  // 2^((exponent - 1) (k - n)) for k = n - 1 down to 0 by exact multiplications with
  // 2^-(exponent - 1) (the values ldexp(1, (exponent - 1) (k - n)) would give, one call each,
  // while the power stays within the double range, subnormal ones included; when it overflows
  // or underflows, ldexp itself).
  const double step = std::ldexp(1.0, 1 - exponent);
  double power = 1.0;
  for (int k = n - 1; k >= 0; --k) {
    const double next = power * step;
    power = next != 0.0 && std::isfinite(next) && std::abs(next) >= 0x1p-1022 &&
                    std::abs(power) >= 0x1p-1022
                ? next
                : std::ldexp(1.0, (exponent - 1) * (k - n));
    q[static_cast<std::size_t>(k)] = a[static_cast<std::size_t>(k)] / a.back() * power;
  }
  std::vector<Complex> z;
  // A cubic in closed form first (a few hundred instructions, less than one Aberth sweep from any
  // starts). Given starting points serve from degree 3 (below, the closed form): near their roots
  // already, the iteration needs a few sweeps where the companion matrix's QR costs far more.
  if (Complex c[3]; n == 3 && detail::CubicRoots(q.data(), c)) {
    z = {alpha * c[0], alpha * c[1], alpha * c[2]};
    return z;
  }
  if (n >= 3 && static_cast<int>(starts.size()) == n) {
    std::vector<Complex>& x = starts;
    for (Complex& v : x) v /= alpha;
    if (detail::AberthRoots(q.Span(), x, &z, at_z)) {
      for (Complex& v : z) v *= alpha;
      // The data are q's at x = s / alpha: p(s) / p'(s) = alpha q(x) / q'(x); the backward
      // error and the condition number are the same for p at s as for q at x.
      for (detail::Newton& d : *at_z) d.ratio *= alpha;
      return z;
    }
  }
  if (n >= tol::kAberthMinDegree && detail::AberthRoots(q.Span(), &z)) {
    for (Complex& v : z) v *= alpha;
    return z;
  }
  z.clear();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) c(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) c(i, n - 1) = -q[static_cast<std::size_t>(i)];
  Balance(c);
  std::vector<Complex> ev;
  if (!detail::Eigenvalues(c, &ev)) return z;
  z.reserve(static_cast<std::size_t>(n));
  for (const Complex& e : ev) z.push_back(alpha * e);
  return z;
}

// RootsOptions::starting_points for the part left after the exact zeros and the trimming: the
// zero_roots smallest and trimmed_leading largest in modulus are dropped. Empty unless there is
// one per root of the whole polynomial.
std::vector<Complex> StartsFor(const std::vector<Complex>& given, const RootsResult& r) {
  if (static_cast<int>(given.size()) != r.degree + r.trimmed_leading) return {};
  std::vector<Complex> z(given);
  std::sort(z.begin(), z.end(),
            [](const Complex& x, const Complex& y) { return std::norm(x) < std::norm(y); });
  z.erase(z.end() - r.trimmed_leading, z.end());
  z.erase(z.begin(), z.begin() + r.zero_roots);
  return z;
}

// Union-find clustering of eigenvalues closer than `cluster` relative to the larger modulus:
// the indices of z grouped by cluster (in order of each cluster's first member), cluster g being
// members[start[g] .. start[g + 1]). In place for up to 32 values (no allocation).
struct ClusterList {
  explicit ClusterList(std::size_t n) : members(n), start(n + 1) {}
  detail::SmallBuffer<std::size_t, 32> members;
  detail::SmallBuffer<std::size_t, 33> start;
  std::size_t groups = 0;
  std::size_t Count() const { return groups; }
  std::span<const std::size_t> Group(std::size_t g) const {
    return {members.data() + start[g], start[g + 1] - start[g]};
  }
};

// detail::CountCloseBody, compiled for AVX2 and the baseline (see there).
LOCUS_AVX2_CLONES int ClusterCloseCount(const double* re, const double* im, const double* abs2,
                                        std::size_t n, double vr, double vi, double va, double c2) {
  return detail::CountCloseBody(re, im, abs2, n, vr, vi, va, c2);
}

// *out: a ClusterList of z.size() values.
void Clusters(const std::vector<Complex>& z, double cluster, ClusterList* out_list) {
  const std::size_t n = z.size();
  // One buffer: the union-find parents, then each cluster's number by root, then the labels.
  detail::SmallBuffer<std::size_t, 96> work(3 * n);
  const std::span<std::size_t> parent(work.data(), n);
  const std::span<std::size_t> index(work.data() + n, n);
  const std::span<std::size_t> label(work.data() + 2 * n, n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  // |z_i - z_j| <= cluster max(|z_i|, |z_j|), compared in squares (no hypot in the O(n^2) loop).
  // Most values have no close neighbour: a vectorised count of the close ones after i decides
  // whether row i needs the union-find pass at all.
  detail::SmallBuffer<double, 96> parts(3 * n);  // Re z, Im z, |z|^2
  double* re = parts.data();
  double* im = re + n;
  double* abs2 = im + n;
  for (std::size_t i = 0; i < n; ++i) {
    re[i] = z[i].real();
    im[i] = z[i].imag();
    abs2[i] = re[i] * re[i] + im[i] * im[i];
  }
  const double cluster2 = cluster * cluster;
  auto close = [&](std::size_t i, std::size_t j) {
    const double dr = re[i] - re[j];
    const double di = im[i] - im[j];
    return dr * dr + di * di <= cluster2 * std::max(abs2[i], abs2[j]);
  };
  // Only pairs whose moduli are within the factor 1/(1 - cluster) of each other can be close
  // (||a| - |b|| <= |a - b| <= cluster max(|a|, |b|)): with the values in order of modulus, each
  // is tested against the few next ones in that band (widened by 1e-6 relative, far more than
  // the rounding of the test), not against every later value. The pairs that pass are the same,
  // so are the clusters (the list below depends on them only). Non-finite values, and clusters
  // too wide for the band to help, take the pass over every pair.
  const bool finite = std::all_of(abs2, abs2 + n, [](double v) { return std::isfinite(v); });
  if (finite && cluster < 0.5 && n > 1) {
    const double band = (1.0 + 1e-6) / ((1.0 - cluster) * (1.0 - cluster));
    detail::SmallBuffer<std::size_t, 32> order_buffer(n);
    std::size_t* order = order_buffer.data();
    std::iota(order, order + n, 0);
    std::sort(order, order + n, [&](std::size_t a, std::size_t b) { return abs2[a] < abs2[b]; });
    for (std::size_t p = 0; p + 1 < n; ++p) {
      const std::size_t i = order[p];
      const double limit = abs2[i] * band;
      for (std::size_t q = p + 1; q < n && abs2[order[q]] <= limit; ++q) {
        const std::size_t j = order[q];
        if (close(i, j)) parent[find(i)] = find(j);
      }
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      if (ClusterCloseCount(re + i + 1, im + i + 1, abs2 + i + 1, n - i - 1, re[i], im[i], abs2[i],
                            cluster2) == 0) {
        continue;
      }
      for (std::size_t j = i + 1; j < n; ++j) {
        if (close(i, j)) parent[find(i)] = find(j);
      }
    }
  }
  // Counting sort by cluster: `index` numbers the roots of the union-find forest in order of
  // first appearance, `count` holds each cluster's size and then its next free slot.
  std::fill(index.begin(), index.end(), n);
  std::size_t groups = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = find(i);
    if (index[r] == n) index[r] = groups++;
    label[i] = index[r];
  }
  ClusterList& out = *out_list;
  out.groups = groups;
  std::fill(out.start.data(), out.start.data() + groups + 1, std::size_t{0});
  for (std::size_t i = 0; i < n; ++i) ++out.start[label[i] + 1];
  for (std::size_t g = 0; g < groups; ++g) out.start[g + 1] += out.start[g];
  const std::span<std::size_t> next = index;  // no longer needed as numbers: the free slots
  std::copy(out.start.data(), out.start.data() + groups, next.begin());
  for (std::size_t i = 0; i < n; ++i) out.members[next[label[i]]++] = i;
}

// Whether the first `count` of `members` hold each complex value together with its conjugate.
bool ConjugateClosed(const std::vector<Complex>& z, const std::vector<std::size_t>& members,
                     int count) {
  for (int i = 0; i < count; ++i) {
    const Complex v = z[members[static_cast<std::size_t>(i)]];
    if (v.imag() == 0.0) continue;
    bool found = false;
    for (int j = 0; j < count && !found; ++j)
      found = z[members[static_cast<std::size_t>(j)]] == std::conj(v);
    if (!found) return false;
  }
  return true;
}

// Tests whether `centre` (after refinement as a simple root of p^(m-1)) is an m-fold root.
bool RefineMultiple(const Polynomial& p, int m, const RootsOptions& o, bool real, Complex* centre,
                    double* backward) {
  const Polynomial q = p.Derivative(m - 1);
  const Complex c0 = *centre;
  double backward_q = 0.0;
  const Complex c = Polish(q, c0, 3 * o.polish_iterations, real, &backward_q);
  if (std::abs(c - c0) > o.cluster * std::max(std::abs(c0), 1e-300)) return false;
  const double n = std::max(1, p.Degree());
  for (int j = 0; j + 1 < m; ++j) {
    const Polynomial pj = p.Derivative(j);
    const double bound = o.multiple_root_factor * n * tol::kEps;
    if (BackwardError(pj, c) > bound) return false;
  }
  *centre = c;
  *backward = backward_q;
  return true;
}

}  // namespace

bool RootsOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(leading_trim >= 0.0 && leading_trim < 1.0)) return fail("leading_trim must be in [0, 1)");
  if (!(backward_error > 0.0 && backward_error < 1.0))
    return fail("backward_error must be in (0, 1)");
  if (!(cluster > 0.0 && cluster < 1.0)) return fail("cluster must be in (0, 1)");
  if (!(multiple_root_factor >= 1.0)) return fail("multiple_root_factor must be >= 1");
  if (polish_iterations < 0 || polish_iterations > 100)
    return fail("polish_iterations must be in [0, 100]");
  for (const Complex& z : starting_points) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag()))
      return fail("starting_points must be finite");
  }
  return true;
}

std::vector<Complex> RootsResult::All() const {
  std::vector<Complex> out;
  for (const Root& r : roots)
    out.insert(out.end(), static_cast<std::size_t>(r.multiplicity), r.value);
  return out;
}

RootsResult Polynomial::Roots(const RootsOptions& options) const {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "RootsOptions"}, why);
  if (IsZero())
    throw InputError({.input = "polynomial"}, "the zero polynomial has no roots to find");
  if (!factors_ && Degree() <= 2) {
    RootsResult small;
    if (detail::SmallRoots(a_, options, &small)) return small;
  }
  if (factors_) {
    bool ok = false;
    RootsResult from_factors = RootsFromFactors(options, &ok);
    if (ok) return from_factors;
  }
  RootsResult result;
  // 1. Exact zeros, then negligible leading terms.
  result.zero_roots = LowestPower();
  // p: the polynomial solved below. Without exact zeros (and factors) it is *this itself, not a
  // copy of its coefficients.
  Polynomial own;  // holds p when it is not *this
  const Polynomial* solved = this;
  if (result.zero_roots > 0 || factors_) {
    own = Polynomial(std::vector<double>(a_.begin() + result.zero_roots, a_.end()));
    solved = &own;
  }
  if (options.leading_trim > 0.0) {  // Trimmed(0) removes nothing
    TrimResult trim = solved->Trimmed(options.leading_trim);
    result.trimmed_leading = static_cast<int>(trim.removed.size());
    own = std::move(trim.polynomial);
    solved = &own;
    if (result.trimmed_leading > 0) {
      result.message = "trimmed " + std::to_string(result.trimmed_leading) +
                       " negligible leading coefficient(s) (largest " +
                       locus::Format(trim.removed.front(), 3) +
                       "): their roots would lie more than 1/leading_trim beyond all others";
    }
  }
  const Polynomial& p = *solved;
  result.degree = p.Degree() + result.zero_roots;
  if (result.zero_roots > 0) result.roots.push_back({0.0, result.zero_roots, 0.0, false});

  const int n = p.Degree();
  if (n >= 1) {
    std::vector<Complex> z;
    std::vector<detail::Newton> at_z;  // Newton data at z from the Aberth iteration, if any
    if (n == 1) {
      z.push_back(-p[0] / p[1]);
    } else if (Complex q[2]; n == 2 && detail::QuadraticRoots(p[0], p[1], p[2], q)) {
      z.assign(q, q + 2);  // closed form; clustering and polishing below as for eigenvalues
    } else {
      double alpha = 1.0;
      z = CompanionEigenvalues(p, StartsFor(options.starting_points, result), &alpha, &at_z);
      if (z.size() != static_cast<std::size_t>(n)) {
        throw NumericalError("companion eigenvalue solver did not converge for degree " +
                             std::to_string(n));
      }
    }
    ClusterList clusters(z.size());
    Clusters(z, options.cluster, &clusters);
    result.roots.reserve(result.roots.size() + z.size());
    std::vector<PolishJob> singles;  // the separate roots, polished together after the clusters
    singles.reserve(z.size());
    for (std::size_t g = 0; g < clusters.Count(); ++g) {
      const std::span<const std::size_t> group = clusters.Group(g);
      Complex centre = 0.0;
      for (std::size_t i : group) centre += z[i];
      centre /= static_cast<double>(group.size());
      // Conjugate symmetry: handle each cluster in the closed upper half-plane only, and mirror.
      const bool real_cluster = std::abs(centre.imag()) <= tol::kRealRoot * detail::Abs(centre) ||
                                std::all_of(group.begin(), group.end(),
                                            [&](std::size_t i) { return z[i].imag() == 0.0; });
      if (!real_cluster && centre.imag() < 0.0) continue;
      int m = static_cast<int>(group.size());
      // Try the whole cluster as one m-fold root, then its m' members nearest the centre
      // (m' = m-1 .. 2) with the rest as separate roots.
      std::vector<std::size_t> members;  // a single root has nothing to merge
      if (m >= 2) {
        members.assign(group.begin(), group.end());
        std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
          return std::abs(z[a] - centre) < std::abs(z[b] - centre);
        });
      }
      bool merged = false;
      for (int mm = m; mm >= 2 && !merged; --mm) {
        if (real_cluster && !ConjugateClosed(z, members, mm)) continue;
        Complex c = 0.0;
        for (int i = 0; i < mm; ++i) c += z[members[static_cast<std::size_t>(i)]];
        c /= static_cast<double>(mm);
        if (real_cluster) c = Complex(c.real(), 0.0);
        double backward = 0.0;
        if (RefineMultiple(p, mm, options, real_cluster, &c, &backward)) {
          result.roots.push_back({c, mm, backward, true});
          if (!real_cluster) result.roots.push_back({std::conj(c), mm, backward, true});
          members.erase(members.begin(), members.begin() + mm);
          merged = true;
        }
      }
      const std::span<const std::size_t> rest =
          merged ? std::span<const std::size_t>(members) : group;
      m = static_cast<int>(group.size());
      // Separate roots: polished below, all at once.
      for (std::size_t i : rest) {
        const bool real = z[i].imag() == 0.0 || (real_cluster && m == 1);
        if (!real && z[i].imag() < 0.0) continue;
        PolishJob job{real ? Complex(z[i].real(), 0.0) : z[i], real, m >= 2, false, {}};
        if (!at_z.empty() && at_z[i].ok && job.s == z[i]) {
          job.known = true;  // the iteration's last evaluation was at this very value
          job.here = at_z[i];
        }
        singles.push_back(job);
      }
    }
    PolishAll(p, options.polish_iterations, &singles);
    for (const PolishJob& j : singles) {
      Complex r = j.s;
      double be = j.here.backward;
      double kappa = j.here.Condition();
      if (!j.real && j.clustered && std::abs(r.imag()) <= tol::kRealRoot * detail::Abs(r)) {
        // A pair that polished onto the real axis stays a conjugate pair of the same value.
        r = Complex(r.real(), std::abs(r.imag()));
        const detail::Newton there = Horner(p, r);
        be = there.backward;
        kappa = there.Condition();
      }
      // The forward-error estimate of a simple root (see below), from the last Horner pass.
      const double fe = tol::kEps * kappa;
      result.roots.push_back({r, 1, be, j.clustered, fe});
      if (!j.real) result.roots.push_back({std::conj(r), 1, be, j.clustered, fe});
    }
  }
  for (const Root& r : result.roots) {
    if (!(r.backward_error <= options.backward_error)) {
      result.converged = false;
      if (!result.message.empty()) result.message += "; ";
      result.message += "root " + locus::Format(r.value, 6) + " has backward error " +
                        locus::Format(r.backward_error, 3) + " > " +
                        locus::Format(options.backward_error, 3);
      break;
    }
  }
  // Forward-error estimates from the condition numbers (see Root::forward_error_estimate).
  {
    const double eps = std::numeric_limits<double>::epsilon();
    const Root* worst = nullptr;
    for (Root& r : result.roots) {
      const int m = r.multiplicity;
      if (m == 1 && r.value != Complex(0.0, 0.0)) {
        // Set when the root was pushed: the condition number from Polish's last Horner pass.
        if (!worst || r.forward_error_estimate > worst->forward_error_estimate) worst = &r;
        continue;
      }
      const double ar = detail::Abs(r.value);
      Complex dm = m == 1 ? p.Derivative().Evaluate(r.value) : p.Derivative(m).Evaluate(r.value);
      double factorial = 1.0;
      for (int i = 2; i <= m; ++i) factorial *= i;
      dm /= factorial;
      const double scale = ar > 0.0 ? std::pow(ar, m) : 1.0;
      const double denom = scale * detail::Abs(dm);
      const double kappa = denom > 0.0 ? p.AbsSum(ar) / denom : INFINITY;
      r.forward_error_estimate = eps * kappa;
      if (r.value == Complex(0.0, 0.0) && result.zero_roots > 0) r.forward_error_estimate = 0.0;
      if (!worst || r.forward_error_estimate > worst->forward_error_estimate) worst = &r;
    }
    if (worst) {
      result.worst_forward_error_estimate = worst->forward_error_estimate;
      if (!(worst->forward_error_estimate <= tol::kRootForwardErrorWarn)) {
        result.accurate = false;
        if (!result.message.empty()) result.message += "; ";
        result.message += "ill-conditioned: root " + locus::Format(worst->value, 6) +
                          " is known only to about " +
                          locus::Format(worst->forward_error_estimate, 2) +
                          " relative (condition number times eps of the coefficients)";
      }
    }
  }
  std::sort(result.roots.begin(), result.roots.end(), [](const Root& x, const Root& y) {
    if (x.value.real() != y.value.real()) return x.value.real() > y.value.real();
    return x.value.imag() > y.value.imag();
  });
  return result;
}

}  // namespace locus
