// The measures of one study point (study.hpp, EvaluatePoint).
#include <algorithm>
#include <cmath>
#include <limits>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/quasi_polynomial.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "locus/study/study.hpp"
#include "locus/study/tolerances.hpp"
#include "study_sparse.hpp"

namespace locus::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Wants(const std::vector<std::string>& measures, const char* name) {
  return std::find(measures.begin(), measures.end(), name) != measures.end();
}

/// The rightmost of `poles`, the one with Im >= 0 of a pair.
Complex Rightmost(const std::vector<Complex>& poles) {
  LOCUS_ASSERT(!poles.empty(), "a closed loop has poles");
  Complex best = poles.front();
  for (const Complex& p : poles) {
    if (p.real() > best.real() || (p.real() == best.real() && p.imag() > best.imag())) best = p;
  }
  return {best.real(), std::abs(best.imag())};
}

/// The root of the exact quasi-polynomial D(s) + N(s) e^(-sT) of 1 + L (L = N/D e^(-sT)) that
/// Newton in s reaches from the Pade estimate s0 (QuasiPolynomialRoot, the delay module's
/// default tolerances), the one with Im >= 0 of a pair. NumericalError when Newton does not
/// converge or reaches another root (farther than tol::kStudyPadePoleMatch |s0| from s0).
Complex RefineOnQuasiPolynomial(const TransferFunction& loop, Complex s0) {
  const QuasiPolynomialRootResult r = QuasiPolynomialRoot(QuasiPolynomial(loop), 1.0, s0);
  if (!r.step_converged) {
    throw NumericalError(
        "dominant_pole: Newton on the exact quasi-polynomial did not converge from " +
        locus::Format(s0));
  }
  const Complex s = r.s;
  if (!r.converged) {
    throw NumericalError(
        "dominant_pole: Newton on the exact quasi-polynomial stopped at s = " + locus::Format(s) +
        " with relative residual " + locus::Format(r.residual, 3));
  }
  if (std::abs(s - s0) > tol::kStudyPadePoleMatch * std::max(std::abs(s0), 1e-300)) {
    throw NumericalError("dominant_pole: Newton from the Pade estimate " + locus::Format(s0) +
                         " converged to another root, " + locus::Format(s));
  }
  return {s.real(), std::abs(s.imag())};
}

struct Columns {
  std::vector<std::string> names;
  std::vector<double>* values;
  void Set(const std::string& column, double v) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == column) (*values)[i] = v;
    }
  }
};

void AddError(std::string* error, const std::string& message) {
  *error += (error->empty() ? "" : "; ") + message;
}

}  // namespace

PointResult EvaluatePoint(const StudyTarget& target, const std::vector<std::string>& measures,
                          const Parameters& values, const MeasureOptions& options) {
  PointResult r;
  for (const auto& [k, v] : values) r.parameters.push_back(v);
  Columns cols{MeasureColumns(measures), &r.values};
  r.values.assign(cols.names.size(), kNaN);

  ModelSource model;
  try {
    model = target.Build(values);
  } catch (const std::exception& e) {
    r.error = e.what();
    return r;
  }
  if (model.sparse) {
    detail::EvaluateSparseMeasures(
        model, measures, options, [&cols](const std::string& c, double v) { cols.Set(c, v); },
        [&r](const std::string& message) { AddError(&r.error, message); });
    return r;
  }

  const bool margins_wanted =
      Wants(measures, "gain_margin") || Wants(measures, "gain_margin_db") ||
      Wants(measures, "phase_margin_deg") || Wants(measures, "delay_margin_s") ||
      Wants(measures, "crossover_rad_s") || Wants(measures, "phase_crossover_rad_s") ||
      Wants(measures, "closed_loop_stable");
  const bool dominant_wanted =
      Wants(measures, "dominant_pole") || Wants(measures, "dominant_damping");
  if (margins_wanted || dominant_wanted) {
    try {
      MarginOptions mo;
      mo.pade_order = options.pade_order;
      mo.closed_loop_poles = dominant_wanted;
      const MarginReport m = Margins(model.loop, mo);
      cols.Set("gain_margin", m.gain_margin);
      cols.Set("gain_margin_db", m.gain_margin_db);
      cols.Set("phase_margin_deg", m.phase_margin_deg);
      cols.Set("delay_margin_s", m.delay_margin_s);
      cols.Set("crossover_rad_s", std::isfinite(m.phase_margin_deg)
                                      ? m.phase_margin_omega_rad_s
                                      : std::numeric_limits<double>::infinity());
      cols.Set("phase_crossover_rad_s", std::isfinite(m.gain_margin)
                                            ? m.gain_margin_omega_rad_s
                                            : std::numeric_limits<double>::infinity());
      for (const auto& c : m.gain_crossovers) {
        if (!c.converged) AddError(&r.error, "a gain crossover search did not converge");
      }
      for (const auto& c : m.phase_crossovers) {
        if (!c.converged) AddError(&r.error, "a phase crossover search did not converge");
      }
      if (Wants(measures, "closed_loop_stable")) {
        if (m.closed_loop_stable) {
          cols.Set("closed_loop_stable", *m.closed_loop_stable ? 1.0 : 0.0);
        } else {
          AddError(&r.error, "closed_loop_stable: undecided (" + m.nyquist.reason + ")");
        }
      }
      if (dominant_wanted) {
        try {
          if (!m.closed_loop_poles.computed || m.closed_loop_poles.poles.empty()) {
            throw NumericalError("dominant_pole: closed-loop poles not computed (" +
                                 m.closed_loop_poles.reason + ")");
          }
          Complex p = Rightmost(m.closed_loop_poles.poles);
          if (model.loop.HasDelay() && options.pade_order == 0) {
            p = RefineOnQuasiPolynomial(model.loop, p);
          }
          cols.Set("dominant_pole_re_1_s", p.real());
          cols.Set("dominant_pole_im_rad_s", p.imag());
          cols.Set("dominant_damping", std::abs(p) > 0.0 ? -p.real() / std::abs(p) : kNaN);
        } catch (const std::exception& e) {
          AddError(&r.error, e.what());
        }
      }
    } catch (const std::exception& e) {
      AddError(&r.error, std::string("margins: ") + e.what());
    }
  }

  if (Wants(measures, "jw_crossing")) {
    try {
      TransferFunction g = model.loop.Scaled(1.0 / model.nominal_gain);
      if (options.pade_order > 0 && g.HasDelay()) g = SubstitutePade(g, options.pade_order);
      RootLocusOptions o;
      o.trace = false;
      o.max_delay_crossings = 4;  // a crossing at omega = 0 may take a slot
      for (const JwCrossing& c : JwCrossings(g, o)) {
        if (c.omega_rad_s > 0.0) {
          cols.Set("jw_crossing_rad_s", c.omega_rad_s);
          cols.Set("jw_crossing_gain", c.gain);
          break;
        }
      }
    } catch (const std::exception& e) {
      AddError(&r.error, std::string("jw_crossing: ") + e.what());
    }
  }

  if (Wants(measures, "inner_real_root")) {
    try {
      const Polynomial c = target.InnerCharacteristicPolynomial(values);
      const RootsResult roots = c.Roots();
      if (!roots.converged) throw NumericalError("roots: " + roots.message);
      double best = -std::numeric_limits<double>::infinity();
      for (const Root& root : roots.roots) {
        if (std::abs(root.value.imag()) <= tol::kStudyRealRoot * std::abs(root.value)) {
          best = std::max(best, root.value.real());
        }
      }
      if (std::isfinite(best)) {
        cols.Set("inner_real_root_1_s", best);
      } else {
        AddError(&r.error, "inner_real_root: the inner loop has no real closed-loop root");
      }
    } catch (const std::exception& e) {
      AddError(&r.error, std::string("inner_real_root: ") + e.what());
    }
  }
  return r;
}

}  // namespace locus::study
