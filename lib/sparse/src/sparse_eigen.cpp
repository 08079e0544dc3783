// Eigenvalues of a sparse pencil nearest a complex shift: shift-and-invert Arnoldi (Spectra)
// on one KLU complex factorization of A - sigma E.
// gcc 12 reports a false -Wuse-after-free inside Spectra's UpperHessenbergEigen (Eigen
// temporaries).
#pragma GCC diagnostic ignored "-Wuse-after-free"

#include <Spectra/GenEigsComplexShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "locus/core/error.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"
#include "sparse_klu.hpp"

namespace locus {

using detail::NumericFactor;
using detail::PencilPattern;
using detail::SparseMatrixC;
using Eigen::Index;

namespace {

// Spectra operator: y = Re[(A - sigma E)^-1 E x] through one KLU complex factorization (set_shift
// refactors; Spectra calls it with the complex shift, then once with a real one).
class ShiftInvertOp {
 public:
  using Scalar = double;
  ShiftInvertOp(const SparseStateSpace& g, const SparseMatrixC& pattern, klu_symbolic* symbolic)
      : g_(g), pattern_(pattern), factor_(symbolic, pattern), n_(g.States()) {}
  Index rows() const { return n_; }
  Index cols() const { return n_; }
  void set_shift(double sr, double si) {
    // A - sigma E = -(Re Z) ... with Z = -A + jE: A - sigma E = -Re Z - sigma Im Z.
    const Complex sigma(sr, si);
    const Complex* z = pattern_.valuePtr();
    if (!factor_.Factor([&](std::size_t k) { return -z[k].real() - sigma * z[k].imag(); })) {
      throw NumericalError("shift-and-invert: A - sigma E is singular at sigma = " +
                           std::to_string(sr) + (si >= 0 ? " + " : " - ") +
                           std::to_string(std::abs(si)) + "j (an eigenvalue): move the shift");
    }
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, n_);
    const Eigen::VectorXd ex = g_.HasDescriptor() ? Eigen::VectorXd(g_.E() * x) : x;
    buffer_.assign(2 * static_cast<std::size_t>(n_), 0.0);
    for (Index i = 0; i < n_; ++i) buffer_[2 * static_cast<std::size_t>(i)] = ex(i);
    factor_.Solve(&buffer_, static_cast<int>(n_));
    for (Index i = 0; i < n_; ++i) y_out[i] = buffer_[2 * static_cast<std::size_t>(i)];
  }

 private:
  const SparseStateSpace& g_;
  const SparseMatrixC& pattern_;
  mutable NumericFactor factor_;
  Index n_;
  mutable std::vector<double> buffer_;
};

double Norm1(const SparseMatrixD& m) {
  double best = 0.0;
  for (Index k = 0; k < m.outerSize(); ++k) {
    double s = 0.0;
    for (SparseMatrixD::InnerIterator it(m, k); it; ++it) s += std::abs(it.value());
    best = std::max(best, s);
  }
  return best;
}

}  // namespace

EigenvaluesNear NearestEigenvalues(const SparseStateSpace& g, Complex sigma,
                                   const NearestOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "NearestOptions"}, why);
  const int n = g.States();
  // Spectra's real-part operator gives lambda and conj(lambda) together: ask for 2 count and
  // keep the count nearest sigma.
  const int nev = 2 * options.count;
  if (n < nev + 3) {
    throw InputError({.input = "NearestEigenvalues"},
                     std::to_string(n) + " states are too few for " +
                         std::to_string(options.count) + " (2 x that, with conjugates) " +
                         " shift-and-invert eigenvalues: use the dense eigenvalues");
  }
  const SparseMatrixC pattern = PencilPattern(g);
  klu_common common;
  klu_defaults(&common);
  klu_symbolic* symbolic = klu_analyze(n, const_cast<int*>(pattern.outerIndexPtr()),
                                       const_cast<int*>(pattern.innerIndexPtr()), &common);
  if (symbolic == nullptr) throw NumericalError("KLU could not analyse the pencil A - sigma E");
  EigenvaluesNear out;
  try {
    ShiftInvertOp op(g, pattern, symbolic);
    const int ncv =
        std::min(n, options.krylov_dimension > 0 ? std::max(options.krylov_dimension, nev + 3)
                                                 : std::max(2 * nev + 1, 20));
    Spectra::GenEigsComplexShiftSolver<ShiftInvertOp> solver(op, nev, ncv, sigma.real(),
                                                             sigma.imag());
    solver.init();
    const double tolerance = options.tolerance > 0.0 ? options.tolerance : tol::kShiftInvertTol;
    solver.compute(Spectra::SortRule::LargestMagn, tol::kShiftInvertMaxIterations, tolerance);
    out.iterations = static_cast<int>(solver.num_iterations());
    out.converged = solver.info() == Spectra::CompInfo::Successful;
    if (!out.converged) out.message = "Arnoldi did not converge for every requested eigenvalue";
    const Eigen::VectorXcd values = solver.eigenvalues();
    const Eigen::MatrixXcd vectors = solver.eigenvectors();
    const double na = Norm1(g.A());
    const double ne = g.HasDescriptor() ? Norm1(g.E()) : 1.0;
    for (Index i = 0; i < values.size(); ++i) {
      const Complex lambda = values(i);
      const Eigen::VectorXcd v = vectors.col(i);
      const Eigen::VectorXcd ev_e =
          g.HasDescriptor() ? Eigen::VectorXcd(g.E().cast<Complex>() * v) : v;
      const Eigen::VectorXcd r = g.A().cast<Complex>() * v - lambda * ev_e;
      const double res = r.norm() / ((na + std::abs(lambda) * ne) * std::max(v.norm(), 1e-300));
      out.values.push_back(lambda);
      out.residuals.push_back(res);
      if (res > tol::kShiftInvertResidual) {
        out.converged = false;
        out.message = "an eigenvalue's residual exceeds the acceptance bound";
      }
    }
  } catch (...) {
    klu_free_symbolic(&symbolic, &common);
    throw;
  }
  klu_free_symbolic(&symbolic, &common);
  // Closest first.
  std::vector<std::size_t> order(out.values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(out.values[a] - sigma) < std::abs(out.values[b] - sigma);
  });
  EigenvaluesNear sorted = out;
  const std::size_t keep = std::min(order.size(), static_cast<std::size_t>(options.count));
  sorted.values.resize(keep);
  sorted.residuals.resize(keep);
  for (std::size_t i = 0; i < keep; ++i) {
    sorted.values[i] = out.values[order[i]];
    sorted.residuals[i] = out.residuals[order[i]];
  }
  if (keep < static_cast<std::size_t>(options.count)) {
    sorted.converged = false;
    if (sorted.message.empty()) sorted.message = "fewer converged eigenvalues than requested";
  }
  return sorted;
}

}  // namespace locus
