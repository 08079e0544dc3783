// Private engine of time_response.hpp (locus::sim::detail): the exact sampled solution of a
// rational system driven directly, or of a rational system G closed by unity negative feedback
// around a delay T = m h (m whole steps of the sample step h).
//
// Feedback with a delay (the method of steps written as one linear system). With (A, B, C, D)
// a realisation of G (order n), x' = A x + B w, y = C x + D w, w(t) = e(t - T), e = r - y:
//   w(t) = sum_{l >= 0} (-D)^l [r(t - (l+1) T) - C x(t - (l+1) T)],
// a finite sum (x and r vanish before t = 0). The stacked "levels" X_k(t) = x(t - k T),
// k = 0..J, with the input's local polynomial rho_k(t) = [r, r'](t - k T), obey one linear ODE
// whose matrix M is upper block triangular and block Toeplitz:
//   X_k' = A X_k + sum_{l >= 0} (-D)^l B (rho_{k+l+1,0} - C X_{k+l+1}),   rho_k' = S rho_k,
// S the shift of the input's Taylor terms (r' constant over a step). Over one step [t_i, t_i+h]
// every level's input is one polynomial piece (T is a whole number of steps and the input's
// breakpoints are on the grid), so
//   x_{i+1} = Psi xi(t_i),   Psi = the first n rows of exp(h M),   xi(t_i) = [x_{i-km}; rho_{i-km}]
// is exact: no discretisation error, whatever h. Levels whose index i - k m is negative are zero;
// the leading blocks of exp(h M) do not depend on how many levels follow (upper triangular), so
// the levels kept are those whose block in Psi is above tol::kSimChainNegligible relative (and,
// for a biproper G, while |D|^l is), at most every level with a non-zero history at the horizon.
//
// Direct drive (no feedback delay): x' = A x + B r, y = C x + D r: one level, Psi = the exact
// zero-order hold (one input term) or first-order hold (two) of the system.
//
// Between samples the state is exp(tau M) xi(t_i) (0 < tau < h): a Taylor series applied to the
// vector, with tau split so that each part has |part * M|_1 <= 1, summed until the terms are
// below eps: exact to rounding, used to refine stepinfo's instants. The output reads the older
// levels too (the delayed error), so this chain has 2 J + 1 levels: each level read keeps the
// J levels behind it.
#pragma once

#include <Eigen/Dense>

#include <vector>

#include "sim_detail.hpp"

namespace locus::sim::detail {

class LoopChain {
 public:
  struct Setup {
    ContinuousSystem system;  ///< realisation of G (feedback) or of the whole system (direct)
    bool feedback = false;    ///< unity negative feedback around G e^(-sT), T = delay_steps h
    int delay_steps = 0;      ///< m >= 1 (feedback only)
    double step_s = 0.0;      ///< h > 0
    int input_terms = 1;      ///< 1: input held over each step; 2: value and slope (linear)
    int steps = 0;            ///< N: the grid is t_i = i h, i = 0..N
  };

  /// Builds M and Psi. Throws NumericalError when the exponential is not finite or the levels
  /// needed exceed the size limit (a biproper G with |D| near or above 1 and a long horizon).
  explicit LoopChain(const Setup& setup);

  /// Runs the grid with the input's polynomial piece on [t_i, t_{i+1}): value[i] = r(t_i+),
  /// slope[i] = r' there (ignored with one input term); both of size N + 1. Zero initial state.
  void Run(const std::vector<double>& value, const std::vector<double>& slope);

  /// y(t_i+) and its derivative (regular part: Dirac impulses of r' or of a biproper loop are
  /// not included), i = 0..N.
  double Output(int i) const;
  double Slope(int i) const;
  /// The same at t_i + tau, 0 <= tau <= h, i < N.
  double OutputAt(int i, double tau) const;
  double SlopeAt(int i, double tau) const;

  int Levels() const { return levels_; }  ///< J + 1
  int Steps() const { return setup_.steps; }
  double StepS() const { return setup_.step_s; }

 private:
  /// xi(t_i) with `levels` levels from the history.
  Eigen::VectorXd Stack(int i, int levels) const;
  Eigen::VectorXd Propagate(const Eigen::VectorXd& xi, double tau) const;
  double OutputOf(const Eigen::VectorXd& xi) const;
  double SlopeOf(const Eigen::VectorXd& xi) const;
  Eigen::Ref<const Eigen::VectorXd> X(const Eigen::VectorXd& xi, int level) const;
  double Rho(const Eigen::VectorXd& xi, int level, int term) const;

  Setup setup_;
  int n_ = 0;             ///< order of the system
  int block_ = 0;         ///< n + input_terms
  int levels_ = 1;        ///< J + 1, of the one-step propagator
  int dense_levels_ = 1;  ///< of the chain used between samples
  Eigen::MatrixXd m_;     ///< the generator with dense_levels_ levels
  double m_norm1_ = 0.0;
  Eigen::MatrixXd psi_;             ///< n x levels * block
  std::vector<double> d_powers_;    ///< (-D)^l, l = 0..levels - 1
  std::vector<Eigen::VectorXd> x_;  ///< x_i, i = 0..N
  std::vector<double> value_, slope_;
};

}  // namespace locus::sim::detail
