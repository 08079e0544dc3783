// SparseStateSpace: construction, conversions, interconnections and the mass-chain generator.
#include <Eigen/SparseLU>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {

namespace {

using Eigen::Index;
using Triplets = std::vector<Eigen::Triplet<double>>;

bool AllFinite(const SparseMatrixD& m) {
  for (Index k = 0; k < m.outerSize(); ++k) {
    for (SparseMatrixD::InnerIterator it(m, k); it; ++it) {
      if (!std::isfinite(it.value())) return false;
    }
  }
  return true;
}

std::string Dims(Index r, Index c) {
  return std::to_string(r) + "x" + std::to_string(c);
}

// Appends m at (row0, col0), scaled.
void Put(Triplets* t, const SparseMatrixD& m, Index row0, Index col0, double scale = 1.0) {
  for (Index k = 0; k < m.outerSize(); ++k) {
    for (SparseMatrixD::InnerIterator it(m, k); it; ++it) {
      t->emplace_back(row0 + it.row(), col0 + it.col(), scale * it.value());
    }
  }
}

// Outer product u v^T (dense vectors) at (row0, col0), nonzeros only.
void PutOuter(Triplets* t, const Eigen::VectorXd& u, const Eigen::RowVectorXd& v, Index row0,
              Index col0, double scale) {
  for (Index i = 0; i < u.size(); ++i) {
    if (u(i) == 0.0) continue;
    for (Index j = 0; j < v.size(); ++j) {
      if (v(j) != 0.0) t->emplace_back(row0 + i, col0 + j, scale * u(i) * v(j));
    }
  }
}

SparseMatrixD Identity(Index n) {
  SparseMatrixD i(n, n);
  i.setIdentity();
  return i;
}

SparseMatrixD EOrIdentity(const SparseStateSpace& g) {
  return g.HasDescriptor() ? g.E() : Identity(g.States());
}

SparseMatrixD Build(Index n, const Triplets& t) {
  SparseMatrixD m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

PoleFacts Combine(const PoleFacts& a, const PoleFacts& b, const std::string& how) {
  PoleFacts out;
  if (a.rhp_poles && b.rhp_poles) out.rhp_poles = *a.rhp_poles + *b.rhp_poles;
  if (a.nonzero_axis_poles && b.nonzero_axis_poles) {
    out.nonzero_axis_poles = *a.nonzero_axis_poles || *b.nonzero_axis_poles;
  }
  if (out.rhp_poles) out.source = how + " of: " + a.source + "; " + b.source;
  return out;
}

PoleFacts TransferFunctionFacts(const TransferFunction& g) {
  PoleFacts f;
  int rhp = 0;
  bool axis = false;
  for (const Complex& p : g.Poles()) {
    const double scale = tol::kSparseAxisEigenvalue * std::max(std::abs(p), 1.0);
    if (std::abs(p.real()) <= scale) {
      if (std::abs(p) > scale) axis = true;
    } else if (p.real() > 0.0) {
      ++rhp;
    }
  }
  f.rhp_poles = rhp;
  f.nonzero_axis_poles = axis;
  f.source = "the poles of " + g.ToString();
  return f;
}

}  // namespace

SparseStateSpace::SparseStateSpace() : a_(0, 0), e_(0, 0), b_(0), c_(0) {}

SparseStateSpace::SparseStateSpace(SparseMatrixD a, SparseMatrixD e, Eigen::VectorXd b,
                                   Eigen::RowVectorXd c, double d, double delay_s)
    : a_(std::move(a)),
      e_(std::move(e)),
      b_(std::move(b)),
      c_(std::move(c)),
      d_(d),
      delay_s_(delay_s) {
  const InputLocation where{.input = "SparseStateSpace"};
  const Index n = a_.rows();
  if (a_.cols() != n) throw InputError(where, "A must be square, is " + Dims(n, a_.cols()));
  if (e_.rows() != 0 && (e_.rows() != n || e_.cols() != n)) {
    throw InputError(where, "E is " + Dims(e_.rows(), e_.cols()) + ", A " + Dims(n, n));
  }
  if (b_.size() != n || c_.size() != n) {
    throw InputError(where, "A is " + Dims(n, n) + " but B has " + std::to_string(b_.size()) +
                                " rows and C " + std::to_string(c_.size()) + " columns");
  }
  if (!AllFinite(a_) || !AllFinite(e_) || !b_.allFinite() || !c_.allFinite() ||
      !std::isfinite(d_)) {
    throw InputError(where, "a matrix has a non-finite entry");
  }
  if (!std::isfinite(delay_s_) || delay_s_ < 0.0) {
    throw InputError({.input = "SparseStateSpace", .key = "delay_s"},
                     "the input delay must be finite and >= 0 s");
  }
  a_.makeCompressed();
  e_.makeCompressed();
}

SparseStateSpace SparseStateSpace::FromDense(const StateSpace& g) {
  const SparseMatrixD a = g.A().sparseView();
  return SparseStateSpace(a, SparseMatrixD(0, 0), g.B().col(0), g.C().row(0), g.D()(0, 0),
                          g.Delay());
}

SparseStateSpace SparseStateSpace::FromTransferFunction(const TransferFunction& g) {
  return FromDense(StateSpace::FromTransferFunction(g)).WithPoleFacts(TransferFunctionFacts(g));
}

SparseStateSpace SparseStateSpace::WithDelay(double delay_s) const {
  SparseStateSpace out(a_, e_, b_, c_, d_, delay_s);
  out.facts_ = facts_;
  return out;
}

SparseStateSpace SparseStateSpace::WithPoleFacts(PoleFacts facts) const {
  SparseStateSpace out = *this;
  out.facts_ = std::move(facts);
  return out;
}

StateSpace SparseStateSpace::ToDense() const {
  if (States() > tol::kSparseToDenseMaxStates) {
    throw InputError({.input = "SparseStateSpace::ToDense"},
                     std::to_string(States()) + " states: a dense copy is limited to " +
                         std::to_string(tol::kSparseToDenseMaxStates));
  }
  Eigen::MatrixXd a(a_);
  Eigen::MatrixXd b = b_;
  if (HasDescriptor()) {
    const Eigen::MatrixXd e(e_);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(e);
    if (!lu.isInvertible()) {
      throw InputError({.input = "SparseStateSpace::ToDense"},
                       "E is singular (rank " + std::to_string(lu.rank()) + " of " +
                           std::to_string(States()) +
                           "): a descriptor model with algebraic equations has no dense "
                           "explicit form here");
    }
    a = lu.solve(a);
    b = lu.solve(b);
  }
  Eigen::MatrixXd d(1, 1);
  d(0, 0) = d_;
  return StateSpace(a, b, c_, d, delay_s_);
}

TransferFunction SparseStateSpace::ToTransferFunction() const {
  return ToDense().ToTransferFunction();
}

Complex SparseStateSpace::FrequencyResponse(double omega_rad_s) const {
  const SparseFrequencyEvaluator ev(*this);
  return ev.Response(omega_rad_s);
}

SparseStateSpace Series(const SparseStateSpace& g1, const SparseStateSpace& g2) {
  const Index n1 = g1.States(), n2 = g2.States(), n = n1 + n2;
  Triplets ta, te;
  Put(&ta, g1.A(), 0, 0);
  Put(&ta, g2.A(), n1, n1);
  PutOuter(&ta, g2.B(), g1.C(), n1, 0, 1.0);
  const bool descriptor = g1.HasDescriptor() || g2.HasDescriptor();
  if (descriptor) {
    Put(&te, EOrIdentity(g1), 0, 0);
    Put(&te, EOrIdentity(g2), n1, n1);
  }
  Eigen::VectorXd b(n);
  b << g1.B(), g2.B() * g1.D();
  Eigen::RowVectorXd c(n);
  c << g2.D() * g1.C(), g2.C();
  SparseStateSpace out(Build(n, ta), descriptor ? Build(n, te) : SparseMatrixD(0, 0), b, c,
                       g2.D() * g1.D(), g1.Delay() + g2.Delay());
  return out.WithPoleFacts(Combine(g1.Facts(), g2.Facts(), "series connection"));
}

SparseStateSpace Series(const SparseStateSpace& first, const TransferFunction& second) {
  return Series(first, SparseStateSpace::FromTransferFunction(second));
}

SparseStateSpace Series(const TransferFunction& first, const SparseStateSpace& second) {
  return Series(SparseStateSpace::FromTransferFunction(first), second);
}

SparseStateSpace Feedback(const SparseStateSpace& g, const SparseStateSpace& h, int sign) {
  if (g.Delay() > 0.0 || h.Delay() > 0.0) {
    throw InputError({.input = "Feedback"},
                     "a delay inside a feedback loop has no finite state-space realisation: "
                     "substitute a Pade approximant first");
  }
  if (sign != 1 && sign != -1) throw InputError({.input = "Feedback"}, "sign must be -1 or +1");
  const double sg = sign, d1 = g.D(), d2 = h.D();
  const double den = 1.0 - sg * d1 * d2;
  if (den == 0.0) {
    throw InputError({.input = "Feedback"},
                     "1 - sign D_g D_h = 0: the algebraic loop has no solution");
  }
  const double s = 1.0 / den;
  const Index n1 = g.States(), n2 = h.States(), n = n1 + n2;
  // e = s (r + sign C2 x2 + sign D2 C1 x1), y = C1 x1 + D1 e (as for StateSpace).
  Eigen::RowVectorXd ex(n);
  ex << s * sg * d2 * g.C(), s * sg * h.C();
  Eigen::RowVectorXd cy(n);
  cy << g.C(), Eigen::RowVectorXd::Zero(n2);
  cy += d1 * ex;
  const double dy = d1 * s;
  Triplets ta, te;
  Put(&ta, g.A(), 0, 0);
  Put(&ta, h.A(), n1, n1);
  PutOuter(&ta, g.B(), ex, 0, 0, 1.0);
  PutOuter(&ta, h.B(), cy, n1, 0, 1.0);
  const bool descriptor = g.HasDescriptor() || h.HasDescriptor();
  if (descriptor) {
    Put(&te, EOrIdentity(g), 0, 0);
    Put(&te, EOrIdentity(h), n1, n1);
  }
  Eigen::VectorXd b(n);
  b << g.B() * s, h.B() * dy;
  return SparseStateSpace(Build(n, ta), descriptor ? Build(n, te) : SparseMatrixD(0, 0), b, cy, dy);
}

SparseStateSpace Feedback(const SparseStateSpace& g, const TransferFunction& h, int sign) {
  return Feedback(g, SparseStateSpace::FromTransferFunction(h), sign);
}

bool SparseResponseOptions::IsValid(std::string* why) const {
  if (threads > 4096) {
    if (why) *why = "threads must be at most 4096";
    return false;
  }
  return true;
}

bool NearestOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (count < 1) return fail("count must be >= 1");
  if (krylov_dimension > 0 && krylov_dimension <= count + 1) {
    return fail("krylov_dimension must exceed count + 1");
  }
  if (std::isnan(tolerance)) return fail("tolerance is NaN");
  return true;
}

bool MassChainOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (masses < 1 || masses > 50'000'000) return fail("masses must be from 1 to 50000000");
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) return fail("m must be finite and > 0 kg");
  if (!(stiffness_n_m > 0.0) || !std::isfinite(stiffness_n_m)) {
    return fail("k must be finite and > 0 N/m");
  }
  if (!(damping_n_s_m >= 0.0) || !std::isfinite(damping_n_s_m)) {
    return fail("c must be finite and >= 0 N s/m");
  }
  if (!(mass_coupling >= 0.0 && mass_coupling < 0.25)) {
    return fail("mass_coupling must be in [0, 0.25) (M positive definite)");
  }
  if (!(gain != 0.0) || !std::isfinite(gain)) return fail("gain must be finite and nonzero");
  if (free_ends && masses < 1) return fail("a free chain needs a mass");
  return true;
}

SparseStateSpace MassChain(const MassChainOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = "mass chain"}, why);
  const Index n = o.masses;
  // Laplacian L of the chain (see the header): off-diagonal -1, diagonal 2 (fixed) or the
  // number of neighbours (free).
  auto diag = [&](Index i) {
    if (!o.free_ends) return 2.0;
    if (n == 1) return 0.0;
    return (i == 0 || i == n - 1) ? 1.0 : 2.0;
  };
  const double m = o.mass_kg, k = o.stiffness_n_m, c = o.damping_n_s_m, mu = o.mass_coupling;
  Triplets ta, te;
  ta.reserve(static_cast<std::size_t>(7 * n));
  te.reserve(static_cast<std::size_t>(4 * n));
  for (Index i = 0; i < n; ++i) {
    ta.emplace_back(i, n + i, 1.0);  // q' = v
    te.emplace_back(i, i, 1.0);
    const double l = diag(i);
    ta.emplace_back(n + i, i, -k * l);
    if (c > 0.0) ta.emplace_back(n + i, n + i, -c * l);
    te.emplace_back(n + i, n + i, m * (1.0 - mu * l));
    if (i + 1 < n) {
      for (const auto& [r, col] : {std::pair{i, i + 1}, std::pair{i + 1, i}}) {
        ta.emplace_back(n + r, col, k);  // -K(r, col) = +k
        if (c > 0.0) ta.emplace_back(n + r, n + col, c);
        if (mu > 0.0) te.emplace_back(n + r, n + col, m * mu);  // M = m (I - mu L)
      }
    }
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  b(n) = 1.0;  // force on the first mass
  Eigen::RowVectorXd cvec = Eigen::RowVectorXd::Zero(2 * n);
  cvec(o.velocity_output ? 2 * n - 1 : n - 1) = o.gain;
  PoleFacts facts;
  facts.rhp_poles = 0;
  facts.nonzero_axis_poles = c == 0.0 && !(o.free_ends && n == 1);
  facts.source = std::string(
                     "mass chain: M > 0, K >= 0, C >= 0 (passive): no right-half-plane "
                     "pole") +
                 (o.free_ends ? "; rigid-body pair at s = 0" : "") +
                 (c == 0.0 ? "; undamped: every flexible mode on the j omega axis" : "");
  const double w_max = MassChainNaturalFrequencies(o).back();
  const double scale = std::abs(o.gain) / (m * (1.0 - 4.0 * mu));
  const bool velocity = o.velocity_output;
  facts.magnitude_bound = [w_max, scale, velocity](double w) {
    if (!(w > w_max)) return std::numeric_limits<double>::infinity();
    return scale * (velocity ? w : 1.0) / (w * w - w_max * w_max);
  };
  const MassChainOptions options = o;
  facts.poles_in_band = [options](double lo, double hi) {
    std::vector<Complex> poles;
    const int masses = options.masses;
    for (int j = options.free_ends ? 0 : 1; j <= (options.free_ends ? masses - 1 : masses); ++j) {
      const double theta =
          options.free_ends ? j * std::numbers::pi / masses : j * std::numbers::pi / (masses + 1);
      const double sn = std::sin(theta / 2.0);
      const double l = 4.0 * sn * sn;
      const double mj = options.mass_kg * (1.0 - options.mass_coupling * l);
      const double cj = options.damping_n_s_m * l, kj = options.stiffness_n_m * l;
      const double disc = 4.0 * mj * kj - cj * cj;
      if (!(disc > 0.0)) continue;  // real poles: no resonance
      const Complex p(-cj / (2.0 * mj), std::sqrt(disc) / (2.0 * mj));
      if (p.imag() >= lo && p.imag() <= hi) poles.push_back(p);
    }
    return poles;
  };
  facts.resonance_method =
      "closed-form poles of the mass chain (its zeros are real: numerator (m mu s^2 - c s - "
      "k)^(n-1))";
  return SparseStateSpace(Build(2 * n, ta), Build(2 * n, te), b, cvec, 0.0)
      .WithPoleFacts(std::move(facts));
}

std::vector<double> MassChainNaturalFrequencies(const MassChainOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = "mass chain"}, why);
  std::vector<double> w;
  const int n = o.masses;
  for (int j = o.free_ends ? 0 : 1; j <= (o.free_ends ? n - 1 : n); ++j) {
    const double theta = o.free_ends ? j * std::numbers::pi / n : j * std::numbers::pi / (n + 1);
    const double s = std::sin(theta / 2.0);
    const double l = 4.0 * s * s;
    w.push_back(std::sqrt(o.stiffness_n_m * l / (o.mass_kg * (1.0 - o.mass_coupling * l))));
  }
  return w;
}

}  // namespace locus
