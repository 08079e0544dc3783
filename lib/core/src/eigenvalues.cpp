#include "locus/core/detail/eigenvalues.hpp"

#include <Eigen/Eigenvalues>

namespace locus::detail {

bool Eigenvalues(const Eigen::MatrixXd& m, std::vector<std::complex<double>>* values) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(m, /*computeEigenvectors=*/false);
  const Eigen::VectorXcd ev = solver.eigenvalues();
  values->assign(ev.begin(), ev.end());
  return solver.info() == Eigen::Success;
}

bool GeneralizedEigenvalues(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                            std::vector<std::complex<double>>* alphas, std::vector<double>* betas) {
  alphas->clear();
  betas->clear();
  const Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> solver(a, b, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return false;
  // alphas() and betas() return their vectors by value: keep each before taking iterators.
  const Eigen::VectorXcd a_values = solver.alphas();
  const Eigen::VectorXd b_values = solver.betas();
  alphas->assign(a_values.begin(), a_values.end());
  betas->assign(b_values.begin(), b_values.end());
  return true;
}

}  // namespace locus::detail
