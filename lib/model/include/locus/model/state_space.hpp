// Dense single-input single-output state-space models with an exact input delay:
//
//   x' = A x + B u(t - T),   y = C x + D u(t - T),      G(s) = (C (sI - A)^-1 B + D) exp(-T s)
//
// A is n x n, B n x 1, C 1 x n, D 1 x 1 (Eigen::MatrixXd), T >= 0 seconds. n = 0 is a static
// gain D.
//
// Conversions (small models; the dense methods cost O(n^3)):
//   * FromTransferFunction: controllable canonical form of a proper N/D (D monic after scaling
//     by lead(D)): A = companion (last row -a_0 .. -a_{n-1}), B = e_n, C = coefficients of
//     N - d D (ascending), D = d = lead coefficient of N at degree n. The delay becomes the
//     input delay. Badly scaled for high orders (the companion form is); fine to order ~15.
//   * ToTransferFunction: den = det(sI - A) = chi_A, num = chi_(A - BC) + (D - 1) chi_A, from
//     det(sI - A + BC) = det(sI - A) (1 + C (sI - A)^-1 B) (SISO). Characteristic polynomials
//     from the eigenvalues (Eigen's real Schur form) through Polynomial::FromRoots. The
//     subtraction chi_(A-BC) - chi_A cancels the leading terms exactly and loses about
//     log10(max coefficient / smallest kept coefficient) digits in the others: intended for
//     n <= tol::kStateSpaceToTransferMaxStates; refused above (InputError).
// Frequency response (DenseFrequencyEvaluator): one orthogonal Hessenberg reduction
// A = Q H Q^T (O(n^3), Eigen::HessenbergDecomposition), then per frequency the Hessenberg
// system (j w I - H) z = Q^T B by Gaussian elimination with partial pivoting between adjacent
// rows, O(n^2), and G = C Q z + D. Exactly singular (j w a pole): the value is inf (complex).
//
// Interconnections (Series, Feedback) build the state-space realisation of the connection;
// delays add in series (SISO delays commute), feedback needs delay-free parts (InputError).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/model/tolerances.hpp"

namespace locus {

class StateSpace {
 public:
  StateSpace();  ///< the zero static gain (n = 0, D = 0)
  /// Throws InputError for mismatched dimensions (naming them), non-finite entries, a negative
  /// or non-finite delay, or more than one input or output.
  StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d,
             double delay_s = 0.0);

  /// Controllable canonical form (see the header comment). InputError for an improper g.
  static StateSpace FromTransferFunction(const TransferFunction& g);

  const Eigen::MatrixXd& A() const { return a_; }
  const Eigen::MatrixXd& B() const { return b_; }
  const Eigen::MatrixXd& C() const { return c_; }
  const Eigen::MatrixXd& D() const { return d_; }
  double Delay() const { return delay_s_; }
  int States() const { return static_cast<int>(a_.rows()); }

  /// N/D exp(-T s) (see the header comment). InputError above
  /// tol::kStateSpaceToTransferMaxStates states; NumericalError when the eigenvalues fail.
  TransferFunction ToTransferFunction() const;
  /// Eigenvalues of A (the poles, before any cancellation).
  std::vector<Complex> Poles() const;
  /// G(j w) by a dense LU of (j w I - A) (O(n^3) per call; DenseFrequencyEvaluator for many).
  Complex FrequencyResponse(double omega_rad_s) const;
  StateSpace WithDelay(double delay_s) const;

 private:
  Eigen::MatrixXd a_, b_, c_, d_;
  double delay_s_ = 0.0;
};

/// G(j w) of a dense model at many frequencies: Hessenberg reduction once, O(n^2) per
/// frequency (see the header comment).
class DenseFrequencyEvaluator {
 public:
  explicit DenseFrequencyEvaluator(const StateSpace& g);
  Complex Response(double omega_rad_s) const;
  std::vector<Complex> Responses(const std::vector<double>& omega_rad_s) const;

 private:
  Eigen::MatrixXd h_;      ///< upper Hessenberg, Q^T A Q
  Eigen::VectorXd qb_;     ///< Q^T B
  Eigen::RowVectorXd cq_;  ///< C Q
  double d_ = 0.0;
  double delay_s_ = 0.0;
};

/// u -> first -> second -> y. The delays add.
StateSpace Series(const StateSpace& first, const StateSpace& second);
StateSpace Series(const StateSpace& first, const TransferFunction& second);
StateSpace Series(const TransferFunction& first, const StateSpace& second);
/// Closed loop from r to y, forward path g, feedback path h: g / (1 - sign g h) (sign = -1:
/// negative feedback). InputError when either has a delay or when 1 - sign D_g D_h = 0 (an
/// algebraic loop without a solution).
StateSpace Feedback(const StateSpace& g, const StateSpace& h, int sign = -1);
StateSpace Feedback(const StateSpace& g, const TransferFunction& h = TransferFunction::Gain(1.0),
                    int sign = -1);

}  // namespace locus
