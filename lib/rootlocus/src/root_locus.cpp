// Root locus: options, the public entry points, the automatic gain range.
#include "locus/rootlocus/root_locus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_detail.hpp"

namespace locus {

namespace {

constexpr double kPi = std::numbers::pi;

RootLocusOptions Resolved(const RootLocusOptions& o) {
  RootLocusOptions r = o;
  if (r.chord_tolerance <= 0.0) r.chord_tolerance = tol::kLocusChord;
  if (r.max_turn_deg <= 0.0) r.max_turn_deg = tol::kLocusTurnDeg;
  if (r.residual_tolerance <= 0.0) r.residual_tolerance = tol::kLocusResidual;
  if (r.end_tolerance <= 0.0) r.end_tolerance = tol::kLocusEnd;
  if (r.predictor_tolerance <= 0.0) r.predictor_tolerance = tol::kLocusPredictorCorrector;
  if (r.real_gain_tolerance <= 0.0) r.real_gain_tolerance = tol::kLocusRealGain;
  if (r.pole_zero_cancel <= 0.0) r.pole_zero_cancel = tol::kPoleZeroCancel;
  if (r.max_points_per_branch <= 0) r.max_points_per_branch = tol::kLocusMaxPointsPerBranch;
  if (r.max_work <= 0) r.max_work = tol::kLocusMaxWork;
  if (r.max_delay_crossings <= 0) r.max_delay_crossings = tol::kLocusMaxDelayCrossings;
  return r;
}

void Validate(const RootLocusOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = "RootLocusOptions"}, why);
}

void RequireLocusLoop(const TransferFunction& g, const char* what) {
  if (g.Num().IsZero()) {
    throw InputError({.input = what}, "G = 0: 1 + K G = 0 has no closed-loop poles to follow");
  }
  if (!g.IsProper()) {
    throw InputError({.input = what, .text = g.ToString()},
                     "G is improper (deg N = " + std::to_string(g.Num().Degree()) +
                         " > deg D = " + std::to_string(g.Den().Degree()) +
                         "): its root locus has branches that come from infinity at K = 0");
  }
}

detail::GainRange RangeOf(const RootLocusOptions& o) {
  return {o.gain_min, o.gain_max > 0.0 ? o.gain_max : 0.0};
}

std::vector<JwCrossing> Crossings(const detail::LoopData& loop, const detail::GainRange& range,
                                  int cap, std::vector<std::string>* notes) {
  std::vector<JwCrossing> out;
  if (const std::optional<double> k0 = detail::OriginCrossingGain(loop, range)) {
    out.push_back({0.0, *k0});
  }
  std::vector<DampingPoint> pts;
  if (loop.delay_s > 0.0) {
    bool more = false;
    pts = detail::DelayRayCrossings(loop, kPi / 2, range, cap, &more);
    if (more && notes) {
      notes->push_back("the delay makes the j omega crossings infinitely many (or more than " +
                       std::to_string(cap) + " in the gain range): the first " +
                       std::to_string(pts.size()) + " by frequency are listed");
    }
  } else {
    pts = detail::RationalRayCrossings(loop, kPi / 2, range, true);
  }
  for (const DampingPoint& p : pts) out.push_back({p.omega_n_rad_s, p.gain});
  std::sort(out.begin(), out.end(),
            [](const JwCrossing& a, const JwCrossing& b) { return a.omega_rad_s < b.omega_rad_s; });
  return out;
}

// 1, 2 or 5 times a power of ten, at or above x.
double NiceCeil(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x * (1.0 - 1e-12)) return m * p;
  return 10.0 * p;
}

double AutoGainMax(const detail::LoopData& loop, const RootLocusResult& r,
                   const RootLocusOptions& o) {
  // The gains where the branches reach their ends are formed as log2 K: for a loop whose gain
  // scale lies outside double precision (1e300/(s+1e-300) ends near K = 1e-600) they are
  // refused by name, never underflowed to 0 or overflowed to inf and replaced by a guess.
  double log2k = -std::numeric_limits<double>::infinity();
  const double end = o.end_tolerance;
  const auto& zf = loop.fnum.factors;
  for (std::size_t i = 0; i < zf.size(); ++i) {
    // |s - z| ~ (|D(z)| / (K |N_1(z)|))^(1/mu) <= end R
    const double l = loop.fden.Value(zf[i].root).Log2Abs() -
                     loop.fnum.ValueWithout(zf[i].root, i).Log2Abs() -
                     zf[i].multiplicity * std::log2(end * loop.scale);
    if (std::isfinite(l)) log2k = std::max(log2k, l);
  }
  const int q = loop.n - loop.m;
  if (q >= 1) {
    // |s - centroid| ~ (K |lead ratio|)^(1/q) reaches R / sqrt(end), where the asymptotic
    // expansion's relative error ~ (R / |s - centroid|)^2 falls below end.
    const double l = q * (std::log2(loop.scale) - 0.5 * std::log2(end)) -
                     (std::log2(std::abs(loop.fnum.lead)) - std::log2(std::abs(loop.fden.lead)));
    if (std::isfinite(l)) log2k = std::max(log2k, l);
  }
  if (std::isfinite(log2k) &&
      (log2k < std::log2(limits::kMinGain) || log2k > std::log2(limits::kMaxGain))) {
    throw InputError({.input = "loop"},
                     "the branches of G reach their zeros or asymptotes near K = 1e" +
                         std::to_string(static_cast<long>(std::lround(log2k * std::log10(2.0)))) +
                         ", outside the limits of gains (" + locus::Format(limits::kMinGain) +
                         " to " + locus::Format(limits::kMaxGain) +
                         "): the gain scale of G is beyond double precision; scale G by a "
                         "constant so that its gain is near 1");
  }
  double k = std::isfinite(log2k) ? std::exp2(std::min(log2k, std::log2(limits::kMaxGain))) : 0.0;
  for (const BreakawayPoint& b : r.breakaway) k = std::max(k, 2.0 * std::abs(b.gain));
  for (const JwCrossing& c : r.jw_crossings) k = std::max(k, 2.0 * std::abs(c.gain));
  if (o.at_gain) k = std::max(k, 2.0 * std::abs(*o.at_gain));
  if (loop.m == loop.n) k = std::max(k, 10.0 * std::abs(loop.den[loop.n] / loop.num[loop.n]));
  if (o.gain_min > 0.0) k = std::max(k, 10.0 * o.gain_min);
  if (!(k > 0.0) || !std::isfinite(k)) k = 1.0;
  return NiceCeil(k);
}

}  // namespace

bool RootLocusOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(gain_min >= 0.0) || !std::isfinite(gain_min))
    return fail("gain_min must be finite and >= 0");
  if (std::isnan(gain_max) || !std::isfinite(gain_max)) return fail("gain_max must be finite");
  if (gain_max > 0.0 && !(gain_max > gain_min)) return fail("gain_max must exceed gain_min");
  if (!limits::GainInLimits(gain_min) || !limits::GainInLimits(gain_max)) {
    return fail("gain_min and gain_max must be 0 or from " + locus::Format(limits::kMinGain) +
                " to " + locus::Format(limits::kMaxGain) + ", the limits of gains");
  }
  if (at_gain && !std::isfinite(*at_gain)) return fail("at_gain must be finite");
  if (std::isnan(chord_tolerance) || chord_tolerance >= 0.5)
    return fail("chord_tolerance must be below 0.5");
  if (std::isnan(max_turn_deg) || max_turn_deg > 90.0) return fail("max_turn_deg must be <= 90");
  if (std::isnan(residual_tolerance) || residual_tolerance >= 1e-2)
    return fail("residual_tolerance must be below 1e-2");
  if (std::isnan(end_tolerance) || end_tolerance >= 0.5)
    return fail("end_tolerance must be below 0.5");
  if (std::isnan(predictor_tolerance) || predictor_tolerance > 100.0)
    return fail("predictor_tolerance must be at most 100");
  if (std::isnan(real_gain_tolerance) || real_gain_tolerance >= 1e-2)
    return fail("real_gain_tolerance must be below 1e-2");
  if (std::isnan(pole_zero_cancel) || pole_zero_cancel >= 0.1)
    return fail("pole_zero_cancel must be below 0.1");
  return true;
}

std::string BranchEnd::Describe() const {
  switch (kind) {
    case Kind::kZero:
      return "zero " + locus::Format(target);
    case Kind::kAsymptote:
      return "asymptote " + locus::Format(angle_deg) + " deg";
    case Kind::kInfinity:
      return "infinity (finite escape)";
    case Kind::kStationary:
      return "stationary at the cancelled pair " + locus::Format(target);
    case Kind::kStopped:
      return "stopped before its end (diagnostics.why_incomplete says why)";
    case Kind::kBoundary:
      return "window boundary at " + locus::Format(target);
    case Kind::kOpen:
      break;
  }
  return "open (the gain range ended first)";
}

RootLocusResult RootLocus(const TransferFunction& g, const RootLocusOptions& options) {
  Validate(options);
  RequireLocusLoop(g, "loop");
  const RootLocusOptions o = Resolved(options);
  RootLocusResult r;
  RootLocusDiagnostics& diag = r.diagnostics;
  r.delay_s = g.Delay();
  r.negative = o.negative;
  const detail::LoopData loop =
      detail::PrepareLoop(g, o.negative, o.pole_zero_cancel, &diag.cancelled);
  diag.notes = loop.notes;
  diag.scale = loop.scale;
  for (Complex c : diag.cancelled) {
    diag.notes.push_back("the pole/zero pair at " + locus::Format(c) +
                         " cancels: it is a closed-loop pole for every K (a stationary branch)");
  }
  r.poles = loop.fden.All();
  r.zeros = loop.fnum.All();
  r.poles.insert(r.poles.end(), diag.cancelled.begin(), diag.cancelled.end());
  r.zeros.insert(r.zeros.end(), diag.cancelled.begin(), diag.cancelled.end());
  const detail::GainRange range = RangeOf(o);
  const std::vector<detail::BreakawayCandidate> candidates = detail::FindBreakawayCandidates(loop);
  r.breakaway = detail::FindBreakaways(loop, candidates, range, o.real_gain_tolerance);
  r.asymptotes = detail::FindAsymptotes(loop);
  r.departure = detail::FindDepartures(loop);
  r.arrival = detail::FindArrivals(loop);
  r.jw_crossings = Crossings(loop, range, o.max_delay_crossings, &diag.notes);
  diag.gain_min = o.gain_min;
  diag.gain_max_automatic = o.gain_max <= 0.0;
  diag.gain_max = o.gain_max > 0.0 ? o.gain_max : AutoGainMax(loop, r, o);
  if (g.HasDelay()) {
    diag.why_not_traced =
        "G has the exact delay exp(-" + locus::Format(g.Delay()) +
        " s): 1 + K G = 0 is a quasi-polynomial with infinitely many branches; substitute a "
        "Pade approximant to trace them (the j omega crossings, breakaway points and angles "
        "reported are those of the exact delay)";
    if (o.at_gain) diag.notes.push_back("closed-loop poles at a gain need a Pade approximant");
    return r;
  }
  if (o.at_gain) r.at_gain = ClosedLoopPoles(g, *o.at_gain);
  if (!o.trace) {
    diag.why_not_traced = "tracing was not requested (options.trace = false)";
    return r;
  }
  if (loop.n == 0) {
    diag.why_not_traced = "G has no poles left after cancellation: there is no branch to trace";
    return r;
  }
  detail::TraceSettings settings;
  settings.chord = o.chord_tolerance;
  settings.turn_rad = o.max_turn_deg * kPi / 180.0;
  settings.residual = o.residual_tolerance;
  settings.end = o.end_tolerance;
  settings.pc = o.predictor_tolerance;
  settings.max_points = o.max_points_per_branch;
  settings.max_work = o.max_work;
  settings.gain_min = o.gain_min;
  settings.gain_max = o.gain_max;
  settings.auto_gain_max = diag.gain_max;
  settings.keep_all_points = o.keep_all_points;
  for (const detail::BreakawayCandidate& c : candidates) {
    const double a = std::abs(c.gain);
    if (c.at_pole_or_zero || !c.multiple_root || !std::isfinite(a) || a == 0.0) continue;
    settings.branch_point_min = std::min(settings.branch_point_min, a);
    settings.branch_point_max = std::max(settings.branch_point_max, a);
  }
  if (loop.m == loop.n && loop.n >= 1) {
    const double k_star = std::abs(loop.den[loop.n] / loop.num[loop.n]);
    settings.branch_point_min = std::min(settings.branch_point_min, k_star);
    settings.branch_point_max = std::max(settings.branch_point_max, k_star);
  }
  detail::TraceOutput out = detail::TraceBranches(loop, r.breakaway, r.asymptotes, settings, &diag);
  diag.traced = true;
  diag.gain_max = out.gain_max;
  r.branches = std::move(out.branches);
  r.branch_ends = std::move(out.ends);
  r.gain_marks = std::move(out.gain_marks);
  for (Complex c : diag.cancelled) {
    const double k0 = o.negative ? -o.gain_min : o.gain_min;
    const double k1 = o.negative ? -diag.gain_max : diag.gain_max;
    r.branches.push_back({{k0, c}, {k1, c}});
    r.gain_marks.emplace_back();  // stationary: at c for every gain
    BranchEnd end;
    end.kind = BranchEnd::Kind::kStationary;
    end.target = c;
    r.branch_ends.push_back(end);
  }
  return r;
}

ClosedLoopPolesAtGain ClosedLoopPoles(const TransferFunction& g, double gain) {
  RequireLocusLoop(g, "loop");
  if (g.HasDelay()) {
    throw InputError({.input = "loop", .text = g.ToString()},
                     "a loop with delay has infinitely many closed-loop poles; substitute a Pade "
                     "approximant first");
  }
  if (!std::isfinite(gain)) throw InputError({.input = "gain"}, "the gain must be finite");
  ClosedLoopPolesAtGain out;
  out.gain = gain;
  const Polynomial c = g.Den() + gain * g.Num();
  if (c.IsZero()) {
    throw InputError({.input = "gain", .text = locus::Format(gain)},
                     "D + K N vanishes identically at this gain");
  }
  if (c.Degree() <= 0) return out;
  const RootsResult roots = c.Roots();
  out.poles = roots.All();
  out.converged = roots.converged;
  out.message = roots.message;
  return out;
}

GainAtPoint GainForPoint(const TransferFunction& g, Complex s, bool negative,
                         double real_gain_tolerance) {
  if (real_gain_tolerance <= 0.0) real_gain_tolerance = tol::kLocusRealGain;
  if (!std::isfinite(s.real()) || !std::isfinite(s.imag()))
    throw InputError({.input = "point"}, "the point must be finite");
  if (g.Num().IsZero()) throw InputError({.input = "loop"}, "G = 0 has no root locus");
  GainAtPoint out;
  out.s = s;
  Complex k;
  const Complex gs = g.Evaluate(s);
  if (gs == 0.0 && g.Num().Evaluate(s) == 0.0) {
    throw InputError({.input = "point", .text = locus::Format(s)},
                     "s is a zero of G: no finite gain puts a closed-loop pole there");
  }
  if (std::isfinite(gs.real()) && std::isfinite(gs.imag()) && gs != 0.0) {
    k = -1.0 / gs;
  } else {
    const Complex lg = g.LogEvaluate(s);
    k = -std::exp(-lg);
  }
  out.gain = k.real();
  out.gain_imag = k.imag();
  const double mag = std::abs(k);
  out.relative_imag = mag > 0.0 ? std::abs(k.imag()) / mag : 0.0;
  const double sign = negative ? -1.0 : 1.0;
  out.on_locus = out.relative_imag <= real_gain_tolerance && (mag == 0.0 || k.real() * sign > 0.0);
  return out;
}

std::vector<DampingPoint> GainsOnDampingRay(const TransferFunction& g, double zeta,
                                            const RootLocusOptions& options) {
  Validate(options);
  RequireLocusLoop(g, "loop");
  if (!(zeta >= 0.0 && zeta < 1.0)) {
    throw InputError({.input = "zeta", .text = locus::Format(zeta)},
                     "the damping ratio must be in [0, 1) (zeta = 1 is the whole negative real "
                     "axis, not a ray crossing)");
  }
  const RootLocusOptions o = Resolved(options);
  const detail::LoopData loop = detail::PrepareLoop(g, o.negative, o.pole_zero_cancel);
  const double psi = zeta == 0.0 ? kPi / 2 : std::acos(-zeta);
  const bool jw = zeta == 0.0;
  if (loop.delay_s > 0.0) {
    bool more = false;
    return detail::DelayRayCrossings(loop, psi, RangeOf(o), o.max_delay_crossings, &more);
  }
  return detail::RationalRayCrossings(loop, psi, RangeOf(o), jw);
}

std::vector<JwCrossing> JwCrossings(const TransferFunction& g, const RootLocusOptions& options) {
  Validate(options);
  RequireLocusLoop(g, "loop");
  const RootLocusOptions o = Resolved(options);
  const detail::LoopData loop = detail::PrepareLoop(g, o.negative, o.pole_zero_cancel);
  return Crossings(loop, RangeOf(o), o.max_delay_crossings, nullptr);
}

}  // namespace locus
