// Dense eigenvalues (detail of the library): the one place Eigen's eigen-solvers are
// instantiated (lib/core/src/eigenvalues.cpp), so that the translation units that need a
// spectrum include <Eigen/Core> only. Used for companion matrices (polynomial roots, Pade
// poles), state-space poles and the dense spectra of small sparse plants.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace locus::detail {

/// The eigenvalues of the square matrix `m` by Eigen's EigenSolver (Hessenberg reduction and
/// the shifted real Schur QR iteration, no eigenvectors, no balancing: callers balance), in
/// Eigen's order. *values receives them even when the iteration does not converge (then they
/// are not reliable); the result says whether it converged.
bool Eigenvalues(const Eigen::MatrixXd& m, std::vector<std::complex<double>>* values);

/// The generalised eigenvalues of the pencil (a, b) as pairs alpha_i / beta_i, by Eigen's
/// GeneralizedEigenSolver (real QZ, no eigenvectors). beta_i = 0 is an infinite eigenvalue.
/// False when the QZ iteration does not converge (the outputs are then left empty).
bool GeneralizedEigenvalues(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                            std::vector<std::complex<double>>* alphas, std::vector<double>* betas);

}  // namespace locus::detail
