// Margins, Nyquist count and closed-loop peaks of frequency-response data on its interpolant
// (frd.hpp states the method, the error and the requirements of the stability verdict).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "headline_margins.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/frd.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

double WrapRad(double x) {
  double r = std::remainder(x, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

// The interpolant on interval i at t in [0, 1] (t = 1 is the next point exactly).
struct Interval {
  double w0, w1, m0, m1, p0, p1;
  double Omega(double t) const {
    if (t <= 0.0) return w0;
    if (t >= 1.0) return w1;
    return w0 * std::exp(t * std::log(w1 / w0));
  }
  double Db(double t) const { return t >= 1.0 ? m1 : m0 + t * (m1 - m0); }
  double Deg(double t) const { return t >= 1.0 ? p1 : p0 + t * (p1 - p0); }
  Complex L(double t) const { return std::polar(std::pow(10.0, Db(t) / 20.0), Deg(t) * kDegToRad); }
};

Interval IntervalOf(const FrequencyResponseData& d, std::size_t i) {
  return {d.omega_rad_s[i],      d.omega_rad_s[i + 1], d.magnitude_db[i],
          d.magnitude_db[i + 1], d.phase_deg[i],       d.phase_deg[i + 1]};
}

GainCrossover MakeGain(double w, double phase_deg, int direction) {
  GainCrossover g;
  g.omega_rad_s = w;
  g.phase_deg = phase_deg;
  double pm = std::remainder(phase_deg + 180.0, 360.0);
  if (pm <= -180.0) pm = 180.0;
  g.phase_margin_deg = pm;
  g.delay_margin_s = (pm >= 0.0 ? pm : pm + 360.0) * kDegToRad / w;
  g.direction = direction;
  g.rel_error_bound = kInf;  // the interpolation error depends on the unknown curvature of L
  return g;
}

PhaseCrossover MakePhase(double w, double db, double level_deg, int direction) {
  PhaseCrossover p;
  p.omega_rad_s = w;
  p.magnitude = std::pow(10.0, db / 20.0);
  p.gain_margin = 1.0 / p.magnitude;
  p.gain_margin_db = -db;
  p.phase_deg = level_deg;
  p.direction = direction;
  p.rel_error_bound = kInf;
  return p;
}

int Sign(double x) {
  return (x > 0.0) - (x < 0.0);
}

// Every crossover of the interpolant, ascending.
void FindCrossovers(const FrequencyResponseData& d, std::vector<GainCrossover>* gains,
                    std::vector<PhaseCrossover>* phases) {
  for (std::size_t i = 0; i + 1 < d.Size(); ++i) {
    const Interval v = IntervalOf(d, i);
    // Gain: dB = 0; a point exactly at 0 dB belongs to the interval that ends there (the first
    // point to the first interval).
    if (i == 0 && v.m0 == 0.0) gains->push_back(MakeGain(v.w0, v.p0, Sign(v.m1 - v.m0)));
    if ((v.m0 < 0.0 && v.m1 >= 0.0) || (v.m0 > 0.0 && v.m1 <= 0.0)) {
      const double t = v.m1 == 0.0 ? 1.0 : v.m0 / (v.m0 - v.m1);
      gains->push_back(MakeGain(v.Omega(t), v.Deg(t), Sign(v.m1 - v.m0)));
    }
    // Phase: levels -180 + 360 k between p0 and p1 (a level at p0 belongs to the previous
    // interval, except for the first point).
    const double lo = std::min(v.p0, v.p1), hi = std::max(v.p0, v.p1);
    const double kmin = std::ceil((lo + 180.0) / 360.0), kmax = std::floor((hi + 180.0) / 360.0);
    std::vector<PhaseCrossover> here;
    for (double k = kmin; k <= kmax; k += 1.0) {
      const double level = -180.0 + 360.0 * k;
      if (level == v.p0) {
        if (i == 0) here.push_back(MakePhase(v.w0, v.m0, level, Sign(v.p1 - v.p0)));
        continue;
      }
      const double t = level == v.p1 ? 1.0 : (level - v.p0) / (v.p1 - v.p0);
      here.push_back(MakePhase(v.Omega(t), v.Db(t), level, Sign(v.p1 - v.p0)));
    }
    if (v.p1 < v.p0) std::reverse(here.begin(), here.end());  // ascending in w
    phases->insert(phases->end(), here.begin(), here.end());
  }
}

// The winding of 1 + L over interval v (radians), bisecting in t while a step of arg(1 + L)
// exceeds tol::kFrdMaxWindingStepDeg; *resolved false when kFrdMaxBisections do not suffice.
double Winding(const Interval& v, double t0, Complex f0, double t1, Complex f1, int depth,
               double* min_f, bool* resolved) {
  const double step = WrapRad(std::arg(f1) - std::arg(f0));
  if (std::abs(step) <= tol::kFrdMaxWindingStepDeg * kDegToRad) return step;
  if (depth >= tol::kFrdMaxBisections) {
    *resolved = false;
    return step;
  }
  const double tm = 0.5 * (t0 + t1);
  const Complex fm = 1.0 + v.L(tm);
  *min_f = std::min(*min_f, std::abs(fm));
  return Winding(v, t0, f0, tm, fm, depth + 1, min_f, resolved) +
         Winding(v, tm, fm, t1, f1, depth + 1, min_f, resolved);
}

// The Nyquist count of frd.hpp into rep->nyquist (and notes).
void CountEncirclements(const FrequencyResponseData& d, MarginReport* rep) {
  NyquistCount& ny = rep->nyquist;
  ny.applied = true;
  const std::size_t n = d.Size();
  std::string undecided;
  // The low end.
  const double decades = std::log10(d.omega_rad_s[1] / d.omega_rad_s[0]);
  const double slope = (d.magnitude_db[1] - d.magnitude_db[0]) / (20.0 * decades);
  const double q_estimate = -slope;
  const double qr = std::round(q_estimate);
  const int q = static_cast<int>(std::max(0.0, qr));
  if (std::abs(q_estimate - qr) > tol::kFrdLowSlope || qr < 0.0) {
    undecided = "the low end is not settled: |L| changes by " + locus::Format(20.0 * slope, 4) +
                " dB/decade over the two lowest points (need -20 q dB/decade, q = 0, 1, 2, ..., "
                "within " +
                locus::Format(20.0 * tol::kFrdLowSlope) + "): extend the data downwards";
  } else {
    const double dev = std::remainder(d.phase_deg[0] + 90.0 * q, 180.0);
    if (std::abs(dev) > tol::kFrdLowPhaseDeg) {
      undecided = "the low end is not settled: the phase at the lowest point, " +
                  locus::Format(d.phase_deg[0], 6) + " deg, is not within " +
                  locus::Format(tol::kFrdLowPhaseDeg) + " deg of " + locus::Format(-90.0 * q) +
                  " deg (mod 180) for the slope of " + std::to_string(q) +
                  " pole(s) at s = 0: extend the data downwards";
    }
  }
  const Complex f_first = 1.0 + d.response[0];
  const double f0 = std::arg(f_first);
  const double base_angle = q > 0 ? -q * kPi / 2.0 : 0.0;
  const double f0_limit = base_angle + kPi * std::round((f0 - base_angle) / kPi);
  if (undecided.empty() && std::abs(f0 - f0_limit) > kPi / 6.0) {
    undecided =
        "arg(1 + L) at the lowest point is not within 30 deg of its limit as w -> 0: "
        "extend the data downwards";
  }
  // The high end.
  const double top_db = d.magnitude_db[n - 1];
  if (undecided.empty() && top_db >= 0.0) {
    undecided = "the data end at " + locus::Format(top_db, 6) + " dB (|L| >= 1) at " +
                locus::Format(d.omega_rad_s[n - 1]) +
                " rad/s: the rest of the Nyquist curve is not known (extend the data until |L| < "
                "1 and falling)";
  } else if (undecided.empty() && top_db > d.magnitude_db[n - 2]) {
    undecided = "|L| still rises at the highest point (" + locus::Format(top_db, 6) + " dB at " +
                locus::Format(d.omega_rad_s[n - 1]) +
                " rad/s): the rest of the Nyquist curve is not known";
  }
  // The winding along the interpolant.
  double winding = 0.0;
  double min_f = std::abs(f_first);
  bool resolved = true;
  double unresolved_at = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Interval v = IntervalOf(d, i);
    const Complex fa = 1.0 + d.response[i], fb = 1.0 + d.response[i + 1];
    min_f = std::min(min_f, std::abs(fb));
    bool ok = true;
    winding += Winding(v, 0.0, fa, 1.0, fb, 0, &min_f, &ok);
    if (!ok && resolved) {
      resolved = false;
      unresolved_at = v.w0;
    }
  }
  if (undecided.empty() && !resolved) {
    undecided = "the interpolated Nyquist curve passes too close to -1 near " +
                locus::Format(unresolved_at) + " rad/s to resolve its winding";
  }
  if (undecided.empty() && min_f <= tol::kStabilityBoundary) {
    undecided = "1 + L vanishes on the interpolated data: a closed-loop pole on the j omega axis";
  }
  const double low = f0 - f0_limit;
  const double high = -std::arg(1.0 + d.response[n - 1]);
  const double total = 2.0 * (low + winding + high) - q * kPi;
  const double turns = -total / (2.0 * kPi);
  if (undecided.empty() && std::abs(turns - std::round(turns)) > 0.05) {
    undecided = "the winding " + locus::Format(turns) + " turns is not an integer";
  }
  ny.detail = "winding of 1 + L on the interpolated data: 2 x (" +
              locus::Format(low / kDegToRad, 4) + " below the data + " +
              locus::Format(winding / kDegToRad, 6) + " on the data + " +
              locus::Format(high / kDegToRad, 4) + " above, to L = 0) " +
              (q > 0 ? "- " + std::to_string(q) + " x 180 (poles at s = 0) " : "") + "deg";
  if (!undecided.empty()) {
    ny.reason = undecided;
    return;
  }
  const int encirclements = static_cast<int>(std::round(turns));
  ny.clockwise_encirclements = encirclements;
  rep->notes.push_back("the Nyquist count assumes " + std::to_string(q) +
                       " pole(s) at s = 0 (the slope and phase at the lowest point) and |L| < 1 "
                       "above " +
                       locus::Format(d.omega_rad_s[n - 1]) + " rad/s (the data end at " +
                       locus::Format(top_db, 6) + " dB and falling)");
  if (!d.open_loop_rhp_poles) {
    ny.reason = "N = " + std::to_string(encirclements) +
                " but P, the open-loop poles in the right half-plane, is not known from data: "
                "give --open-loop-rhp-poles P (open_loop_rhp_poles in a scenario)";
    return;
  }
  const int p = *d.open_loop_rhp_poles;
  ny.open_loop_rhp_poles = p;
  const int z = encirclements + p;
  ny.detail += "; N = " + std::to_string(encirclements) + ", P = " + std::to_string(p) +
               " (stated), Z = N + P = " + std::to_string(z);
  if (z < 0) {
    ny.reason = "Z = N + P = " + std::to_string(z) +
                " < 0: the stated P and the data contradict each other";
    return;
  }
  ny.closed_loop_rhp_poles = z;
  ny.stable = z == 0;
  if (z > 0) ny.reason = std::to_string(z) + " closed-loop pole(s) in the right half-plane";
}

// The largest of f over the interpolant: samples, then golden-section search in u = i + t.
struct PeakResult {
  double value = -kInf;
  double omega = std::numeric_limits<double>::quiet_NaN();
  std::string where;
  int samples = 0;
};

PeakResult LargestOver(const FrequencyResponseData& d, const std::function<double(Complex)>& f) {
  const std::size_t n = d.Size();
  const int k_per = tol::kFrdPeakSamplesPerInterval;
  auto at = [&](double u) {
    std::size_t i = static_cast<std::size_t>(std::floor(u));
    if (i > n - 2) i = n - 2;
    return std::make_pair(IntervalOf(d, i), u - static_cast<double>(i));
  };
  PeakResult r;
  double best_u = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Interval v = IntervalOf(d, i);
    for (int k = i == 0 ? 0 : 1; k <= k_per; ++k) {
      const double t = static_cast<double>(k) / k_per;
      const double value = f(v.L(t));
      ++r.samples;
      if (value > r.value) {
        r.value = value;
        best_u = static_cast<double>(i) + t;
      }
    }
  }
  const double umax = static_cast<double>(n - 1);
  double a = std::max(0.0, best_u - 1.0 / k_per), b = std::min(umax, best_u + 1.0 / k_per);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  auto value_at = [&](double u) {
    const auto [v, t] = at(u);
    return f(v.L(t));
  };
  double c = b - g * (b - a), e = a + g * (b - a);
  double fc = value_at(c), fe = value_at(e);
  for (int it = 0; it < 200 && b - a > 1e-15 * std::max(1.0, umax); ++it) {
    if (fc >= fe) {
      b = e;
      e = c;
      fe = fc;
      c = b - g * (b - a);
      fc = value_at(c);
    } else {
      a = c;
      c = e;
      fc = fe;
      e = a + g * (b - a);
      fe = value_at(e);
    }
  }
  const double u = fc >= fe ? c : e;
  const double fu = std::max(fc, fe);
  if (fu > r.value) {
    r.value = fu;
    best_u = u;
  }
  const auto [v, t] = at(best_u);
  r.omega = v.Omega(t);
  r.where = best_u <= 0.0 ? "range_low" : (best_u >= umax ? "range_high" : "interior");
  return r;
}

FrequencyPeak ToPeak(const PeakResult& r) {
  FrequencyPeak p;
  p.value = r.value;
  p.omega_rad_s = r.omega;
  p.where = r.where;
  return p;
}

}  // namespace

MarginReport FrdMargins(const FrequencyResponseData& d, const FrdMarginOptions& o) {
  const std::string why = FrdProblem(d);
  if (!why.empty()) throw InputError({.input = d.name}, why);
  MarginReport rep;
  rep.delay_model = "data";
  rep.delay_s = 0.0;
  const double w0 = d.omega_rad_s.front(), w1 = d.omega_rad_s.back();
  rep.range.lo_rad_s = w0;
  rep.range.hi_rad_s = w1;
  rep.range.rule = "the data: " + std::to_string(d.Size()) + " points of " + d.name;
  rep.range.certified = false;
  if (o.omega_min_rad_s > 0.0 || o.omega_max_rad_s > 0.0) {
    if (!(o.omega_min_rad_s < o.omega_max_rad_s) || o.omega_max_rad_s < w0 ||
        o.omega_min_rad_s > w1) {
      throw InputError(
          {.input = "--range",
           .text = locus::Format(o.omega_min_rad_s) + ":" + locus::Format(o.omega_max_rad_s)},
          "outside the data: they span " + locus::Format(w0) + " to " + locus::Format(w1) +
              " rad/s");
    }
    rep.range.lo_rad_s = std::max(w0, o.omega_min_rad_s);
    rep.range.hi_rad_s = std::min(w1, o.omega_max_rad_s);
    rep.range.rule = "given, inside " + rep.range.rule;
  }
  rep.search_lo_rad_s = w0;
  rep.search_hi_rad_s = w1;
  rep.search_nodes = static_cast<int>(d.Size());
  rep.search_intervals = static_cast<int>(d.Size()) - 1;
  rep.notes.push_back(
      "interpolated FRD: crossovers of the interpolant through the given points (magnitude in dB "
      "and unwrapped phase linear in ln w between neighbours); no model is fitted, nothing is "
      "extrapolated beyond " +
      locus::Format(w0) + " .. " + locus::Format(w1) + " rad/s");
  std::vector<GainCrossover> gains;
  std::vector<PhaseCrossover> phases;
  FindCrossovers(d, &gains, &phases);
  for (const GainCrossover& g : gains) {
    if (g.omega_rad_s >= rep.range.lo_rad_s && g.omega_rad_s <= rep.range.hi_rad_s) {
      rep.gain_crossovers.push_back(g);
    }
  }
  for (const PhaseCrossover& p : phases) {
    if (p.omega_rad_s >= rep.range.lo_rad_s && p.omega_rad_s <= rep.range.hi_rad_s) {
      rep.phase_crossovers.push_back(p);
    }
  }
  if (!rep.gain_crossovers.empty() || !rep.phase_crossovers.empty()) {
    rep.crossover_rel_error_bound = kInf;
    rep.crossover_accuracy_met = false;
    rep.notes.push_back(
        "the interpolation error of a crossover is (h^2/8) max|f''|/|f'| in ln w (h the log "
        "spacing of the data, f the dB or phase curve): it depends on the curvature of the true "
        "response between the points, which data do not give");
  }
  detail::ChooseHeadlineMargins(&rep);
  if (rep.gain_crossovers.empty()) {
    rep.notes.push_back(
        "no gain crossover in the data: the phase and delay margins are infinite as far as the "
        "data show");
  }
  if (rep.phase_crossovers.empty()) {
    rep.notes.push_back(
        "no phase crossover in the data: the gain margin is infinite as far as the data show");
  }
  CountEncirclements(d, &rep);
  rep.closed_loop_stable = rep.nyquist.stable;
  if (!rep.closed_loop_stable.has_value()) {
    rep.notes.push_back("closed-loop stability undecided: " + rep.nyquist.reason);
  }
  rep.closed_loop_poles.computed = false;
  rep.closed_loop_poles.reason = "frequency-response data have no poles";
  return rep;
}

std::pair<ClosedLoopFrequencyReport, DiskMarginReport> FrdClosedLoop(
    const FrequencyResponseData& d, double skew, std::optional<bool> closed_loop_stable) {
  const std::string why = FrdProblem(d);
  if (!why.empty()) throw InputError({.input = d.name}, why);
  if (!std::isfinite(skew)) throw InputError({.input = "--skew"}, "the skew must be finite");
  ClosedLoopFrequencyReport c;
  c.range.lo_rad_s = d.omega_rad_s.front();
  c.range.hi_rad_s = d.omega_rad_s.back();
  c.range.rule = "the data";
  c.closed_loop_stable = closed_loop_stable;
  const PeakResult s = LargestOver(d, [](Complex l) { return 1.0 / std::abs(1.0 + l); });
  const PeakResult t = LargestOver(d, [](Complex l) { return std::abs(l / (1.0 + l)); });
  const double shift = (skew - 1.0) / 2.0;
  const PeakResult disk =
      LargestOver(d, [shift](Complex l) { return std::abs(1.0 / (1.0 + l) + shift); });
  c.grid_points = s.samples;
  c.sensitivity = ToPeak(s);
  c.complementary = ToPeak(t);
  c.stability_margin = 1.0 / s.value;
  c.stability_margin_omega_rad_s = s.omega;
  c.notes.push_back("peaks of the interpolated FRD (" +
                    std::to_string(tol::kFrdPeakSamplesPerInterval) +
                    " samples per interval, refined by golden-section search); a peak at the "
                    "first or last point may lie beyond the data");
  c.notes.push_back("bandwidth and DC gains not computed: they need L(0), and the data start at " +
                    locus::Format(d.omega_rad_s.front()) + " rad/s");
  if (!closed_loop_stable.has_value()) {
    c.notes.push_back(
        "closed-loop stability undecided: Ms, Mt and the disk margin are robustness measures "
        "only if the closed loop is stable");
  } else if (!*closed_loop_stable) {
    c.notes.push_back(
        "the closed loop is not stable: Ms and Mt are peaks on the j omega axis, not robustness "
        "measures");
  }
  DiskMarginReport dm;
  dm.skew = skew;
  dm.range = c.range;
  dm.closed_loop_stable = closed_loop_stable;
  for (std::size_t i = 0; i < d.Size(); ++i) {
    dm.curve_omega_rad_s.push_back(d.omega_rad_s[i]);
    dm.curve.push_back(
        DiskMarginFromAlpha(1.0 / std::abs(1.0 / (1.0 + d.response[i]) + shift), skew));
  }
  if (closed_loop_stable.has_value() && !*closed_loop_stable) {
    dm.margin = DiskMarginFromAlpha(0.0, skew);
    dm.notes.push_back(
        "the closed loop is not stable: disk margin alpha 0 (MATLAB diskmargin); "
        "min alpha(w) on the data is " +
        locus::Format(1.0 / disk.value));
  } else {
    dm.margin = DiskMarginFromAlpha(1.0 / disk.value, skew);
    dm.omega_rad_s = disk.omega;
    dm.where = disk.where;
  }
  return {c, dm};
}

}  // namespace locus
