// The numerical tolerances of locus::model and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- State-space models (state_space.hpp, sparse_state_space.hpp) -------------------------------
/// StateSpace::ToTransferFunction is refused above this many states: the characteristic-
/// polynomial route loses about one digit per few states in the low coefficients.
inline constexpr int kStateSpaceToTransferMaxStates = 40;

}  // namespace locus::tol
