// KLU helpers shared by the sparse frequency response and the shift-and-invert eigen-solver:
// the pencil pattern and one complex numeric factorization (library-internal).
#pragma once

#include <klu.h>

#include <vector>

#include "locus/sparse/sparse_state_space.hpp"

namespace locus::detail {

using SparseMatrixC = Eigen::SparseMatrix<Complex>;

// The pencil pattern: Z = -A + j E (E = I when absent), so that jwE - A = Re Z + j w Im Z at
// every slot of the union pattern.
inline SparseMatrixC PencilPattern(const SparseStateSpace& g) {
  SparseMatrixD e = g.E();
  if (!g.HasDescriptor()) {
    e.resize(g.States(), g.States());
    e.setIdentity();
  }
  SparseMatrixC z = (-g.A()).cast<Complex>() + Complex(0.0, 1.0) * e.cast<Complex>();
  z.makeCompressed();
  return z;
}

// One KLU complex factorization of a matrix with the analysed pattern, freed on destruction.
class NumericFactor {
 public:
  NumericFactor(klu_symbolic* symbolic, const SparseMatrixC& pattern) : symbolic_(symbolic) {
    klu_defaults(&common_);
    // Plain partial pivoting (KLU's default 0.001 prefers the diagonal; a stiff chain at low
    // frequency then loses digits).
    common_.tol = 1.0;
    ap_ = const_cast<int*>(pattern.outerIndexPtr());
    ai_ = const_cast<int*>(pattern.innerIndexPtr());
    values_.resize(2 * static_cast<std::size_t>(pattern.nonZeros()));
  }
  ~NumericFactor() { Free(); }
  NumericFactor(const NumericFactor&) = delete;
  NumericFactor& operator=(const NumericFactor&) = delete;

  /// Factors the matrix whose values are `value(k)` at slot k; false when singular.
  template <typename ValueAt>
  bool Factor(const ValueAt& value) {
    Free();
    for (std::size_t k = 0; k < values_.size() / 2; ++k) {
      const Complex v = value(k);
      values_[2 * k] = v.real();
      values_[2 * k + 1] = v.imag();
    }
    numeric_ = klu_z_factor(ap_, ai_, values_.data(), symbolic_, &common_);
    if (numeric_ == nullptr || common_.status == KLU_SINGULAR) return false;
    return true;
  }
  /// x := M^-1 x (interleaved complex), in place.
  void Solve(std::vector<double>* x, int n) {
    klu_z_solve(symbolic_, numeric_, n, 1, x->data(), &common_);
  }
  /// x := M^-H x (the conjugate transpose; interleaved complex), in place.
  void SolveConjugateTranspose(std::vector<double>* x, int n) {
    klu_z_tsolve(symbolic_, numeric_, n, 1, x->data(), 1, &common_);
  }
  klu_numeric* Numeric() { return numeric_; }
  klu_common* Common() { return &common_; }
  long Nonzeros() const { return numeric_ ? numeric_->lnz + numeric_->unz : 0; }
  int Status() const { return common_.status; }

 private:
  void Free() {
    if (numeric_ != nullptr) klu_z_free_numeric(&numeric_, &common_);
    numeric_ = nullptr;
  }
  klu_symbolic* symbolic_;
  klu_common common_{};
  klu_numeric* numeric_ = nullptr;
  int* ap_ = nullptr;
  int* ai_ = nullptr;
  std::vector<double> values_;
};

}  // namespace locus::detail
