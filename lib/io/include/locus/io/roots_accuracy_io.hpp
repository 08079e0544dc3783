// The accuracy of computed roots as the outputs state it (issue 24): the stated estimate
// (eps times each root's condition number, RootsResult) against the a posteriori bound that
// the roots achieved (Pellet's theorem in long double, locus/core/root_bounds.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/core/polynomial.hpp"
#include "locus/core/root_bounds.hpp"

namespace locus::io {

/// Whether the roots meet their stated accuracy: every simple root's bound is at most
/// max(its forward_error_estimate, 1e-12) relative (with a factor 2 of slack for the bound's
/// own scan), and every multiple root is certified (a finite bound: the disk holds as many
/// roots as the multiplicity says; its roots are then known only to that bound, about
/// (eps kappa)^(1/m), not to the estimate of the cluster's centre). True when not checked.
bool RootsAccuracyMet(const RootsResult& roots, const RootsVerification& v);

/// {"stated_relative": worst estimate, "bound_relative": worst bound (null when unbounded or
/// not checked), "checked": bool, "met": bool}.
nlohmann::json RootsAccuracyToJson(const RootsResult& roots, const RootsVerification& v);

/// One line for a note when the accuracy is not met ("" when it is): the worst root, its
/// bound and its stated estimate.
std::string RootsAccuracyNote(const RootsResult& roots, const RootsVerification& v);

}  // namespace locus::io
