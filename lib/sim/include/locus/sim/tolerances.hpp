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

// --- Time responses (time_response.hpp) --------------------------------------------------------
/// A level of the delay-loop chain (loop_chain.hpp) is dropped when its block of the one-step
/// propagator, relative to the current level's, and for a biproper loop |D|^level, are below
/// this (2^-60): the dropped terms change a step by less than 2^-60 times the state.
inline constexpr double kSimChainNegligible = 0x1.0p-60;
/// Largest size (levels times (order + input terms)) of the chain's matrix; a longer chain
/// (a biproper loop with |K D| near or above 1 over many delays) is a NumericalError.
inline constexpr int kSimChainMaxSize = 1200;
/// Samples of an automatic grid: the step is at most duration / kSimAutoSamples and at most
/// pi / (kSimAutoModeFraction max|pole|) (several samples per period of the fastest mode), at
/// most kSimMaxSamples samples in all.
inline constexpr double kSimAutoSamples = 2000.0;
inline constexpr double kSimAutoModeFraction = 8.0;
inline constexpr int kSimMaxSamples = 20000;
/// An input CSV's time step is uniform when every step is within this, relative, of the first.
inline constexpr double kSimUniformStep = 1e-9;
/// stepinfo's instants (crossings, the peak) are refined on the exact response to this
/// relative tolerance in t (plus kSimInstantAbs s).
inline constexpr double kSimInstantAbs = 1e-13;

}  // namespace locus::tol
