// The numerical tolerances of locus::sim and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- Simulation (sim.hpp) -----------------------------------------------------------------------
/// Largest accepted dt * max|lambda| (step times the fastest mode of any block). The
/// zero-order-hold discretization is exact for held inputs at any step; the limit bounds the
/// error of holding signals that are not piecewise constant (the hold's half-step lag and its
/// aliasing, both of the order of dt |lambda| / 2 at the block's own frequencies).
inline constexpr double kSimMaxStepMode = 0.5;

/// A run has diverged when |y|, |u_delta| or |e_d| exceeds this times the forcing's scale.
inline constexpr double kSimDivergenceFactor = 1e6;

}  // namespace locus::tol
