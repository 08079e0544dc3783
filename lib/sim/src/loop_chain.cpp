// The exact sampled solution of a directly driven system or of a delay loop (loop_chain.hpp).
#include "loop_chain.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "locus/core/error.hpp"
#include "locus/sim/tolerances.hpp"

namespace locus::sim::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// c v for a row c and a column v of the same size (0 for size 0).
double Dot(const Eigen::RowVectorXd& c, const Eigen::Ref<const Eigen::VectorXd>& v) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < c.size(); ++i) r += c(i) * v(i);
  return r;
}

double MaxAbs(const Eigen::MatrixXd& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff();
}

}  // namespace

LoopChain::LoopChain(const Setup& setup) : setup_(setup) {
  const ContinuousSystem& s = setup_.system;
  n_ = s.Order();
  block_ = n_ + setup_.input_terms;
  LOCUS_ASSERT(setup_.step_s > 0.0 && setup_.steps >= 1, "a grid of at least one step");
  LOCUS_ASSERT(setup_.input_terms == 1 || setup_.input_terms == 2, "one or two input terms");
  LOCUS_ASSERT(!setup_.feedback || setup_.delay_steps >= 1, "a feedback delay of >= 1 step");
  const int needed = setup_.feedback ? setup_.steps / setup_.delay_steps + 1 : 1;
  const double d = s.D;
  const double negligible = tol::kSimChainNegligible;

  auto build = [&](int levels) {
    const int size = levels * block_;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(size, size);
    const Eigen::MatrixXd bc = s.B * s.C;
    for (int j = 0; j < levels; ++j) {
      const int r0 = j * block_;
      m.block(r0, r0, n_, n_) = s.A;
      if (setup_.input_terms == 2) m(r0 + n_, r0 + n_ + 1) = 1.0;
      if (!setup_.feedback) {
        m.block(r0, r0 + n_, n_, 1) = s.B;
        continue;
      }
      double coef = 1.0;  // (-D)^l
      for (int l = 0; j + l + 1 < levels; ++l) {
        const int c0 = (j + l + 1) * block_;
        m.block(r0, c0, n_, n_) -= coef * bc;
        m.block(r0, c0 + n_, n_, 1) += coef * s.B;
        coef *= -d;
        if (coef == 0.0) break;
      }
    }
    return m;
  };
  auto exponential = [&](const Eigen::MatrixXd& m) {
    Eigen::MatrixXd e = (setup_.step_s * m).exp();
    if (!e.allFinite()) {
      throw NumericalError("the one-step propagator of the loop (size " + std::to_string(m.rows()) +
                           ", step " + std::to_string(setup_.step_s) + " s) is not finite");
    }
    return e;
  };
  // |D|^(levels - 1) small enough, or every level kept.
  auto d_small = [&](int levels) {
    return d == 0.0 || std::pow(std::abs(d), levels - 1) <= negligible;
  };
  auto block_rel = [&](const Eigen::MatrixXd& psi, int k, double ref) {
    if (n_ == 0) return 0.0;
    return MaxAbs(psi.block(0, k * block_, n_, block_)) / ref;
  };

  int levels = setup_.feedback ? std::min(needed, 8) : 1;
  Eigen::MatrixXd m, psi;
  for (;;) {
    if (levels * block_ > tol::kSimChainMaxSize) {
      throw NumericalError(
          "the delay loop needs more than " + std::to_string(levels - 1) +
          " delay levels of history (|D| = " + std::to_string(std::abs(d)) +
          " of the rational part does not make older levels negligible; a biproper loop with "
          "|K D| near or above 1 is a neutral system): shorten --time");
    }
    m = build(levels);
    psi = exponential(m).topRows(n_);
    if (levels == needed) break;
    const double ref = std::max(MaxAbs(psi.leftCols(block_)), std::numeric_limits<double>::min());
    if (block_rel(psi, levels - 1, ref) <= negligible && d_small(levels)) break;
    levels = std::min(needed, 2 * levels);
  }
  // Drop the trailing levels that are negligible (the leading blocks of exp(h M) do not depend
  // on the levels after them). A feedback loop keeps level 1 at least: it carries the input.
  if (setup_.feedback) {
    const double ref = std::max(MaxAbs(psi.leftCols(block_)), std::numeric_limits<double>::min());
    int keep = levels;
    while (keep > 2 && block_rel(psi, keep - 1, ref) <= negligible && d_small(keep - 1)) --keep;
    if (keep < levels) {
      m = m.topLeftCorner(keep * block_, keep * block_).eval();
      psi = psi.leftCols(keep * block_).eval();
      levels = keep;
    }
  }
  levels_ = levels;
  psi_ = std::move(psi);
  // Between samples every level the output reads (X_1.. for the delayed error) is propagated,
  // so each needs the levels behind it: the dense chain has twice the levels (at most those
  // with a history, and the size limit).
  dense_levels_ =
      setup_.feedback
          ? std::min({needed, 2 * levels_ + 1, std::max(levels_, tol::kSimChainMaxSize / block_)})
          : 1;
  m_ = build(dense_levels_);
  m_norm1_ = m_.size() == 0 ? 0.0 : m_.cwiseAbs().colwise().sum().maxCoeff();
  d_powers_.assign(static_cast<std::size_t>(levels_), 1.0);
  for (int l = 1; l < levels_; ++l)
    d_powers_[static_cast<std::size_t>(l)] = d_powers_[static_cast<std::size_t>(l - 1)] * -d;
}

void LoopChain::Run(const std::vector<double>& value, const std::vector<double>& slope) {
  const auto count = static_cast<std::size_t>(setup_.steps + 1);
  LOCUS_ASSERT(value.size() == count && slope.size() == count, "one input piece per step");
  value_ = value;
  slope_ = slope;
  x_.assign(count, Eigen::VectorXd::Zero(n_));
  for (int i = 0; i < setup_.steps; ++i) {
    x_[static_cast<std::size_t>(i + 1)] = psi_ * Stack(i, levels_);
  }
}

Eigen::VectorXd LoopChain::Stack(int i, int levels) const {
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(levels * block_);
  for (int k = 0; k < levels; ++k) {
    const int index = i - k * setup_.delay_steps;
    if (index < 0) break;
    const auto u = static_cast<std::size_t>(index);
    xi.segment(k * block_, n_) = x_[u];
    xi(k * block_ + n_) = value_[u];
    if (setup_.input_terms == 2) xi(k * block_ + n_ + 1) = slope_[u];
  }
  return xi;
}

Eigen::Ref<const Eigen::VectorXd> LoopChain::X(const Eigen::VectorXd& xi, int level) const {
  return xi.segment(level * block_, n_);
}

double LoopChain::Rho(const Eigen::VectorXd& xi, int level, int term) const {
  if (term >= setup_.input_terms) return 0.0;
  return xi(level * block_ + n_ + term);
}

double LoopChain::OutputOf(const Eigen::VectorXd& xi) const {
  const ContinuousSystem& s = setup_.system;
  const double cx = Dot(s.C, X(xi, 0));
  if (!setup_.feedback) return cx + s.D * Rho(xi, 0, 0);
  // w_0 = sum_l (-D)^l (rho_{l+1} - C X_{l+1})
  double w = 0.0;
  for (int l = 0; l + 1 < levels_; ++l) {
    const double cxl = Dot(s.C, X(xi, l + 1));
    w += d_powers_[static_cast<std::size_t>(l)] * (Rho(xi, l + 1, 0) - cxl);
    if (s.D == 0.0) break;
  }
  return cx + s.D * w;
}

double LoopChain::SlopeOf(const Eigen::VectorXd& xi) const {
  const ContinuousSystem& s = setup_.system;
  if (!setup_.feedback) {
    const double r = Rho(xi, 0, 0);
    const double cax = n_ == 0 ? 0.0 : Dot(s.C, s.A * X(xi, 0) + s.B * r);
    return cax + s.D * Rho(xi, 0, 1);
  }
  // y' = sum_k (-D)^k [C (A X_k + B w_k) + D r'_{k+1}],  w_k = sum_l (-D)^l (rho_{k+l+1} - C
  // X_{k+l+1})
  double total = 0.0;
  for (int k = 0; k + 1 < levels_; ++k) {
    double w = 0.0;
    for (int l = 0; k + l + 1 < levels_; ++l) {
      const double cxl = Dot(s.C, X(xi, k + l + 1));
      w += d_powers_[static_cast<std::size_t>(l)] * (Rho(xi, k + l + 1, 0) - cxl);
      if (s.D == 0.0) break;
    }
    const double a = (n_ == 0 ? 0.0 : Dot(s.C, s.A * X(xi, k) + s.B * w)) + s.D * Rho(xi, k + 1, 1);
    total += d_powers_[static_cast<std::size_t>(k)] * a;
    if (s.D == 0.0) break;
  }
  return total;
}

Eigen::VectorXd LoopChain::Propagate(const Eigen::VectorXd& xi, double tau) const {
  if (tau <= 0.0 || m_.size() == 0) return xi;
  const double parts = std::max(1.0, std::ceil(tau * m_norm1_));
  const double dt = tau / parts;
  Eigen::VectorXd v = xi;
  for (int p = 0; p < static_cast<int>(parts); ++p) {
    Eigen::VectorXd term = v;
    Eigen::VectorXd sum = v;
    for (int q = 1; q <= 60; ++q) {
      term = (dt / q) * (m_ * term);
      sum += term;
      if (term.lpNorm<Eigen::Infinity>() <= kEps * sum.lpNorm<Eigen::Infinity>()) break;
    }
    v = std::move(sum);
  }
  return v;
}

double LoopChain::Output(int i) const {
  return OutputOf(Stack(i, levels_));
}
double LoopChain::Slope(int i) const {
  return SlopeOf(Stack(i, levels_));
}
double LoopChain::OutputAt(int i, double tau) const {
  return OutputOf(Propagate(Stack(i, dense_levels_), tau));
}
double LoopChain::SlopeAt(int i, double tau) const {
  return SlopeOf(Propagate(Stack(i, dense_levels_), tau));
}

}  // namespace locus::sim::detail
