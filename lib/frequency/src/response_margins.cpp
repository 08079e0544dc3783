// Stability margins of a loop known by its frequency response only
// (ResponseFunction, e.g. a SparseLoop): refined grid, Brent refinement of the crossovers,
// Nyquist winding of 1 + L with the tail rules of response_function.hpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "headline_margins.hpp"
#include "locus/core/detail/brent.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/response_function.hpp"
#include "locus/frequency/tolerances.hpp"
#include "response_grid.hpp"

namespace locus {

using detail::response::Db;
using detail::response::Grid;
using detail::response::kPi;
using detail::response::kRadToDeg;
using detail::response::OriginOrder;
using detail::response::Sample;
using detail::response::UnwrappedPhase;
using detail::response::Wrap;

namespace {

// How far the stated error of a value can turn arg(1 + L) (radians; pi when 1 + L may vanish).
double AngleError(const Sample& x) {
  if (x.error == 0.0) return 0.0;
  const double e = x.error * std::abs(x.l), m = std::abs(1.0 + x.l);
  return e < m ? std::asin(e / m) : kPi;
}

// How far the stated error of a value can move ln|L| (inf when |L| may vanish).
double LogMagnitudeError(const Sample& x) {
  return x.error < 1.0 ? -std::log1p(-x.error) : std::numeric_limits<double>::infinity();
}

bool Tracked(const Sample& a, const Sample& b) {
  return std::max(std::abs(a.l), std::abs(b.l)) > tol::kResponseTrackMagnitude;
}

GainCrossover MakeGain(double w, double phase_rad, bool converged) {
  GainCrossover g;
  g.omega_rad_s = w;
  g.phase_deg = phase_rad * kRadToDeg;
  double pm = std::remainder(phase_rad + kPi, 2.0 * kPi);
  if (pm <= -kPi) pm = kPi;
  g.phase_margin_deg = pm * kRadToDeg;
  const double wrapped = pm >= 0.0 ? pm : pm + 2.0 * kPi;
  g.delay_margin_s = wrapped / w;
  g.converged = converged;
  return g;
}

double LightRatio() {
  return std::pow(10.0, 1.0 / tol::kResponsePointsPerDecade) - 1.0;
}

bool LightlyDamped(Complex p, double lo, double hi) {
  const double wd = std::abs(p.imag()), sigma = std::abs(p.real());
  return wd >= lo && wd <= hi && sigma > 0.0 && sigma < LightRatio() * wd;
}

}  // namespace

std::vector<double> ResponseSearchGrid(double lo, double hi, const std::vector<Complex>& resonant) {
  const double decades = std::log10(hi / lo);
  const int base =
      std::max(16, static_cast<int>(std::ceil(decades * tol::kResponsePointsPerDecade)) + 1);
  std::vector<double> w = Grid::LogSpaced(lo, hi, base);
  const double ratio = LightRatio();
  for (const Complex& p : resonant) {
    if (!LightlyDamped(p, lo, hi)) continue;
    const double wd = std::abs(p.imag());
    w.push_back(wd);
    for (double d = tol::kResonanceSpacing * std::abs(p.real()); d <= ratio * wd; d *= 2.0) {
      if (wd - d > lo) w.push_back(wd - d);
      if (wd + d < hi) w.push_back(wd + d);
    }
  }
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end()), w.end());
  return w;
}

MarginReport Margins(const ResponseFunction& loop, const MarginOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "MarginOptions"}, why);
  MarginReport rep;
  rep.delay_s = loop.Delay();
  auto note = [&](const std::string& n) { rep.notes.push_back(n); };
  note("response-based analysis of " + loop.Description() +
       " (no poles and zeros: crossovers from a refined grid, see response_function.hpp)");
  if (options.pade_order > 0) note("the Pade option is ignored: the response uses the exact delay");
  const bool default_range = !(options.omega_min_rad_s > 0.0);
  if (default_range) {
    rep.range = loop.DefaultRange();
  } else {
    rep.range.lo_rad_s = options.omega_min_rad_s;
    rep.range.hi_rad_s = options.omega_max_rad_s;
    rep.range.rule = "given";
  }
  // The search also covers what the Nyquist count needs: from the bottom of the default range
  // (the low asymptote) to where |L| < 1 is proven.
  const FrequencyRange def = default_range ? rep.range : loop.DefaultRange();
  double lo = std::min(rep.range.lo_rad_s, def.lo_rad_s);
  double hi = std::max(rep.range.hi_rad_s, def.hi_rad_s);
  const bool tail_proven = loop.MagnitudeBoundAbove(hi) < 1.0;
  // Certification: grid points at and around every lightly damped pole whose peak can matter
  // and every lightly damped zero (ResponseSearchGrid).
  const ResonanceSet res = loop.Resonances(lo, hi);
  std::vector<Complex> resonant;
  std::vector<double> peaks;
  int light_poles = 0;
  for (const Complex& z : res.zeros) {
    if (LightlyDamped(z, lo, hi)) resonant.push_back(z);
  }
  const int light_zeros = static_cast<int>(resonant.size());
  std::vector<Complex> candidates;
  for (const Complex& p : res.poles) {
    if (LightlyDamped(p, lo, hi)) {
      candidates.push_back(p);
      peaks.push_back(std::abs(p.imag()));
    }
  }
  light_poles = static_cast<int>(candidates.size());
  const std::vector<Complex> at_peaks =
      peaks.empty() ? std::vector<Complex>() : loop.Evaluate(peaks);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const double mag = std::abs(at_peaks[i]);
    if (!(mag < tol::kResonanceScreenMagnitude)) resonant.push_back(candidates[i]);
  }
  const int sampled_poles = static_cast<int>(resonant.size()) - light_zeros;
  Grid grid(loop, ResponseSearchGrid(lo, hi, resonant));
  const double max_step = tol::kResponseMaxPhaseStepDeg;
  grid.Refine(
      [max_step](const Sample& a, const Sample& b) {
        if (!Tracked(a, b)) return false;
        // An interval with a value beyond its trusted error is not refined: its steps say
        // nothing (the Nyquist count then checks whether the error can matter).
        if (a.error > tol::kResponseTrustedError || b.error > tol::kResponseTrustedError) {
          return false;
        }
        const double dl = std::abs(Wrap(std::arg(b.l) - std::arg(a.l))) * kRadToDeg;
        const double df = std::abs(Wrap(std::arg(1.0 + b.l) - std::arg(1.0 + a.l))) * kRadToDeg;
        return dl > max_step || df > max_step ||
               std::abs(Db(b.l) - Db(a.l)) > tol::kBodeMaxMagnitudeStepDb;
      },
      tol::kResponseMaxPoints);
  // The bottom of the search where the response is not accurate (a pencil beyond double
  // precision far below the loop's dynamics) is left out: the low-frequency rules need values.
  // It starts at the first value from which a whole decade of values is within
  // tol::kResponseTrustedError (the error estimates of an ill-conditioned pencil fluctuate).
  std::size_t first = 0;
  {
    const std::vector<Sample>& g = grid.Samples();
    std::vector<std::size_t> next_bad(g.size() + 1, g.size());  // first untrusted at >= i
    for (std::size_t i = g.size(); i-- > 0;) {
      next_bad[i] = g[i].error > tol::kResponseTrustedError ? i : next_bad[i + 1];
    }
    while (first + 16 < g.size() && next_bad[first] < g.size() &&
           g[next_bad[first]].w <= 10.0 * g[first].w) {
      ++first;
    }
  }
  const std::vector<Sample> s(grid.Samples().begin() + static_cast<std::ptrdiff_t>(first),
                              grid.Samples().end());
  if (first > 0) {
    double worst = 0.0;
    for (std::size_t i = 0; i < first; ++i) worst = std::max(worst, grid.Samples()[i].error);
    note("the search starts at " + locus::Format(s.front().w) + " rad/s, not " + locus::Format(lo) +
         ": the " + std::to_string(first) + " value(s) below have stated relative errors above " +
         locus::Format(tol::kResponseTrustedError) + " (up to " + locus::Format(worst, 3) + ")");
    lo = s.front().w;
  }
  double q_estimate = 0.0;
  const std::optional<int> q = OriginOrder(s, &q_estimate);
  const std::vector<double> phi = UnwrappedPhase(s, q.value_or(0));
  rep.search_lo_rad_s = lo;
  rep.search_hi_rad_s = hi;
  rep.search_intervals = static_cast<int>(s.size()) - 1;

  // Single-frequency evaluations for the refinement.
  auto eval = [&](double w) { return loop.Evaluate({w})[0]; };
  int untracked = 0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const Sample& a = s[i];
    const Sample& b = s[i + 1];
    if (!Tracked(a, b)) {
      ++untracked;
      if (!rep.untracked_rad_s.empty() && rep.untracked_rad_s.back().second == a.w) {
        rep.untracked_rad_s.back().second = b.w;
      } else {
        rep.untracked_rad_s.emplace_back(a.w, b.w);
      }
      continue;
    }
    const double ta = std::log(a.w), tb = std::log(b.w);
    // Phase on this interval, continuous from a.
    auto phase_at = [&](Complex l) { return phi[i] + Wrap(std::arg(l) - std::arg(a.l)); };
    const double ga = std::log(std::abs(a.l)), gb = std::log(std::abs(b.l));
    if ((ga < 0.0) != (gb < 0.0) && std::isfinite(ga) && std::isfinite(gb)) {
      const detail::BrentResult r =
          detail::BrentZero([&](double t) { return std::log(std::abs(eval(std::exp(t)))); }, ta, tb,
                            ga, gb, tol::kCrossoverRelTol);
      const double w = std::exp(r.x);
      GainCrossover g = MakeGain(w, phase_at(eval(w)), r.converged);
      g.direction = gb > ga ? 1 : -1;
      if (w >= rep.range.lo_rad_s && w <= rep.range.hi_rad_s) rep.gain_crossovers.push_back(g);
    }
    // Levels -pi + 2 pi k between phi[i] and phi[i + 1].
    const double p0 = phi[i], p1 = phi[i + 1];
    const double kmin = std::ceil((std::min(p0, p1) + kPi) / (2.0 * kPi));
    const double kmax = std::floor((std::max(p0, p1) + kPi) / (2.0 * kPi));
    for (double k = kmin; k <= kmax; k += 1.0) {
      const double level = -kPi + 2.0 * kPi * k;
      if (p0 == level && i > 0) continue;  // counted on the previous interval
      const detail::BrentResult r =
          detail::BrentZero([&](double t) { return phase_at(eval(std::exp(t))) - level; }, ta, tb,
                            p0 - level, p1 - level, tol::kCrossoverRelTol);
      const double w = std::exp(r.x);
      const Complex l = eval(w);
      PhaseCrossover p;
      p.omega_rad_s = w;
      p.magnitude = std::abs(l);
      p.gain_margin = 1.0 / p.magnitude;
      p.gain_margin_db = -Db(l);
      p.phase_deg = level * kRadToDeg;
      p.direction = p1 > p0 ? 1 : -1;
      p.converged = r.converged;
      if (w >= rep.range.lo_rad_s && w <= rep.range.hi_rad_s) rep.phase_crossovers.push_back(p);
    }
  }
  rep.search_nodes = grid.Evaluations();
  if (untracked > 0) {
    note(std::to_string(untracked) +
         " grid intervals have |L| <= " + locus::Format(tol::kResponseTrackMagnitude) +
         " at both ends: the phase is not tracked there and their phase crossovers (gain "
         "margins above " +
         locus::Format(-20.0 * std::log10(tol::kResponseTrackMagnitude)) +
         " dB) are not listed; the unwrapped phases after them may be off by a multiple of 360 "
         "deg (the margins are not)");
  }
  if (grid.Capped()) {
    note("the grid reached " + std::to_string(tol::kResponseMaxPoints) +
         " points before every step was resolved: crossovers may be missing");
  }
  if (res.certified && !grid.Capped()) {
    rep.grid_certification =
        "certified: " + res.method + "; " + std::to_string(light_poles) +
        " lightly damped pole(s) in the band, " + std::to_string(sampled_poles) +
        " with |L| >= " + locus::Format(tol::kResonanceScreenMagnitude) +
        " at their peak sampled at spacing " + locus::Format(tol::kResonanceSpacing) +
        " |Re p| around |Im p| (the others peak below that), " + std::to_string(light_zeros) +
        " lightly damped zero(s) sampled likewise";
    note("grid " + rep.grid_certification);
  } else {
    rep.grid_certification =
        "not certified: " + (grid.Capped() ? std::string("the grid was capped") : res.method);
    note("grid " + rep.grid_certification +
         "; assumption: no resonance peak narrower than the final grid spacing rises to |L| >= 1 "
         "between grid points (the grid is refined where |L| > " +
         locus::Format(tol::kResponseTrackMagnitude) + " until steps are below " +
         locus::Format(max_step) + " deg and " + locus::Format(tol::kBodeMaxMagnitudeStepDb) +
         " dB)");
  }

  // Headline margins (MATLAB margin's choice).
  detail::ChooseHeadlineMargins(&rep);
  if (rep.gain_crossovers.empty()) {
    note("no gain crossover in the range: the phase and delay margins are infinite");
  }
  if (rep.phase_crossovers.empty()) note("no phase crossover listed: the gain margin is infinite");
  if (loop.Delay() > 0.0) {
    note("the delay gives infinitely many phase crossovers: " +
         std::to_string(rep.phase_crossovers.size()) + " listed up to " +
         locus::Format(rep.range.hi_rad_s) + " rad/s");
  }

  // Nyquist: winding of F = 1 + L (degrees) over 0+ .. inf, doubled, plus the indentation.
  NyquistCount& ny = rep.nyquist;
  ny.applied = true;
  const PoleFacts facts = loop.OpenLoopPoles();
  std::string undecided;
  double min_f = std::numeric_limits<double>::infinity();
  double winding = 0.0;
  // The values' stated errors (EvaluateWithError): the count is a sum of principal steps of
  // arg(1 + L) closed by the limits at both ends, so the values enter only through which branch
  // each step and each limit takes. It is proven when every branch is certain for every value
  // within its error: |step| + doubt(a) + doubt(b) < pi.
  std::string inaccurate;
  double worst_doubt = 0.0, worst_error = 0.0, worst_error_w = 0.0;
  bool errors_stated = false;
  // A value's doubt, capped where the model bounds |L| below 1 (MagnitudeBoundAbove): the true
  // 1 + L then lies within asin(bound) of the real axis, whatever the value (a chain's response
  // far above its band underflows to 0, and its refinement has no estimate).
  std::vector<double> doubt(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Sample& x = s[i];
    if (x.error > 0.0) errors_stated = true;
    if (!(x.error <= worst_error)) worst_error = x.error, worst_error_w = x.w;
    double d = AngleError(x);
    if (d > 1e-9) {
      const double bound = loop.MagnitudeBoundAbove(x.w);
      if (bound < 1.0) d = std::min(d, std::asin(bound) + std::abs(std::arg(1.0 + x.l)));
    }
    doubt[i] = d;
    worst_doubt = std::max(worst_doubt, d);
  }
  auto not_accurate = [&](const Sample& x, const std::string& what) {
    if (!inaccurate.empty()) return;
    inaccurate = "the response at " + locus::Format(x.w) + " rad/s (estimated relative error " +
                 locus::Format(x.error, 3) + ") is not accurate enough to fix " + what;
  };
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double step = Wrap(std::arg(1.0 + s[i + 1].l) - std::arg(1.0 + s[i].l));
    if (Tracked(s[i], s[i + 1]) && std::abs(step) * kRadToDeg > max_step) {
      undecided = "the Nyquist curve passes too close to -1 near " + locus::Format(s[i].w) +
                  " rad/s to resolve its winding";
    }
    const double da = doubt[i], db = doubt[i + 1];
    if (std::abs(step) + da + db >= kPi) {
      not_accurate(da >= db ? s[i] : s[i + 1], "the winding of 1 + L there");
    }
    winding += step;
    min_f = std::min(min_f, std::abs(1.0 + s[i].l));
  }
  if (!q) {
    undecided = "the low-frequency slope of |L| (" + locus::Format(-q_estimate) +
                " per decade of w, in powers) is not an integer at " + locus::Format(lo) +
                " rad/s: the origin behaviour is not known";
  } else if (std::abs(q_estimate - *q) +
                 (LogMagnitudeError(s[0]) + LogMagnitudeError(s[1])) / std::log(s[1].w / s[0].w) >
             tol::kResponseOriginSlope) {
    not_accurate(s[0].error >= s[1].error ? s[0] : s[1], "the low-frequency slope of |L|");
  }
  const int qq = q.value_or(0);
  const double f0 = std::arg(1.0 + s.front().l);
  const double base_angle = qq > 0 ? -qq * kPi / 2.0 : 0.0;
  const double period = qq > 0 ? kPi : (qq == 0 ? kPi : 2.0 * kPi);
  const double f0_limit = base_angle + period * std::round((f0 - base_angle) / period);
  if (std::abs(f0 - f0_limit) <= kPi / 6.0 &&
      std::abs(f0 - f0_limit) + doubt.front() > period / 2.0) {
    not_accurate(s.front(), "the low-frequency limit of arg(1 + L)");
  }
  if (undecided.empty() && std::abs(f0 - f0_limit) > kPi / 6.0) {
    undecided = "arg(1 + L) at " + locus::Format(lo) +
                " rad/s is not near its low-frequency limit: widen the range downwards";
  }
  const double low = f0 - f0_limit;
  const double indentation = qq > 0 ? -qq * kPi : 0.0;
  double high = 0.0;
  if (!tail_proven) {
    if (undecided.empty()) {
      undecided = "no bound proves |L| < 1 above " + locus::Format(hi) +
                  " rad/s: the rest of the Nyquist curve is not known";
    }
  } else if (loop.Delay() == 0.0 || loop.HighFrequencyGain() == 0.0) {
    high = Wrap(std::arg(1.0 + loop.HighFrequencyGain()) - std::arg(1.0 + s.back().l));
    if (std::abs(high) + doubt.back() >= kPi) {
      not_accurate(s.back(), "the high-frequency end of the winding");
    }
  }
  if (undecided.empty() && !inaccurate.empty()) undecided = inaccurate;
  if (undecided.empty() && grid.Capped()) undecided = "the grid was capped";
  const double total = 2.0 * (low + winding + high) + indentation;
  const double turns = -total / (2.0 * kPi);  // clockwise encirclements of -1
  if (undecided.empty() && std::abs(turns - std::round(turns)) > 0.05) {
    undecided = "the winding " + locus::Format(turns) + " turns is not an integer";
  }
  if (undecided.empty() && min_f <= 1e-9) {
    undecided = "1 + L(jw) vanishes on the grid: a closed-loop pole on the j omega axis";
  }
  if (undecided.empty() && facts.nonzero_axis_poles.value_or(false)) {
    undecided = "open-loop poles on the j omega axis at w != 0 (" + facts.source +
                "): the indentations there are not handled by the response-based count";
  }
  ny.detail = "winding of 1 + L: 2 x (" + locus::Format(low * kRadToDeg, 4) +
              " below the range + " + locus::Format(winding * kRadToDeg, 6) + " on the grid + " +
              locus::Format(high * kRadToDeg, 4) + " above) " +
              (qq > 0 ? "- " + std::to_string(qq) + " x 180 (poles at s = 0) " : "") + "deg";
  if (undecided.empty()) {
    const int n = static_cast<int>(std::round(turns));
    ny.clockwise_encirclements = n;
    if (facts.rhp_poles) {
      ny.open_loop_rhp_poles = *facts.rhp_poles;
      ny.closed_loop_rhp_poles = n + *facts.rhp_poles;
      ny.stable = *ny.closed_loop_rhp_poles == 0;
      ny.detail += "; N = " + std::to_string(n) + ", P = " + std::to_string(*facts.rhp_poles) +
                   " (" + facts.source +
                   "), Z = N + P = " + std::to_string(*ny.closed_loop_rhp_poles);
      if (!*ny.stable) {
        ny.reason = std::to_string(*ny.closed_loop_rhp_poles) +
                    " closed-loop pole(s) in the right half-plane";
      }
    } else {
      ny.reason = "N = " + std::to_string(n) + " but P is unknown: " + facts.source;
    }
  } else {
    ny.reason = undecided;
  }
  rep.closed_loop_stable = ny.stable;
  if (!ny.stable.has_value()) note("closed-loop stability undecided: " + ny.reason);
  rep.closed_loop_poles.computed = false;
  rep.closed_loop_poles.reason =
      "not computed for a response-based loop (ClosedLoopPolesNear gives the poles nearest a "
      "point)";
  if (rep.closed_loop_stable.has_value() && !*rep.closed_loop_stable &&
      !rep.gain_crossovers.empty()) {
    note(
        "the closed loop is not stable: the delay margins are the delays at which a crossover "
        "reaches -1 (MATLAB's definition), not margins to instability");
  }
  if (const std::string accuracy = loop.AccuracyNote(); !accuracy.empty()) {
    note(accuracy);
    if (errors_stated && inaccurate.empty()) {
      note("the Nyquist count does not depend on those errors: the largest on its grid, " +
           locus::Format(worst_error, 3) + " at " + locus::Format(worst_error_w) +
           " rad/s, turns arg(1 + L) by at most " + locus::Format(worst_doubt * kRadToDeg, 3) +
           " deg at any grid value (where the model bounds |L| below 1, by that bound), and no "
           "step of the winding changes its branch within them");
    }
  }
  return rep;
}

}  // namespace locus
