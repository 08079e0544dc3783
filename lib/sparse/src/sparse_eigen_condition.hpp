// The condition number of a finite eigenvalue of a sparse pencil (library-internal).
#pragma once

#include "locus/sparse/sparse_state_space.hpp"

namespace locus::detail {

/// kappa(lambda) = ||x|| ||y|| / |y^H E x| for the eigenvalue lambda of (A, E) (E = I when
/// absent), x and y its right and left eigenvectors: the first-order error of a computed
/// eigenvalue is at most about kappa eps (||A|| + |lambda| ||E||). x and y come from inverse
/// iteration on lambda E - A (KLU, partial pivoting, three steps from a fixed start that is not
/// an eigenvector). Large for an eigenvalue that is one of a defective cluster (the computed
/// members of a Jordan block); NaN when lambda E - A cannot be factored even at lambda shifted
/// by 1e-12 of `scale`.
double EigenvalueCondition(const SparseStateSpace& g, Complex lambda, double scale);

}  // namespace locus::detail
