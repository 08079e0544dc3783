// The dense spectrum of small sparse plants whose pole facts are not stated (a Matrix Market
// model): eigenvalues within their own error of 0 (a rigid-body pair, a triple integrator) are
// 0, not natural frequencies or unstable poles; well-conditioned small eigenvalues are kept.
// Independent values: the free chain's natural frequencies in closed form
// (MassChainNaturalFrequencies, the header's formula), and eigenvalues set by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "locus/frequency/tolerances.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/sparse_state_space.hpp"

namespace locus {
namespace {

// The same matrices without the generator's PoleFacts (as a Matrix Market file would give).
SparseStateSpace WithoutFacts(const SparseStateSpace& g) {
  return SparseStateSpace(g.A(), g.E(), g.B(), g.C(), g.D());
}

// tests/cli/sparse_sweep.sh's chain: 60 masses, free ends, a rigid-body pair at s = 0.
MassChainOptions SweepChain() {
  MassChainOptions o;
  o.masses = 60;
  o.mass_kg = 0.016667;
  o.stiffness_n_m = 2000.0;
  o.damping_n_s_m = 2.43;
  o.free_ends = true;
  o.velocity_output = true;
  return o;
}

// The chain with E = I (x' = v, v' = M^-1 (-K x - C v)): the same eigenvalues, another rounding.
SparseStateSpace IdentityMassChain(const MassChainOptions& o) {
  const int n = o.masses;
  std::vector<Eigen::Triplet<double>> t;
  const double km = o.stiffness_n_m / o.mass_kg, cm = o.damping_n_s_m / o.mass_kg;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, n + i, 1.0);
    for (int j : {i - 1, i + 1}) {
      if (j < 0 || j >= n) continue;
      t.emplace_back(n + i, i, -km);
      t.emplace_back(n + i, j, km);
      t.emplace_back(n + i, n + i, -cm);
      t.emplace_back(n + i, n + j, cm);
    }
  }
  SparseMatrixD a(2 * n, 2 * n);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  b(n) = 1.0 / o.mass_kg;
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(2 * n);
  c(2 * n - 1) = 1.0;
  return SparseStateSpace(a, SparseMatrixD(), b, c, 0.0);
}

// A dense model Q diag-blocks Q^T with an orthogonal Q (a product of Givens rotations), as a
// sparse model: its eigenvalues are those of the blocks, computed to about eps ||A||.
SparseStateSpace Rotated(const Eigen::MatrixXd& blocks) {
  const Eigen::Index n = blocks.rows();
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double th = 0.3 + 0.7 * static_cast<double>(i);
    Eigen::MatrixXd g = Eigen::MatrixXd::Identity(n, n);
    g(i, i) = std::cos(th);
    g(i, i + 1) = -std::sin(th);
    g(i + 1, i) = std::sin(th);
    g(i + 1, i + 1) = std::cos(th);
    q = q * g;
  }
  const Eigen::MatrixXd a = q * blocks * q.transpose();
  return SparseStateSpace(a.sparseView(), SparseMatrixD(), Eigen::VectorXd::Ones(n),
                          Eigen::RowVectorXd::Ones(n), 0.0);
}

double SmallestNaturalFrequency(const SparseLoop& loop) {
  return loop.DefaultRange().lo_rad_s * std::pow(10.0, tol::kRangeDecades);
}

TEST(SparseSpectrum, RigidBodyPairIsZeroNotAnUnstablePole) {
  const MassChainOptions o = SweepChain();
  const double first_flexible = MassChainNaturalFrequencies(o).at(1);  // w_0 = 0: rigid body
  for (const bool descriptor : {true, false}) {
    SCOPED_TRACE(descriptor ? "E = M" : "E = I");
    const SparseLoop loop(descriptor ? WithoutFacts(MassChain(o)) : IdentityMassChain(o));
    const PoleFacts facts = loop.OpenLoopPoles();
    ASSERT_TRUE(facts.rhp_poles.has_value()) << facts.source;
    EXPECT_EQ(*facts.rhp_poles, 0) << facts.source;
    ASSERT_TRUE(facts.nonzero_axis_poles.has_value());
    EXPECT_FALSE(*facts.nonzero_axis_poles) << facts.source;
    EXPECT_NEAR(SmallestNaturalFrequency(loop), first_flexible, 1e-9 * first_flexible)
        << loop.DefaultRange().rule;
    EXPECT_NE(facts.source.find("within their own error of 0"), std::string::npos) << facts.source;
  }
}

TEST(SparseSpectrum, TripleIntegratorIsZero) {
  // A 3 x 3 Jordan block at 0 (1/s^3) beside a pole at -10, rotated: the block's computed
  // eigenvalues spread to about (eps ||A||)^(1/3), one of them or two to the right.
  Eigen::MatrixXd blocks = Eigen::MatrixXd::Zero(4, 4);
  blocks(0, 1) = 1.0;
  blocks(1, 2) = 1.0;
  blocks(3, 3) = -10.0;
  const SparseLoop loop(Rotated(blocks));
  const PoleFacts facts = loop.OpenLoopPoles();
  ASSERT_TRUE(facts.rhp_poles.has_value()) << facts.source;
  EXPECT_EQ(*facts.rhp_poles, 0) << facts.source;
  EXPECT_FALSE(facts.nonzero_axis_poles.value_or(true)) << facts.source;
  EXPECT_NEAR(SmallestNaturalFrequency(loop), 10.0, 1e-12) << loop.DefaultRange().rule;
}

TEST(SparseSpectrum, WellConditionedSmallEigenvaluesAreKept) {
  // Eigenvalues -1e-9 and +1e-7 (unstable) beside -1 and -1e3: each well-conditioned, so each
  // is known to about eps ||A|| = 2e-13 and neither is taken as 0.
  const Eigen::VectorXd d = (Eigen::VectorXd(4) << -1e-9, 1e-7, -1.0, -1e3).finished();
  const SparseLoop loop(Rotated(d.asDiagonal()));
  const PoleFacts facts = loop.OpenLoopPoles();
  ASSERT_TRUE(facts.rhp_poles.has_value()) << facts.source;
  EXPECT_EQ(*facts.rhp_poles, 1) << facts.source;
  EXPECT_NEAR(SmallestNaturalFrequency(loop), 1e-9, 1e-12) << loop.DefaultRange().rule;
  EXPECT_EQ(facts.source.find("within their own error"), std::string::npos) << facts.source;
}

}  // namespace
}  // namespace locus
