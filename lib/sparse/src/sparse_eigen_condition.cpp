#include "sparse_eigen_condition.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace locus::detail {

namespace {

// ||v||_2 of an interleaved complex vector, and v / ||v||_2 in place (false when v is 0 or not
// finite).
bool Normalize(std::vector<double>* v) {
  double s = 0.0;
  for (double x : *v) s += x * x;
  const double norm = std::sqrt(s);
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  for (double& x : *v) x /= norm;
  return true;
}

Complex At(const std::vector<double>& v, Eigen::Index i) {
  const auto k = 2 * static_cast<std::size_t>(i);
  return {v[k], v[k + 1]};
}

}  // namespace

EigenvalueConditioner::EigenvalueConditioner(const SparseStateSpace& g, double scale)
    : g_(g), scale_(scale), pattern_(PencilPattern(g)) {
  klu_defaults(&common_);
  symbolic_ = klu_analyze(g.States(), const_cast<int*>(pattern_.outerIndexPtr()),
                          const_cast<int*>(pattern_.innerIndexPtr()), &common_);
}

EigenvalueConditioner::~EigenvalueConditioner() {
  if (symbolic_ != nullptr) klu_free_symbolic(&symbolic_, &common_);
}

double EigenvalueConditioner::Condition(Complex lambda) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (symbolic_ == nullptr) return kNaN;
  const int n = g_.States();
  NumericFactor factor(symbolic_, pattern_);
  const Complex* z = pattern_.valuePtr();
  // lambda E - A at slot k: Re z_k + lambda Im z_k. An eigenvalue computed to the last bit can
  // make it exactly singular; then a shift of 1e-12 of the scale (inverse iteration needs only a
  // shift much closer to lambda than to the other eigenvalues).
  bool factored = false;
  for (const Complex shift : {lambda, lambda + Complex(1e-12 * scale_, 1e-12 * scale_)}) {
    factored = factor.Factor([&](std::size_t k) { return z[k].real() + shift * z[k].imag(); });
    if (factored) break;
  }
  if (!factored) return kNaN;
  std::vector<double> x(2 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    x[2 * static_cast<std::size_t>(i)] = 1.0 + 0.1 * std::sin(1.0 + i);  // not an eigenvector
  }
  std::vector<double> y = x;
  bool ok = Normalize(&x) && Normalize(&y);
  for (int it = 0; it < 3 && ok; ++it) {
    factor.Solve(&x, n);
    factor.SolveConjugateTranspose(&y, n);
    ok = Normalize(&x) && Normalize(&y);
  }
  if (!ok) return kNaN;
  // y^H E x (E = I when absent), with x and y of unit length.
  Complex yex = 0.0;
  if (g_.HasDescriptor()) {
    const SparseMatrixD& e = g_.E();
    for (Eigen::Index col = 0; col < e.outerSize(); ++col) {
      for (SparseMatrixD::InnerIterator it(e, col); it; ++it) {
        yex += std::conj(At(y, it.row())) * it.value() * At(x, col);
      }
    }
  } else {
    for (Eigen::Index i = 0; i < n; ++i) yex += std::conj(At(y, i)) * At(x, i);
  }
  return 1.0 / std::abs(yex);
}

}  // namespace locus::detail
