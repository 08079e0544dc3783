// The condition numbers of finite eigenvalues of a sparse pencil (library-internal).
#pragma once

#include <klu.h>

#include "locus/sparse/sparse_state_space.hpp"
#include "sparse_klu.hpp"

namespace locus::detail {

/// kappa(lambda) = ||x|| ||y|| / |y^H E x| for eigenvalues lambda of (A, E) (E = I when absent),
/// x and y the right and left eigenvectors: the first-order error of a computed eigenvalue is at
/// most about kappa eps (||A|| + |lambda| ||E||). Large for the computed members of a defective
/// cluster (a Jordan block). One KLU analysis of the pencil's pattern serves every lambda.
class EigenvalueConditioner {
 public:
  /// scale: the shift used where lambda E - A is exactly singular is 1e-12 of it.
  EigenvalueConditioner(const SparseStateSpace& g, double scale);
  ~EigenvalueConditioner();
  EigenvalueConditioner(const EigenvalueConditioner&) = delete;
  EigenvalueConditioner& operator=(const EigenvalueConditioner&) = delete;

  /// x and y by inverse iteration on lambda E - A (KLU, partial pivoting, three steps from a
  /// fixed start that is not an eigenvector); NaN when lambda E - A cannot be factored even at
  /// lambda shifted by 1e-12 of the scale.
  double Condition(Complex lambda);

 private:
  const SparseStateSpace& g_;
  double scale_;
  SparseMatrixC pattern_;  // -A + j E
  klu_common common_{};
  klu_symbolic* symbolic_ = nullptr;
};

}  // namespace locus::detail
