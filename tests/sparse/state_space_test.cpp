// Dense and sparse state-space models: responses against transfer functions and closed forms,
// conversions, interconnections, the mass chain's natural frequencies and poles (closed forms
// stated below), shift-and-invert eigenvalues.
#include "locus/model/state_space.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/sparse/sparse_state_space.hpp"

namespace locus {
namespace {

TransferFunction Tf(std::vector<double> num_desc, std::vector<double> den_desc,
                    double delay = 0.0) {
  return TransferFunction(Polynomial::FromDescending(num_desc),
                          Polynomial::FromDescending(den_desc), delay);
}

double RelErr(Complex a, Complex b) {
  return std::abs(a - b) / std::abs(b);
}

const std::vector<double> kOmegas = {1e-3, 0.07, 0.5, 1.0, 1.3, 2.9, 10.0, 123.0, 1e4};

TEST(StateSpace, ResponsesEqualTransferFunction) {
  const std::vector<TransferFunction> cases = {
      Tf({1, 3, 5}, {1, 2, 7, 3, 2}, 0.3),  // strictly proper with a delay
      Tf({2, 1}, {1, 3}),                   // biproper
      Tf({-1, 0.5, 4}, {2, 0.1, 9, 0.2}),   // a lightly damped pair, a NMP zero, lead 2
      Tf({5}, {1}),                         // static gain
  };
  for (const TransferFunction& g : cases) {
    SCOPED_TRACE(g.ToString());
    const StateSpace ss = StateSpace::FromTransferFunction(g);
    const DenseFrequencyEvaluator dense(ss);
    const SparseStateSpace sp = SparseStateSpace::FromDense(ss);
    const SparseFrequencyEvaluator sparse(sp);
    const std::vector<Complex> batch = sparse.Responses(kOmegas);
    for (std::size_t i = 0; i < kOmegas.size(); ++i) {
      const double w = kOmegas[i];
      const Complex ref = g.FrequencyResponse(w);
      EXPECT_LT(RelErr(ss.FrequencyResponse(w), ref), 1e-10) << "w = " << w;
      EXPECT_LT(RelErr(dense.Response(w), ref), 1e-10) << "w = " << w;
      EXPECT_LT(RelErr(sparse.Response(w), ref), 1e-10) << "w = " << w;
      EXPECT_EQ(batch[i], sparse.Response(w));
    }
  }
}

TEST(StateSpace, ToTransferFunctionRoundTrip) {
  const TransferFunction g = Tf({3, -1, 4}, {1, 5, 2, 8, 1}, 0.25);
  const TransferFunction back = StateSpace::FromTransferFunction(g).ToTransferFunction();
  EXPECT_EQ(back.Delay(), 0.25);
  ASSERT_EQ(back.Den().Degree(), 4);
  ASSERT_EQ(back.Num().Degree(), 2);
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(back.Den()[k], g.Den()[k], 1e-12 * 8) << k;
  for (int k = 0; k <= 2; ++k) EXPECT_NEAR(back.Num()[k], g.Num()[k], 1e-12 * 8) << k;
  EXPECT_THROW(StateSpace::FromTransferFunction(Tf({1, 0, 0}, {1, 1})), InputError);
}

TEST(StateSpace, BadDimensionsAreInputErrors) {
  EXPECT_THROW(StateSpace(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1),
                          Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 1)),
               InputError);
  EXPECT_THROW(StateSpace(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 2),
                          Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 1)),
               InputError);
  EXPECT_THROW(SparseStateSpace(SparseMatrixD(3, 3), SparseMatrixD(2, 2), Eigen::VectorXd::Zero(3),
                                Eigen::RowVectorXd::Zero(3), 0.0),
               InputError);
}

TEST(StateSpace, SeriesAndFeedbackEqualTransferFunctionAlgebra) {
  const TransferFunction g1 = Tf({1, 2}, {1, 0.4, 4}, 0.1);
  const TransferFunction g2 = Tf({3}, {1, 1});
  const TransferFunction h = Tf({0.5, 1}, {0.1, 1});
  const StateSpace s1 = StateSpace::FromTransferFunction(g1);
  const SparseStateSpace p1 = SparseStateSpace::FromTransferFunction(g1);
  const TransferFunction series = g1 * g2;
  const TransferFunction closed = Feedback(g1.WithDelay(0.0) * g2, h);
  const StateSpace ds = Series(s1, g2);
  const SparseStateSpace ps = Series(p1, g2);
  const StateSpace dc = Feedback(Series(s1.WithDelay(0.0), g2), h);
  const SparseStateSpace pc = Feedback(Series(p1.WithDelay(0.0), g2), h);
  const SparseStateSpace pc_plus = Feedback(Series(g2, p1.WithDelay(0.0)), h, +1);
  const TransferFunction closed_plus = Feedback(g1.WithDelay(0.0) * g2, h, +1);
  for (double w : kOmegas) {
    SCOPED_TRACE("w = " + std::to_string(w));
    EXPECT_LT(RelErr(ds.FrequencyResponse(w), series.FrequencyResponse(w)), 1e-10);
    EXPECT_LT(RelErr(ps.FrequencyResponse(w), series.FrequencyResponse(w)), 1e-10);
    EXPECT_LT(RelErr(dc.FrequencyResponse(w), closed.FrequencyResponse(w)), 1e-10);
    EXPECT_LT(RelErr(pc.FrequencyResponse(w), closed.FrequencyResponse(w)), 1e-10);
    EXPECT_LT(RelErr(pc_plus.FrequencyResponse(w), closed_plus.FrequencyResponse(w)), 1e-10);
  }
  EXPECT_THROW(Feedback(s1, h), InputError);  // delay inside the loop
}

// Two masses between two walls (fixed ends), springs k and dampers c, coupling mu:
// Z(s) = M s^2 + C s + K = [[a, b], [b, a]] with a = m (1 - 2 mu) s^2 + 2 c s + 2 k and
// b = m mu s^2 - c s - k, so q2 / f = -b / (a^2 - b^2), written out by hand below.
TEST(MassChain, TwoMassResponseEqualsClosedForm) {
  MassChainOptions o;
  o.masses = 2;
  o.mass_kg = 1.5;
  o.stiffness_n_m = 40.0;
  o.damping_n_s_m = 0.3;
  o.mass_coupling = 1.0 / 6.0;
  const SparseStateSpace chain = MassChain(o);
  const SparseFrequencyEvaluator ev(chain);
  const double m = o.mass_kg, k = o.stiffness_n_m, c = o.damping_n_s_m, mu = o.mass_coupling;
  for (double w : kOmegas) {
    const Complex s(0.0, w);
    const Complex a = m * (1 - 2 * mu) * s * s + 2.0 * c * s + 2.0 * k;
    const Complex b = m * mu * s * s - c * s - k;
    const Complex ref = -b / (a * a - b * b);
    EXPECT_LT(RelErr(ev.Response(w), ref), 1e-10) << "w = " << w;
  }
  // One mass, free ends: a rigid body, y/f = 1/(m s^2); velocity output 1/(m s).
  o.masses = 1;
  o.free_ends = true;
  o.velocity_output = true;
  const SparseFrequencyEvaluator one(MassChain(o));
  for (double w : {0.01, 1.0, 100.0}) {
    EXPECT_LT(RelErr(one.Response(w), 1.0 / (m * Complex(0.0, w))), 1e-12);
  }
}

TEST(MassChain, UndampedNaturalFrequenciesEqualClosedForm) {
  // Fixed ends, lumped masses: w_j = 2 sqrt(k/m) sin(j pi / (2 (n + 1))), j = 1..n.
  // Free ends: w_j = 2 sqrt(k/m) sin(j pi / (2 n)), j = 0..n-1 (a double pole at 0 for j = 0).
  for (const bool free_ends : {false, true}) {
    MassChainOptions o;
    o.masses = 40;
    o.mass_kg = 0.5;
    o.stiffness_n_m = 200.0;
    o.damping_n_s_m = 0.0;
    o.free_ends = free_ends;
    const Eigen::MatrixXd a = MassChain(o).ToDense().A();
    Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    std::vector<double> omega;
    for (const Complex& l : es.eigenvalues()) {
      // (the rigid-body double pole at 0 is defective: it splits by about sqrt(eps))
      if (std::abs(l) > 1e-6) {
        EXPECT_NEAR(l.real(), 0.0, 1e-9 * std::max(1.0, std::abs(l)));
      }
      if (l.imag() >= -1e-6) omega.push_back(std::abs(l.imag()));
    }
    std::sort(omega.begin(), omega.end());
    if (free_ends) omega.erase(omega.begin());  // the double pole at 0 appears twice
    ASSERT_EQ(omega.size(), 40u);
    const int j0 = free_ends ? 0 : 1;
    const double d = free_ends ? 2.0 * o.masses : 2.0 * (o.masses + 1);
    for (int i = 0; i < o.masses; ++i) {
      const double closed =
          2.0 * std::sqrt(o.stiffness_n_m / o.mass_kg) * std::sin((i + j0) * std::numbers::pi / d);
      // The rigid-body pair (free ends, mode 0) is a defective double eigenvalue: computed to
      // about sqrt(eps) (k/m)^(1/2).
      const double tolerance = closed == 0.0 ? 1e-6 : 1e-9 * std::max(1.0, closed);
      EXPECT_NEAR(omega[i], closed, tolerance) << "mode " << i + j0;
      EXPECT_NEAR(MassChainNaturalFrequencies(o)[i], closed, 1e-12 * std::max(1.0, closed));
    }
  }
}

TEST(MassChain, ShiftInvertFindsTheClosedFormPoles) {
  // Fixed ends with consistent-mass coupling mu and proportional damping C = (c/k) K: with
  // l_j = 4 sin^2(j pi / (2 (n + 1))) the poles solve m (1 - mu l_j) s^2 + c l_j s + k l_j = 0.
  MassChainOptions o;
  o.masses = 3000;
  o.mass_kg = 0.01;
  o.stiffness_n_m = 2500.0;
  o.damping_n_s_m = 0.05;
  o.mass_coupling = 1.0 / 6.0;
  const SparseStateSpace chain = MassChain(o);
  std::vector<Complex> closed;
  for (int j = 1; j <= o.masses; ++j) {
    const double s = std::sin(j * std::numbers::pi / (2.0 * (o.masses + 1)));
    const double l = 4.0 * s * s;
    const double a = o.mass_kg * (1.0 - o.mass_coupling * l), b = o.damping_n_s_m * l,
                 c = o.stiffness_n_m * l;
    const Complex root = (-b + std::sqrt(Complex(b * b - 4.0 * a * c))) / (2.0 * a);
    closed.push_back(root);
    closed.push_back(std::conj(root));
  }
  const Complex sigma(-0.1, 40.0);
  NearestOptions no;
  no.count = 6;
  const EigenvaluesNear near = NearestEigenvalues(chain, sigma, no);
  ASSERT_TRUE(near.converged) << near.message;
  std::sort(closed.begin(), closed.end(),
            [&](Complex x, Complex y) { return std::abs(x - sigma) < std::abs(y - sigma); });
  ASSERT_EQ(near.values.size(), 6u);
  for (std::size_t i = 0; i < near.values.size(); ++i) {
    EXPECT_LT(std::abs(near.values[i] - closed[i]), 1e-9 * std::abs(closed[i]))
        << near.values[i] << " vs " << closed[i];
    EXPECT_LE(near.residuals[i], 1e-8);
  }
}

TEST(MassChain, InvalidOptionsAreInputErrors) {
  MassChainOptions o;
  o.mass_coupling = 0.25;
  EXPECT_THROW(MassChain(o), InputError);
  o = {};
  o.masses = 0;
  EXPECT_THROW(MassChain(o), InputError);
  o = {};
  o.damping_n_s_m = -1.0;
  EXPECT_THROW(MassChain(o), InputError);
}

TEST(SparseStateSpace, ThreadCountDoesNotChangeTheAnswer) {
  MassChainOptions o;
  o.masses = 500;
  const SparseFrequencyEvaluator ev(MassChain(o));
  std::vector<double> w;
  for (int i = 0; i < 37; ++i) w.push_back(0.01 * std::pow(1.2, i));
  SparseResponseOptions one, four;
  one.threads = 1;
  four.threads = 4;
  EXPECT_EQ(ev.Responses(w, one), ev.Responses(w, four));
}

}  // namespace
}  // namespace locus
