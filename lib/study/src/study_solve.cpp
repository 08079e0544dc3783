// Inverse questions: the parameter value that meets a target measure (study.hpp, Solve).
#include <cmath>
#include <limits>

#include "locus/core/detail/brent.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/study/study.hpp"
#include "locus/study/tolerances.hpp"

namespace locus::study {

bool SolveOptions::IsValid(std::string* why) const {
  // A relative tolerance below a few ulps cannot be met in double precision: the bracket's
  // points are 2.2e-16 apart relative to their size.
  const double floor = 4.0 * std::numeric_limits<double>::epsilon();
  if ((relative_tolerance > 0.0 && relative_tolerance < floor) ||
      (residual_tolerance > 0.0 && residual_tolerance < floor)) {
    if (why) *why = "a relative tolerance below 4 eps (8.9e-16) cannot be met in double precision";
    return false;
  }
  if (!(relative_tolerance < 1e-2) || !(residual_tolerance < 1.0)) {
    if (why) *why = "relative_tolerance must be < 1e-2 and residual_tolerance < 1";
    return false;
  }
  if (max_evaluations > 100000) {
    if (why) *why = "max_evaluations must be at most 100000";
    return false;
  }
  return measure.IsValid(why);
}

SolveResult Solve(const StudyTarget& target, const std::string& parameter,
                  const std::string& measure, double target_value,
                  std::optional<std::pair<double, double>> bracket, const Parameters& fixed,
                  const SolveOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "solve options"}, why);
  if (!std::isfinite(target_value)) {
    throw InputError({.input = "--such-that", .key = measure}, "the target value must be finite");
  }
  // The measure: one numeric column.
  const std::vector<std::string> measures =
      ParseMeasureList(measure, target.IsPilot(), "--such-that");
  const std::vector<std::string> columns = MeasureColumns(measures);
  std::size_t column = columns.size();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] == measure) column = c;
  }
  if (column == columns.size()) {
    if (columns.size() != 1) {
      throw InputError({.input = "--such-that", .key = measure},
                       "the measure '" + measure + "' has several columns; name one of them");
    }
    column = 0;
  }
  if (IsBooleanColumn(columns[column])) {
    throw InputError({.input = "--such-that", .key = measure},
                     "'" + measure + "' is true/false, not a number to solve for");
  }
  {
    Parameters probe = fixed;
    const std::optional<double> nominal = target.NominalValue(parameter);
    probe[parameter] = bracket ? bracket->first : nominal.value_or(1.0);
    target.CheckParameters(probe);
  }
  if (target.IsSparse() && options.measure.pade_order > 0) {
    throw InputError({.input = "--delay", .text = target.Spec()},
                     "a sparse state-space model keeps its delay exact: --delay pade:N does not "
                     "apply");
  }

  SolveResult r;
  r.parameter = parameter;
  r.measure = columns[column];
  r.target = target_value;
  int evaluations = 0;
  std::string last_error;
  const auto f = [&](double x) {
    Parameters values = fixed;
    values[parameter] = x;
    ++evaluations;
    const PointResult p = EvaluatePoint(target, measures, values, options.measure);
    const double v = p.values[column];
    last_error = p.error;
    if (std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
    return v - target_value;
  };
  const auto undefined = [&](double x) {
    return r.measure + " is undefined at " + parameter + " = " + locus::Format(x, 17) +
           (last_error.empty() ? "" : " (" + last_error + ")");
  };

  double lo = 0.0, hi = 0.0, f_lo = 0.0, f_hi = 0.0;
  if (bracket) {
    lo = bracket->first;
    hi = bracket->second;
    const InputLocation where{.input = "--bracket",
                              .text = locus::Format(lo) + ":" + locus::Format(hi)};
    f_lo = f(lo);
    if (std::isnan(f_lo)) throw InputError(where, undefined(lo));
    f_hi = f(hi);
    if (std::isnan(f_hi)) throw InputError(where, undefined(hi));
    if ((f_lo > 0.0) == (f_hi > 0.0) && f_lo != 0.0 && f_hi != 0.0) {
      throw InputError(where, "does not bracket a root: " + r.measure + " - " +
                                  locus::Format(target_value) + " is " + locus::Format(f_lo) +
                                  " at " + parameter + " = " + locus::Format(lo) + " and " +
                                  locus::Format(f_hi) + " at " + locus::Format(hi) +
                                  " (same sign); give a bracket where the sign changes");
    }
  } else {
    const std::optional<double> nominal = target.NominalValue(parameter);
    if (!nominal || !(*nominal > 0.0)) {
      throw InputError({.input = "--bracket", .key = parameter},
                       "the parameter '" + parameter +
                           "' has no positive nominal value to search around: give "
                           "--bracket LO:HI");
    }
    r.bracket_automatic = true;
    // Outward from the nominal value on v 2^(+-k), nearest sign change first.
    const double v = *nominal;
    const double f_v = f(v);
    double below = v, f_below = f_v, above = v, f_above = f_v;
    bool found = false;
    for (int k = 1; k <= tol::kStudySolveBracketDoublings && !found; ++k) {
      const double a = v * std::pow(2.0, k);
      const double f_a = f(a);
      if (!std::isnan(f_a) && !std::isnan(f_above) && (f_a > 0.0) != (f_above > 0.0)) {
        lo = above, f_lo = f_above, hi = a, f_hi = f_a, found = true;
        break;
      }
      above = a, f_above = f_a;
      const double b = v * std::pow(2.0, -k);
      const double f_b = f(b);
      if (!std::isnan(f_b) && !std::isnan(f_below) && (f_b > 0.0) != (f_below > 0.0)) {
        lo = b, f_lo = f_b, hi = below, f_hi = f_below, found = true;
        break;
      }
      below = b, f_below = f_b;
    }
    if (!found) {
      throw InputError({.input = "--bracket", .key = parameter},
                       "no sign change of " + r.measure + " - " + locus::Format(target_value) +
                           " found for " + parameter + " from " + locus::Format(below) + " to " +
                           locus::Format(above) + " around its nominal " + locus::Format(v) +
                           ": give --bracket LO:HI");
    }
  }
  r.bracket_lo = lo;
  r.bracket_hi = hi;
  r.residual_lo = f_lo;
  r.residual_hi = f_hi;
  const double rel =
      options.relative_tolerance > 0.0 ? options.relative_tolerance : tol::kStudySolveRelTol;
  r.tolerance = rel * std::max(std::abs(lo), std::abs(hi));
  r.residual_tolerance =
      (options.residual_tolerance > 0.0 ? options.residual_tolerance : tol::kStudySolveResidual) *
      std::max(1.0, std::abs(target_value));
  const int max_evaluations =
      options.max_evaluations > 0 ? options.max_evaluations : tol::kStudySolveMaxEvaluations;

  bool saw_nan = false;
  double nan_at = 0.0;
  std::string nan_error;
  const auto g = [&](double x) {
    const double y = f(x);
    if (std::isnan(y) && !saw_nan) {
      saw_nan = true;
      nan_at = x;
      nan_error = undefined(x);
    }
    return std::isnan(y) ? 0.0 : y;  // stops Brent at once; reported below
  };
  const detail::BrentResult b =
      detail::BrentZero(g, lo, hi, f_lo, f_hi, r.tolerance, max_evaluations);
  if (saw_nan) throw NumericalError("solve: " + nan_error);
  r.evaluations = evaluations;
  r.iterations = b.evaluations;
  if (!b.converged) {
    throw NumericalError(
        "solve: Brent's method did not converge in " + std::to_string(max_evaluations) +
        " evaluations (bracket " + locus::Format(lo) + ":" + locus::Format(hi) + ", last " +
        parameter + " = " + locus::Format(b.x, 17) + ", residual " + locus::Format(b.fx) + ")");
  }
  r.value = b.x;
  r.residual = b.fx;
  r.measure_value = target_value + b.fx;
  if (!(std::abs(r.residual) <= r.residual_tolerance)) {
    throw NumericalError(
        "solve: the bracket closed on " + parameter + " = " + locus::Format(b.x, 17) + " where " +
        r.measure + " - " + locus::Format(target_value) + " = " + locus::Format(b.fx) +
        ", larger than the residual tolerance " + locus::Format(r.residual_tolerance) +
        ": the measure jumps there (a crossover appears or vanishes), it does "
        "not pass through the target");
  }
  Parameters values = fixed;
  values[parameter] = r.value;
  r.assumptions = target.Build(values).assumptions;
  return r;
}

}  // namespace locus::study
