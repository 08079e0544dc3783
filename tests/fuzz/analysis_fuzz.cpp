// libFuzzer target: the analyses on whatever loop an expression gives. For a parsed loop of low
// order, Margins and RootLocus must return (or throw NumericalError for a stated reason) and
// their results must hold together:
//   * every margin is finite, +inf, or (phase/delay margin of no crossover) +inf: never NaN;
//   * |L(jw)| - 1 (gain crossover) or Im L (phase crossover, with Re L < 0) changes sign within
//     1e-12 .. 1e-9 relative of each reported crossover frequency;
//   * when both stability verdicts exist for a rational loop they agree (the report says so);
//   * every traced root-locus point satisfies |D + K N| <= 1e-6 (|D| + |K N|), plus the rounding
//     that double precision allows at s (see CheckLocus).
// Inputs are capped (degree <= 8, |coefficient ratio| bounded by the parser's own limits) so
// each run is short; a run that takes long is a finding too (-timeout).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string_view>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/model/expression.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace {

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "analysis_fuzz finding: %s\n", what);
  std::abort();
}

void CheckMargins(const locus::TransferFunction& g) {
  const locus::MarginReport r = locus::Margins(g);
  for (double v : {r.gain_margin, r.phase_margin_deg, r.delay_margin_s}) {
    if (std::isnan(v)) Finding("NaN margin");
  }
  // A crossover is refined to 1e-12 relative in omega; near a pole/zero pair |L| can change by
  // far more than 1e-6 within that, so the check is that the condition changes sign (or holds
  // to 1e-6) in omega (1 -+ 1e-9). Tangent crossovers (direction 0) need not change sign.
  // The bracket must be narrower than the distance to the nearest pole or zero (a crossover
  // can lie within 1e-12 of an undamped mode), so several widths are tried.
  auto bracket = [&](double w, auto&& f) {
    if (std::abs(f(w)) <= 1e-6) return true;
    for (double width : {1e-12, 1e-11, 1e-10, 1e-9}) {
      if ((f(w * (1.0 - width)) <= 0.0) != (f(w * (1.0 + width)) <= 0.0)) return true;
    }
    return false;
  };
  for (const auto& c : r.gain_crossovers) {
    if (!c.converged || c.direction == 0) continue;
    auto f = [&](double w) { return std::abs(g.FrequencyResponse(w)) - 1.0; };
    if (!bracket(c.omega_rad_s, f)) Finding("gain crossover off |L| = 1");
  }
  for (const auto& c : r.phase_crossovers) {
    // w = 0: L(0) is a limit (an integrator cancelled by a zero), not a value to evaluate.
    if (!c.converged || c.direction == 0 || c.omega_rad_s == 0.0) continue;
    if (!(g.FrequencyResponse(c.omega_rad_s).real() < 0.0))
      Finding("phase crossover with Re L >= 0");
    auto f = [&](double w) {
      const locus::Complex l = g.FrequencyResponse(w);
      return l.imag() / std::abs(l);
    };
    if (!bracket(c.omega_rad_s, f)) Finding("phase crossover off arg L = -180 deg");
  }
  if (!g.HasDelay() && r.nyquist.stable.has_value() && r.closed_loop_poles.stable.has_value() &&
      *r.nyquist.stable != *r.closed_loop_poles.stable) {
    // Both verdicts are reported with a note; a disagreement must be explained there.
    if (r.notes.empty()) Finding("verdicts disagree without a note");
  }
}

void CheckLocus(const locus::TransferFunction& g) {
  if (g.HasDelay()) return;
  const locus::RootLocusResult r = locus::RootLocus(g);
  for (std::size_t b = 0; b < r.branches.size(); ++b) {
    // A pole/zero pair within tol::kPoleZeroCancel is cancelled on purpose: its branch is the
    // stationary closed-loop pole at the pair, not a root of the uncancelled D + K N.
    if (b < r.branch_ends.size() && r.branch_ends[b].kind == locus::BranchEnd::Kind::kStationary) {
      continue;
    }
    for (const auto& p : r.branches[b]) {
      const locus::Complex n = g.Num().Evaluate(p.s);
      const locus::Complex d = g.Den().Evaluate(p.s);
      // Relative residual, plus what double precision allows at s: a backward error of a few
      // eps relative to sum |d_k||s|^k + |K| sum |n_k||s|^k, and the rounding of s itself
      // (eps |s| |D' + K N'|); near a multiple pole both |D| and |K N| vanish.
      const double as = std::abs(p.s);
      const locus::Complex slope =
          g.Den().Derivative().Evaluate(p.s) + p.gain * g.Num().Derivative().Evaluate(p.s);
      const double eps = std::numeric_limits<double>::epsilon();
      const double bound =
          1e-6 * (std::abs(d) + std::abs(p.gain * n)) +
          64.0 * eps * (g.Den().AbsSum(as) + std::abs(p.gain) * g.Num().AbsSum(as)) +
          4.0 * eps * as * std::abs(slope);
      if (!(std::abs(d + p.gain * n) <= bound)) Finding("locus point off 1 + K G = 0");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 160) return -1;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  locus::TransferFunction g;
  try {
    g = locus::ParseTransferFunction(text, {{"K", 2.0}, {"tau", 0.1}}, "fuzz");
  } catch (const locus::InputError&) {
    return 0;
  } catch (const locus::NumericalError&) {
    return 0;
  }
  if (g.Den().Degree() > 8 || g.Num().Degree() > 8 || g.Num().IsZero()) return 0;
  if (g.Num().Degree() > g.Den().Degree()) return 0;  // improper: margins refuse it
  try {
    CheckMargins(g);
  } catch (const locus::InputError&) {
  } catch (const locus::NumericalError&) {
  }
  try {
    CheckLocus(g);
  } catch (const locus::InputError&) {
  } catch (const locus::NumericalError&) {
  }
  return 0;
}
