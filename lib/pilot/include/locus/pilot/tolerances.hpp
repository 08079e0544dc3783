// The numerical tolerances of locus::pilot and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- Pilot-model scenarios ----------------------------------------------------------------------
/// Order N of the [N/N] Pade approximant that LoadModel substitutes for the relative delay
/// exp(-tau1 s) of a built-in scenario whose loop holds two delays in parallel (0 < P1 < 1,
/// tau1 > 0: Table 1 rows 1-3); the common delay exp(-tau0 s) stays exact. For tau1 = 0.2 s the
/// [6/6] approximant keeps its phase error below 1 deg up to omega tau1 = 7.74, 38.7 rad/s,
/// beyond the neuromuscular mode (omega_n = 10 rad/s). Not a tolerance but a fixed numerical
/// choice, kept here with the other ones.
inline constexpr int kScenarioRelativeDelayPadeOrder = 6;

}  // namespace locus::tol
