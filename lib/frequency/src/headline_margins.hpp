// The headline margins of a MarginReport, chosen from its crossovers (MATLAB margin's choice,
// margins.hpp): shared by Margins of a TransferFunction (margins.cpp) and of a ResponseFunction
// (response_margins.cpp).
#pragma once

#include <cmath>

#include "locus/frequency/margins.hpp"

namespace locus::detail {

/// Sets the headline values of *rep from rep->phase_crossovers and rep->gain_crossovers:
///   gain margin (gain_margin, gain_margin_db, gain_margin_omega_rad_s): the phase crossover
///     with the smallest |GM in dB|;
///   phase margin (phase_margin_deg, phase_margin_omega_rad_s): the gain crossover with the
///     smallest |PM|;
///   delay margin (delay_margin_s, delay_margin_omega_rad_s): the smallest over the gain
///     crossovers.
/// Ties keep the first in list order. Precondition: the headline fields still hold the
/// MarginReport defaults (margins +inf, frequencies NaN); a kind without crossovers keeps them
/// (that margin is infinite). Throws nothing.
inline void ChooseHeadlineMargins(MarginReport* rep) {
  for (const auto& p : rep->phase_crossovers) {
    if (std::isnan(rep->gain_margin_omega_rad_s) ||
        std::abs(p.gain_margin_db) < std::abs(rep->gain_margin_db)) {
      rep->gain_margin = p.gain_margin;
      rep->gain_margin_db = p.gain_margin_db;
      rep->gain_margin_omega_rad_s = p.omega_rad_s;
    }
  }
  for (const auto& g : rep->gain_crossovers) {
    if (std::isnan(rep->phase_margin_omega_rad_s) ||
        std::abs(g.phase_margin_deg) < std::abs(rep->phase_margin_deg)) {
      rep->phase_margin_deg = g.phase_margin_deg;
      rep->phase_margin_omega_rad_s = g.omega_rad_s;
    }
    if (std::isnan(rep->delay_margin_omega_rad_s) || g.delay_margin_s < rep->delay_margin_s) {
      rep->delay_margin_s = g.delay_margin_s;
      rep->delay_margin_omega_rad_s = g.omega_rad_s;
    }
  }
}

}  // namespace locus::detail
