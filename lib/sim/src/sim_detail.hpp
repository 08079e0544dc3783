// Private parts of the simulation unit (locus::sim::detail): a small dense state-space
// realisation of a proper rational transfer function, its exact zero-order-hold
// discretization, the stationary variance of a discrete system driven by white noise, and the
// random numbers. Kept private on purpose: the public state-space models are another unit's
// (state_space.hpp); nothing here is part of the library's API. The unit tests include this
// header by its path.
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"

namespace locus::sim::detail {

/// x' = A x + B u, y = C x + D u (single input, single output).
struct ContinuousSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
  std::vector<Complex> poles;  ///< of the transfer function realised
  int Order() const { return static_cast<int>(A.rows()); }
};

/// x_{k+1} = Phi x_k + Gamma u_k, y_k = C x_k + D u_k.
struct DiscreteSystem {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma;
  Eigen::RowVectorXd C;
  double D = 0.0;
  int Order() const { return static_cast<int>(Phi.rows()); }
};

/// Realises the rational part N/D of `g` (its delay is ignored: the caller makes it a delay
/// line) as a cascade of first- and second-order sections in controllable canonical form, from
/// the poles and zeros of g (complex pairs kept together; zeros assigned to sections so that
/// each is proper). The order is deg D. Throws InputError naming `what` for an improper g,
/// NumericalError when the roots of N or D do not converge.
ContinuousSystem Realize(const TransferFunction& g, const std::string& what);

/// Exact zero-order-hold discretization with step dt > 0: exp([[A, B], [0, 0]] dt) =
/// [[Phi, Gamma], [0, 1]] (Eigen's MatrixFunctions exponential). Throws NumericalError when the
/// result is not finite.
DiscreteSystem ZeroOrderHold(const ContinuousSystem& sys, double dt);

/// The stationary output variance C P C' + D^2 of x_{k+1} = Phi x_k + Gamma w_k,
/// y = C x + D w, w independent with unit variance: P = Phi P Phi' + Gamma Gamma' solved by the
/// doubling iteration (Phi^(2^j) -> 0 needs every eigenvalue of Phi inside the unit circle;
/// NumericalError otherwise).
double StationaryVariance(const DiscreteSystem& sys);

/// Random numbers fixed by the seed alone: std::mt19937_64 (sequence fixed by the standard)
/// with the conversions written out here.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// (x >> 11) * 2^-53: uniform on [0, 1) with 53 random bits.
  double Uniform();
  /// Standard normal, Box-Muller: from u1, u2 uniform, r = sqrt(-2 ln(1 - u1)), returns
  /// r cos(2 pi u2) and on the next call r sin(2 pi u2).
  double Normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace locus::sim::detail
