// The measures of a sparse study point (study.hpp, "Sparse targets"; study_sparse.hpp).
#include "study_sparse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/quasi_polynomial.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/tolerances.hpp"
#include "locus/study/tolerances.hpp"

namespace locus::study::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Wants(const std::vector<std::string>& measures, const char* name) {
  return std::find(measures.begin(), measures.end(), name) != measures.end();
}

/// Newton on 1 + L(s) = 0 with the exact delay from the Pade estimate s0: the quasi-polynomial
/// D + N e^(-sT) divided by D, with L evaluated by SparseLoop::EvaluateAt (a sparse LU refined
/// by double-double residuals to tol::kSparseRefineTolerance) rather than from polynomials, so
/// it is not QuasiPolynomialRoot; it shares that iteration's stop rule (NewtonStepConverged),
/// its tolerances (QuasiPolynomialNewtonOptions' defaults) and its acceptance (RelativeResidual,
/// here |1 + L| / (1 + |L|)). Stops when the step is below the stop rule, or after
/// max_iterations steps at the iterate with the smallest residual (where the refinement does
/// not converge, L is only accurate to about its condition times u, and the step may never get
/// that small); either way the relative residual must be at most the options' residual.
Complex RefineOnLoop(const SparseLoop& loop, Complex s0) {
  const QuasiPolynomialNewtonOptions o;
  Complex s = s0;
  Complex best = s0;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int it = 0; it < o.max_iterations; ++it) {
    const SparseLoop::ValueAt v = loop.EvaluateAt(s);
    const double residual = RelativeResidual(1.0, v.value);
    if (residual < best_residual) {
      best_residual = residual;
      best = s;
    }
    if (v.derivative == Complex(0.0, 0.0)) break;
    const Complex step = (1.0 + v.value) / v.derivative;
    s -= step;
    if (NewtonStepConverged(step, s, o.step_rel)) {
      const double r = RelativeResidual(1.0, loop.EvaluateAt(s).value);
      if (r < best_residual) {
        best_residual = r;
        best = s;
      }
      break;
    }
  }
  if (!(best_residual <= o.residual)) {
    throw NumericalError("dominant_pole: Newton on 1 + L(s) with the exact delay from " +
                         locus::Format(s0) + " reached relative residual " +
                         locus::Format(best_residual, 3) +
                         " at best (at s = " + locus::Format(best) + ")");
  }
  if (std::abs(best - s0) > tol::kStudyPadePoleMatch * std::max(std::abs(s0), 1e-300)) {
    throw NumericalError("dominant_pole: Newton from the Pade estimate " + locus::Format(s0) +
                         " converged to another root, " + locus::Format(best));
  }
  return {best.real(), std::abs(best.imag())};
}

Complex Rightmost(const std::vector<Complex>& poles) {
  Complex best = poles.front();
  for (const Complex& p : poles) {
    if (p.real() > best.real() || (p.real() == best.real() && p.imag() > best.imag())) best = p;
  }
  return {best.real(), std::abs(best.imag())};
}

/// The dominant pole as the file comment of study.hpp says.
Complex DominantPole(const SparseLoop& loop, const MarginReport& m) {
  const double wc = std::isfinite(m.phase_margin_omega_rad_s) ? m.phase_margin_omega_rad_s : kNaN;
  // The Pade order whose accurate band covers twice the crossover (the ClosedLoopPolesNear rule
  // at sigma = j w_c).
  int order = 0;
  if (loop.Delay() > 0.0) {
    const double w = std::isfinite(wc) ? wc : m.range.lo_rad_s;
    for (order = 2; order < tol::kPadeMaxOrder; ++order) {
      if (Pade(loop.Delay(), order).band_rad_s >= 2.0 * w) break;
    }
  }
  const SparseStateSpace closed = loop.ClosedLoop(std::max(order, 1));
  Complex p;
  if (closed.States() <= tol::kSparseDenseEigenMaxStates) {
    const std::vector<Complex> poles = closed.ToDense().Poles();
    if (poles.empty()) throw NumericalError("dominant_pole: the closed loop has no poles");
    p = Rightmost(poles);
  } else {
    if (!std::isfinite(wc)) {
      throw NumericalError(
          "dominant_pole: no gain crossover to look near, and the closed loop has " +
          std::to_string(closed.States()) + " states (dense eigenvalues up to " +
          std::to_string(tol::kSparseDenseEigenMaxStates) + ")");
    }
    NearestOptions o;
    o.count = tol::kStudySparseDominantCount;
    const EigenvaluesNear near = NearestEigenvalues(closed, Complex(0.0, wc), o);
    if (!near.converged || near.values.empty()) {
      throw NumericalError("dominant_pole: shift-and-invert near j" + locus::Format(wc) +
                           " did not converge (" + near.message + ")");
    }
    p = Rightmost(near.values);
  }
  if (loop.Delay() > 0.0) p = RefineOnLoop(loop, p);
  if (m.closed_loop_stable.has_value() && *m.closed_loop_stable != (p.real() < 0.0)) {
    throw NumericalError("dominant_pole: the pole found, " + locus::Format(p) +
                         ", contradicts the Nyquist verdict (" +
                         (*m.closed_loop_stable ? "stable" : "unstable") +
                         "): a pole further right was not found");
  }
  return p;
}

}  // namespace

void EvaluateSparseMeasures(const ModelSource& model, const std::vector<std::string>& measures,
                            const MeasureOptions& options,
                            const std::function<void(const std::string&, double)>& set,
                            const std::function<void(const std::string&)>& add_error) {
  const SparseLoop& loop = *model.sparse;
  if (options.pade_order > 0) {
    add_error("a sparse state-space model keeps its delay exact: --delay pade:N does not apply");
    return;
  }
  const bool dominant_wanted =
      Wants(measures, "dominant_pole") || Wants(measures, "dominant_damping");
  MarginReport m;
  try {
    m = Margins(loop, MarginOptions{});
  } catch (const std::exception& e) {
    add_error(std::string("margins: ") + e.what());
    return;
  }
  const double inf = std::numeric_limits<double>::infinity();
  set("gain_margin", m.gain_margin);
  set("gain_margin_db", m.gain_margin_db);
  set("phase_margin_deg", m.phase_margin_deg);
  set("delay_margin_s", m.delay_margin_s);
  set("crossover_rad_s", std::isfinite(m.phase_margin_deg) ? m.phase_margin_omega_rad_s : inf);
  set("phase_crossover_rad_s", std::isfinite(m.gain_margin) ? m.gain_margin_omega_rad_s : inf);
  for (const auto& c : m.gain_crossovers) {
    if (!c.converged) add_error("a gain crossover search did not converge");
  }
  for (const auto& c : m.phase_crossovers) {
    if (!c.converged) add_error("a phase crossover search did not converge");
  }
  if (Wants(measures, "closed_loop_stable")) {
    if (m.closed_loop_stable) {
      set("closed_loop_stable", *m.closed_loop_stable ? 1.0 : 0.0);
    } else {
      add_error("closed_loop_stable: undecided (" + m.nyquist.reason + ")");
    }
  }
  if (dominant_wanted) {
    try {
      const Complex p = DominantPole(loop, m);
      set("dominant_pole_re_1_s", p.real());
      set("dominant_pole_im_rad_s", p.imag());
      set("dominant_damping", std::abs(p) > 0.0 ? -p.real() / std::abs(p) : kNaN);
    } catch (const std::exception& e) {
      add_error(e.what());
    }
  }
  if (Wants(measures, "jw_crossing")) {
    const PhaseCrossover* lowest = nullptr;
    for (const auto& p : m.phase_crossovers) {
      if (p.omega_rad_s > 0.0 && (lowest == nullptr || p.omega_rad_s < lowest->omega_rad_s)) {
        lowest = &p;
      }
    }
    const double limit = lowest != nullptr ? lowest->omega_rad_s : inf;
    std::string missing;
    for (const auto& [lo, hi] : m.untracked_rad_s) {
      if (lo < limit) {
        missing = "the phase is not tracked on [" + locus::Format(lo) + ", " + locus::Format(hi) +
                  "] rad/s (|L| <= " + locus::Format(tol::kResponseTrackMagnitude) +
                  "): a lower crossing with gain >= " +
                  locus::Format(1.0 / tol::kResponseTrackMagnitude) + " is not excluded";
        break;
      }
    }
    if (missing.empty() && lowest == nullptr) {
      missing = "no phase crossover in the searched range [" + locus::Format(m.search_lo_rad_s) +
                ", " + locus::Format(m.search_hi_rad_s) +
                "] rad/s, and a response-based loop gives no proof that none lies above it";
    }
    if (!missing.empty()) {
      add_error("jw_crossing: " + missing);
    } else {
      set("jw_crossing_rad_s", lowest->omega_rad_s);
      set("jw_crossing_gain", model.nominal_gain / lowest->magnitude);
    }
  }
  if (Wants(measures, "inner_real_root")) {
    add_error("inner_real_root: needs a structural-model (pilot) scenario, not a sparse model");
  }
}

}  // namespace locus::study::detail
