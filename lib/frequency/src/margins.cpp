#include "locus/frequency/margins.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "crossing_search.hpp"
#include "crossover_accuracy.hpp"
#include "headline_margins.hpp"
#include "locus/core/detail/vector_math.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/frequency/tolerances.hpp"
#include "log_response.hpp"
#include "loop_factors.hpp"
#include "nyquist.hpp"

namespace locus {

using namespace std::string_view_literals;  // append("..."sv): no strlen

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

double Db(double log_magnitude) {
  return 20.0 / std::numbers::ln10 * log_magnitude;
}

bool IsLevel(int quarter_turns) {
  return ((quarter_turns % 4) + 4) % 4 == 2;
}

GainCrossover MakeGainCrossover(const detail::Crossing& c) {
  GainCrossover g;
  g.omega_rad_s = c.omega_rad_s;
  g.phase_deg = c.phase_rad * kRadToDeg;
  double pm = std::remainder(c.phase_rad + kPi, 2.0 * kPi);  // [-pi, pi]
  if (pm <= -kPi) pm = kPi;
  g.phase_margin_deg = pm * kRadToDeg;
  const double wrapped = pm >= 0.0 ? pm : pm + 2.0 * kPi;  // [0, 2 pi)
  g.delay_margin_s = wrapped / c.omega_rad_s;
  g.direction = c.direction;
  g.converged = c.converged;
  return g;
}

PhaseCrossover MakePhaseCrossover(const detail::Crossing& c) {
  PhaseCrossover p;
  p.omega_rad_s = c.omega_rad_s;
  p.magnitude = std::exp(c.log_magnitude);
  p.gain_margin = std::exp(-c.log_magnitude);
  p.gain_margin_db = -Db(c.log_magnitude);
  p.phase_deg = c.level * kRadToDeg;
  p.direction = c.direction;
  p.converged = c.converged;
  return p;
}

// Pade approximants of exp(-s) (T = 1), computed once per order and process: the approximant
// for a delay T is the same in the scaled variable x = s T (num(s) = num_1(T s), band / T).
// One slot per order up to tol::kPadeMaxOrder, each filled once (std::call_once); once filled,
// an acquire load of the slot's published pointer finds it (std::call_once's own check costs
// some 600 instructions a call here); order is 2 .. tol::kStabilityPadeMaxOrder here.
const PadeApproximant& UnitPade(int order) {
  struct Slot {
    std::once_flag once;
    std::optional<PadeApproximant> value;
    std::atomic<const PadeApproximant*> ready{nullptr};
  };
  static std::array<Slot, tol::kPadeMaxOrder + 1> slots;
  Slot& slot = slots.at(static_cast<std::size_t>(order));
  if (const PadeApproximant* filled = slot.ready.load(std::memory_order_acquire)) return *filled;
  std::call_once(slot.once, [&] {
    slot.value.emplace(Pade(1.0, order));
    slot.ready.store(&*slot.value, std::memory_order_release);
  });
  return *slot.value;
}

// The Pade order for the closed-loop-pole second opinion: the smallest >= 2 whose accurate band
// covers omega_top (at most tol::kStabilityPadeMaxOrder).
int SecondOpinionPadeOrder(double delay_s, double omega_top, double* band) {
  int order = 2;
  for (; order <= tol::kStabilityPadeMaxOrder; ++order) {
    *band = UnitPade(order).band_rad_s / delay_s;
    if (*band >= omega_top) break;
  }
  return std::min(order, tol::kStabilityPadeMaxOrder);
}

// The coefficients of p(s) q(a s) (ascending) into *out, with the operations of
// p * q.Scaled(a) (Polynomial::Scaled, then operator*, trailing zeros dropped after each) without
// the product's list of factors; empty when either is zero.
void ScaledProduct(const std::vector<double>& p, const std::vector<double>& q, double a,
                   std::vector<double>* scratch, std::vector<double>* out) {
  std::vector<double>& qs = *scratch;
  qs.assign(q.begin(), q.end());
  double f = 1.0;
  for (double& x : qs) {
    x *= f;
    f *= a;
  }
  while (!qs.empty() && qs.back() == 0.0) qs.pop_back();
  out->clear();
  if (p.empty() || qs.empty()) return;
  out->assign(p.size() + qs.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < qs.size(); ++j) (*out)[i + j] += p[i] * qs[j];
  }
  while (!out->empty() && out->back() == 0.0) out->pop_back();
}

// D(s) Q(T s) + N(s) P(T s) for the Pade approximant P/Q of exp(-x): the same coefficients as
// loop.Den() * unit.den.Scaled(T) + loop.Num() * unit.num.Scaled(T) (operator+'s cancellation
// rule, tol::kCancellation, included).
Polynomial PadeClosedLoop(const TransferFunction& loop, const PadeApproximant& unit) {
  std::vector<double> scratch, dq, np;
  ScaledProduct(loop.Den().Ascending(), unit.den.Ascending(), loop.Delay(), &scratch, &dq);
  ScaledProduct(loop.Num().Ascending(), unit.num.Ascending(), loop.Delay(), &scratch, &np);
  if (dq.size() < np.size()) dq.resize(np.size(), 0.0);
  for (std::size_t k = 0; k < dq.size(); ++k) {
    const double x = dq[k];
    const double y = k < np.size() ? np[k] : 0.0;
    const double sum = x + y;
    dq[k] = std::abs(sum) <= tol::kCancellation * (std::abs(x) + std::abs(y)) ? 0.0 : sum;
  }
  while (!dq.empty() && dq.back() == 0.0) dq.pop_back();
  if (!std::all_of(dq.begin(), dq.end(), [](double c) { return std::isfinite(c); })) {
    // Overflowed coefficients: the operators themselves (whatever they make of them).
    return loop.Den() * unit.den.Scaled(loop.Delay()) + loop.Num() * unit.num.Scaled(loop.Delay());
  }
  return Polynomial::FromAscending(std::move(dq));
}

// The roots of loop.Den() as FrequencyEvaluator::Poles() lists them (the origin's, then the
// poles among f's terms), with room for `extra` more: one allocation.
std::vector<Complex> OpenLoopPoles(const detail::LoopFactors& f, std::size_t extra) {
  std::vector<Complex> out;
  out.reserve(static_cast<std::size_t>(f.origin_poles) + f.terms.size() + extra);
  out.assign(static_cast<std::size_t>(f.origin_poles), Complex(0.0, 0.0));
  for (const detail::RootTerm& t : f.terms) {
    if (t.sign < 0) out.emplace_back(t.re, t.im);
  }
  return out;
}

// The starting points for the closed-loop poles: the open-loop poles (f, the factors of loop),
// with the Pade denominator's poles when the delay is replaced.
ClosedLoopPoleCheck PoleCheck(const TransferFunction& loop, const detail::LoopFactors& f,
                              double omega_top) {
  ClosedLoopPoleCheck out;
  Polynomial cl;
  std::vector<Complex> open_loop_poles;
  if (loop.HasDelay()) {
    double band = 0.0;
    const int order = SecondOpinionPadeOrder(loop.Delay(), omega_top, &band);
    const PadeApproximant& unit = UnitPade(order);
    // L = N/D e^(-sT) with e^(-sT) ~ P(s)/Q(s): the closed-loop polynomial D Q + N P.
    cl = PadeClosedLoop(loop, unit);
    out.model = "pade:" + std::to_string(order);
    out.pade_band_rad_s = band;
    open_loop_poles = OpenLoopPoles(f, unit.poles.size());
    for (const Complex& p : unit.poles) open_loop_poles.push_back(p / loop.Delay());
    if (band < omega_top) {
      out.reason = "the Pade-" + std::to_string(order) + " substitute is accurate only up to " +
                   locus::Format(band) + " rad/s, below the gain crossover " +
                   locus::Format(omega_top) + " rad/s";
    }
  } else {
    cl = loop.Den() + loop.Num();
    out.model = "rational";
    open_loop_poles = OpenLoopPoles(f, 0);
  }
  if (cl.IsZero()) {
    out.computed = true;
    out.reason = "1 + L = 0 identically";
    return out;
  }
  out.computed = true;
  std::string uncertain_why;
  if (cl.Degree() >= 1) {
    RootsOptions options;
    options.leading_trim = 0.0;
    options.starting_points = std::move(open_loop_poles);
    const RootsResult roots = cl.Roots(options);
    out.poles.reserve(static_cast<std::size_t>(cl.Degree()));
    for (const Root& r : roots.roots)  // RootsResult::All(), into storage of the right size
      out.poles.insert(out.poles.end(), static_cast<std::size_t>(r.multiplicity), r.value);
    if (!roots.converged) {
      out.reason += std::string(out.reason.empty() ? "" : "; ") + "roots: " + roots.message;
    }
    // Inaccurate roots decide nothing when the side of the j omega axis of one of them is within
    // its own error: the count of right half-plane poles is then not known.
    if (!roots.converged || !roots.accurate) {
      int uncertain = 0;
      for (const Root& r : roots.roots) {
        const double err = roots.converged ? r.forward_error_estimate : 1.0;
        if (!(err * std::max(detail::Abs(r.value), 1.0) < std::abs(r.value.real()))) ++uncertain;
      }
      if (uncertain > 0) {
        uncertain_why = std::to_string(uncertain) +
                        " closed-loop pole(s) are not known accurately enough to place them on a "
                        "side of the j omega axis" +
                        (roots.converged ? ": " + roots.message
                                         : std::string(" (the root finder did not converge)"));
      }
    }
  }
  for (const Complex& p : out.poles) {
    const double scale = tol::kClosedLoopAxisPole * std::max(detail::Abs(p), 1.0);
    if (std::abs(p.real()) <= scale) {
      ++out.on_axis;
    } else if (p.real() > 0.0) {
      ++out.rhp;
    }
  }
  if (!uncertain_why.empty()) {
    out.reason += std::string(out.reason.empty() ? "" : "; ") + uncertain_why;
    return out;  // stable stays empty: undecided
  }
  out.stable = out.rhp == 0 && out.on_axis == 0;
  return out;
}

// By value: a temporary note is moved in, not copied.
void Note(MarginReport* r, std::string s) {
  r->notes.push_back(std::move(s));
}

}  // namespace

bool MarginOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (pade_order < 0 || pade_order > tol::kPadeMaxOrder) {
    return fail("pade_order must be 0 (exact delay) or between 1 and " +
                std::to_string(tol::kPadeMaxOrder));
  }
  const bool given = omega_min_rad_s > 0.0 || omega_max_rad_s > 0.0 ||
                     std::isnan(omega_min_rad_s) || std::isnan(omega_max_rad_s);
  if (given) {
    if (!std::isfinite(omega_min_rad_s) || !std::isfinite(omega_max_rad_s) ||
        omega_min_rad_s <= 0.0 || omega_max_rad_s <= 0.0) {
      return fail("omega_min_rad_s and omega_max_rad_s must both be finite and > 0");
    }
    if (!(omega_min_rad_s < omega_max_rad_s)) {
      return fail("omega_min_rad_s must be below omega_max_rad_s");
    }
  }
  return true;
}

MarginReport Margins(const TransferFunction& loop_in, const MarginOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "MarginOptions"}, why);
  MarginReport rep;
  rep.notes.reserve(4);  // most reports have one to four
  rep.delay_s = loop_in.Delay();
  std::optional<TransferFunction> substituted;  // the loop with the Pade approximant, if asked
  const TransferFunction* analysed = &loop_in;
  if (options.pade_order > 0) {
    rep.delay_model = "pade:" + std::to_string(options.pade_order);
    if (loop_in.HasDelay()) {
      const PadeApproximant pade = Pade(loop_in.Delay(), options.pade_order);
      substituted = SubstitutePade(loop_in, options.pade_order);
      analysed = &*substituted;
      Note(&rep, "the delay " + locus::Format(loop_in.Delay()) + " s is replaced by its [" +
                     std::to_string(options.pade_order) + "/" + std::to_string(options.pade_order) +
                     "] Pade approximant, accurate to " + locus::Format(pade.band_rad_s) +
                     " rad/s");
    } else {
      Note(&rep, "the loop has no delay: the Pade option changes nothing");
    }
  }
  const TransferFunction& loop = detail::WithinOrderLimit(*analysed);
  // The factors without a FrequencyEvaluator (whose copy of the loop is not needed here).
  const detail::LoopFactors f = detail::Factorize(loop);
  const bool default_range = !(options.omega_min_rad_s > 0.0);
  detail::RangeAnalysis ranged =
      detail::AnalyseRange(f, options.omega_min_rad_s, options.omega_max_rad_s);
  rep.range = std::move(ranged.range);  // ranged's tails are used below, not its range
  if (!f.roots_converged) Note(&rep, "root computation: " + f.roots_message);
  if (f.zero_loop) {
    Note(&rep, "L = 0: no crossovers; the margins are infinite");
  }

  // The search covers the reported range and, for the Nyquist count, every frequency where a
  // crossing of (-inf, -1) is possible.
  double max_r = 0.0;  // the largest natural frequency (NaturalFrequencies().back())
  for (const detail::RootTerm& t : f.terms) max_r = std::max(max_r, t.modulus);
  // The tails at the reported range's ends: those AnalyseRange found, unless it widened the range.
  const double high_start =
      f.delay_s > 0.0 ? std::max(2.0 * max_r, rep.range.lo_rad_s) : rep.range.hi_rad_s;
  const detail::LowTail low = ranged.low_start_rad_s == rep.range.lo_rad_s
                                  ? ranged.low
                                  : detail::AnalyseLowTail(f, rep.range.lo_rad_s);
  const detail::HighTail high =
      ranged.high_start_rad_s == high_start ? ranged.high : detail::AnalyseHighTail(f, high_start);
  const double below = detail::RayFreeBelow(low);
  const double above = detail::RayFreeAbove(f, high);
  detail::SearchRequest req;
  req.lo_rad_s = below > 0.0 ? std::min(rep.range.lo_rad_s, below) : rep.range.lo_rad_s;
  req.hi_rad_s = std::isfinite(above) ? std::max(rep.range.hi_rad_s, above) : rep.range.hi_rad_s;
  req.gain_lo_rad_s = rep.range.lo_rad_s;
  req.gain_hi_rad_s = rep.range.hi_rad_s;
  req.phase_lo_rad_s = rep.range.lo_rad_s;
  req.phase_hi_rad_s = rep.range.hi_rad_s;
  // A delay turns the phase by pi every pi/T rad/s: cap the search at
  // tol::kSearchMaxDelayHalfTurns half-turns, and find the gain crossovers above the cap by a
  // magnitude-only search (|L| does not depend on the delay).
  bool delay_capped = false;
  bool search_narrowed = false;
  double gain_only_hi = 0.0;
  if (f.delay_s > 0.0 &&
      req.hi_rad_s > req.lo_rad_s + tol::kSearchMaxDelayHalfTurns * kPi / f.delay_s) {
    // Too many half-turns for the Nyquist count, which is then not attempted: the search need
    // not reach below the reported range, and the half-turns are counted from its bottom (a
    // --range high up gets its crossovers).
    req.lo_rad_s = std::max(req.lo_rad_s, rep.range.lo_rad_s);
    search_narrowed = true;
    const double cap = req.lo_rad_s + tol::kSearchMaxDelayHalfTurns * kPi / f.delay_s;
    if (req.hi_rad_s <= cap) {
      Note(&rep, "the delay turns the phase by more than " +
                     locus::Format(tol::kSearchMaxDelayHalfTurns) +
                     " half-turns between 0 and the range: the Nyquist count is not attempted");
    } else {
      delay_capped = true;
      gain_only_hi = std::max(req.hi_rad_s, req.gain_hi_rad_s);
      req.hi_rad_s = std::max(cap, req.lo_rad_s);
      req.gain_hi_rad_s = std::min(req.gain_hi_rad_s, req.hi_rad_s);
      req.phase_hi_rad_s = std::min(req.phase_hi_rad_s, req.hi_rad_s);
      Note(&rep, "the delay turns the phase by more than " +
                     locus::Format(tol::kSearchMaxDelayHalfTurns) + " half-turns below " +
                     locus::Format(gain_only_hi) + " rad/s: phase crossovers are searched up to " +
                     locus::Format(req.hi_rad_s) +
                     " rad/s only, gain crossovers above by magnitude alone, and the Nyquist "
                     "count is not attempted");
    }
  }
  detail::SearchResult found = detail::FindCrossings(loop, f, req);
  if (delay_capped && gain_only_hi > req.hi_rad_s) {
    detail::SearchRequest upper = req;
    upper.phase = false;
    upper.lo_rad_s = req.hi_rad_s;
    upper.hi_rad_s = gain_only_hi;
    upper.gain_lo_rad_s = std::max(rep.range.lo_rad_s, req.hi_rad_s);
    upper.gain_hi_rad_s = std::min(rep.range.hi_rad_s, gain_only_hi);
    upper.phase_lo_rad_s = upper.phase_hi_rad_s = gain_only_hi;
    const detail::SearchResult more = detail::FindCrossings(loop, f, upper);
    for (const auto& c : more.gain) {
      if (c.omega_rad_s > req.hi_rad_s) found.gain.push_back(c);
    }
    found.capped = found.capped || more.capped;
    for (const auto& n : more.notes) found.notes.push_back(n);
    found.intervals += more.intervals;
    found.nodes += more.nodes;
  }
  rep.search_lo_rad_s = req.lo_rad_s;
  rep.search_hi_rad_s = req.hi_rad_s;
  rep.search_nodes = found.nodes;
  rep.search_intervals = found.intervals;
  for (const auto& n : found.notes) Note(&rep, n);
  if (found.max_phase_correction_rad > tol::kPhaseConsistency) {
    Note(&rep, "the coefficient-based and root-based phases differ by up to " +
                   locus::Format(found.max_phase_correction_rad * kRadToDeg, 3) +
                   " deg: the roots of N or D are inaccurate; the crossovers use the "
                   "coefficient-based response");
  }

  // Crossover lists.
  const double lo = rep.range.lo_rad_s;
  const double hi = rep.range.hi_rad_s;
  rep.gain_crossovers.reserve(found.gain.size());
  rep.phase_crossovers.reserve(found.phase.size() + 1);
  for (const detail::Crossing& c : found.gain) {
    if (c.omega_rad_s >= lo && c.omega_rad_s <= hi) {
      rep.gain_crossovers.push_back(MakeGainCrossover(c));
    }
  }
  const int q0 = f.DcQuarterTurns();
  if (default_range && !f.zero_loop && f.OriginOrder() == 0 && IsLevel(q0)) {
    PhaseCrossover p;
    p.omega_rad_s = 0.0;
    p.magnitude = std::abs(loop.DcGain());
    p.gain_margin = 1.0 / p.magnitude;
    p.gain_margin_db = -20.0 * std::log10(p.magnitude);
    p.phase_deg = 90.0 * q0;
    p.direction = low.phase_side;
    rep.phase_crossovers.push_back(p);
    Note(&rep, "L(0) = " + locus::Format(loop.DcGain()) +
                   " is on the negative real axis: a phase crossover at w = 0");
  }
  for (const detail::Crossing& c : found.phase) {
    if (c.omega_rad_s >= lo && c.omega_rad_s <= hi) {
      rep.phase_crossovers.push_back(MakePhaseCrossover(c));
    }
  }
  // What the stated accuracy (tol::kCrossoverRelTol) rests on: the response's rounding error
  // over the slope at each crossover (crossover_accuracy.hpp), said when it is not met.
  std::vector<std::string> inaccurate;
  for (auto& g : rep.gain_crossovers) {
    g.rel_error_bound = detail::CrossoverRelErrorBound(loop, g.omega_rad_s, true);
    rep.crossover_rel_error_bound = std::max(rep.crossover_rel_error_bound, g.rel_error_bound);
    if (!(g.rel_error_bound <= 2.0 * tol::kCrossoverRelTol))
      inaccurate.push_back("gain " + locus::Format(g.omega_rad_s) +
                           " rad/s: " + locus::Format(g.rel_error_bound, 2));
  }
  for (auto& p : rep.phase_crossovers) {
    if (p.omega_rad_s == 0.0) continue;
    p.rel_error_bound = detail::CrossoverRelErrorBound(loop, p.omega_rad_s, false);
    rep.crossover_rel_error_bound = std::max(rep.crossover_rel_error_bound, p.rel_error_bound);
    if (!(p.rel_error_bound <= 2.0 * tol::kCrossoverRelTol))
      inaccurate.push_back("phase " + locus::Format(p.omega_rad_s) +
                           " rad/s: " + locus::Format(p.rel_error_bound, 2));
  }
  if (!inaccurate.empty()) {
    rep.crossover_accuracy_met = false;
    std::string list;
    for (std::size_t i = 0; i < inaccurate.size() && i < 4; ++i)
      list += (i ? ", " : "") + inaccurate[i];
    if (inaccurate.size() > 4) list += ", and " + std::to_string(inaccurate.size() - 4) + " more";
    Note(&rep, "ACCURACY: " + std::to_string(inaccurate.size()) +
                   " crossover(s) are not known to the stated " +
                   locus::Format(tol::kCrossoverRelTol) +
                   " relative: the rounding of N and D's coefficients and of their evaluation at "
                   "j omega (from the expanded coefficients, a product's too) bounds their "
                   "relative error, to first order, by " +
                   list);
  }
  if (delay_capped && req.hi_rad_s < hi) {
    rep.phase_crossovers_listed_to_rad_s = req.hi_rad_s;
    rep.phase_crossovers_in_range =
        std::round(std::abs(detail::LoopPhaseRad(loop, f, hi) - detail::LoopPhaseRad(loop, f, lo)) /
                   (2.0 * kPi));
    Note(&rep, "TRUNCATED: the phase crossovers are listed up to " + locus::Format(req.hi_rad_s) +
                   " rad/s only (" + std::to_string(rep.phase_crossovers.size()) + " of about " +
                   locus::Format(rep.phase_crossovers_in_range, 3) + " in the range up to " +
                   locus::Format(hi) +
                   " rad/s); the gain margin is the listed crossovers' own; give --range to "
                   "list those above");
  }
  for (const auto& g : rep.gain_crossovers) {
    const double phase_error = std::numeric_limits<double>::epsilon() * g.omega_rad_s * f.delay_s;
    if (phase_error > tol::kDelayPhaseTrustRad) {
      Note(&rep,
           "gain crossover at " + locus::Format(g.omega_rad_s) +
               " rad/s: the delay phase omega T = " + locus::Format(g.omega_rad_s * f.delay_s) +
               " rad is known only to about " + locus::Format(phase_error) +
               " rad in double precision: its phase and delay margins cannot be trusted");
    }
    if (!g.converged)
      Note(&rep, "gain crossover near " + locus::Format(g.omega_rad_s) +
                     " rad/s: the root finder did not reach the tolerance");
  }
  for (const auto& p : rep.phase_crossovers) {
    if (!p.converged)
      Note(&rep, "phase crossover near " + locus::Format(p.omega_rad_s) +
                     " rad/s: the root finder did not reach the tolerance");
    if (p.direction == 0 && p.omega_rad_s > 0.0) {
      Note(&rep, "the phase touches " + locus::Format(p.phase_deg) + " deg at " +
                     locus::Format(p.omega_rad_s) + " rad/s without crossing (tangent)");
    }
  }

  // Headline values, MATLAB margin's choice.
  detail::ChooseHeadlineMargins(&rep);
  for (const auto& [a, b] : found.gain_on_level) {
    Note(&rep, "|L(jw)| = 1 identically on [" + locus::Format(a) + ", " + locus::Format(b) +
                   "] rad/s (an all-pass factor): no single gain crossover can be named there");
  }
  for (const auto& [a, b] : found.phase_on_level) {
    Note(&rep, "arg L(jw) = -180 deg (mod 360) identically on [" + locus::Format(a) + ", " +
                   locus::Format(b) + "] rad/s: no single phase crossover can be named there");
  }
  if (rep.gain_crossovers.empty() && !f.zero_loop && found.gain_on_level.empty()) {
    const bool above_one = detail::JwResponse(loop, std::sqrt(lo * hi)).LogMagnitude() > 0.0;
    Note(&rep, std::string("no gain crossover in the range: |L| ") + (above_one ? "> 1" : "< 1") +
                   " throughout; the phase and delay margins are infinite");
  }
  if (rep.phase_crossovers.empty() && !f.zero_loop && found.phase_on_level.empty()) {
    Note(&rep, "no phase crossover in the range: the gain margin is infinite");
  }
  if (!f.zero_loop && f.OriginOrder() < 0 && IsLevel(q0)) {
    Note(&rep,
         "arg L tends to -180 deg as w -> 0 with |L| -> inf: MATLAB's margin lists a "
         "phase crossover at w = 0 with gain margin 0 (-inf dB); it is not a crossing at "
         "finite w and is not listed");
  }
  if (!f.zero_loop && f.delay_s == 0.0 && f.RelativeDegree() > 0 && IsLevel(f.HfQuarterTurns())) {
    Note(&rep,
         "arg L tends to -180 deg as w -> inf with |L| -> 0: MATLAB's margin lists a "
         "phase crossover at w = inf with gain margin inf; it is not listed");
  }
  if (f.delay_s > 0.0) {
    std::string note;  // appended in place (the sum's temporaries grow twice)
    note.reserve(128);
    note.append("the delay gives infinitely many phase crossovers: "sv)
        .append(std::to_string(rep.phase_crossovers.size()))
        .append(" in the range up to "sv)
        .append(locus::Format(delay_capped ? std::min(hi, req.hi_rad_s) : hi))
        .append(" rad/s, more beyond"sv);
    Note(&rep, std::move(note));
  }
  if (!rep.range.certified && default_range) {
    Note(&rep, "crossovers outside the default range could not be excluded");
  }

  // Closed-loop stability.
  detail::NyquistInput nin;
  nin.factors = &f;
  nin.reduced_dc_log_gain = f.zero_loop ? -kInf : f.LogReducedDcGain();
  nin.phase = std::move(found.phase);  // not used below
  nin.phase_on_level = std::move(found.phase_on_level);
  nin.lo_rad_s = req.lo_rad_s;
  nin.hi_rad_s = req.hi_rad_s;
  if (found.capped) {
    nin.search_incomplete = "the crossing search was stopped (interval cap)";
  } else if (delay_capped || search_narrowed) {
    nin.search_incomplete = "the delay turns the phase by more than " +
                            locus::Format(tol::kSearchMaxDelayHalfTurns) +
                            " half-turns: the phase crossings were not all searched";
  }
  nin.low = low;
  nin.high = high;
  rep.nyquist = detail::CountEncirclements(nin);

  if (options.closed_loop_poles && loop.IsProper()) {
    double omega_top = 0.0;
    for (const auto& c : found.gain) omega_top = std::max(omega_top, c.omega_rad_s);
    if (high.gain_certified && high.gain_side < 0 && high.gain_w_rad_s > hi) {
      omega_top = std::max(omega_top, high.gain_w_rad_s);
    }
    try {
      rep.closed_loop_poles = PoleCheck(loop, f, 1.2 * omega_top);
    } catch (const std::exception& e) {
      rep.closed_loop_poles.computed = false;
      rep.closed_loop_poles.reason = e.what();
      Note(&rep, std::string("closed-loop poles not computed: ") + e.what());
    }
  }
  const ClosedLoopPoleCheck& cp = rep.closed_loop_poles;
  if (rep.nyquist.stable.has_value()) {
    rep.closed_loop_stable = rep.nyquist.stable;
  } else if (cp.computed && cp.stable.has_value() && cp.model == "rational") {
    rep.closed_loop_stable = cp.stable;
    Note(&rep, "Nyquist count undecided (" + rep.nyquist.reason +
                   "): the verdict is the closed-loop poles'");
  } else if (!rep.nyquist.reason.empty()) {
    Note(&rep, "closed-loop stability undecided: " + rep.nyquist.reason);
  }
  if (rep.nyquist.stable.has_value() && cp.computed && cp.stable.has_value() &&
      *rep.nyquist.stable != *cp.stable) {
    std::string reason;
    if (cp.model != "rational") {
      int beyond = 0;
      for (const Complex& p : cp.poles) {
        if (p.real() > 0.0 && std::abs(p) > cp.pade_band_rad_s) ++beyond;
      }
      reason = beyond > 0 ? std::to_string(beyond) +
                                " right-half-plane pole(s) of the Pade substitute lie beyond its "
                                "accurate band (" +
                                locus::Format(cp.pade_band_rad_s) +
                                " rad/s): artefacts of the approximation"
                          : "the Pade substitute misrepresents the delay near the crossover";
    } else {
      double closest = kInf;
      for (const Complex& p : cp.poles) closest = std::min(closest, std::abs(p.real()));
      reason = "the loop is close to the stability boundary (closest closed-loop pole has |Re| = " +
               locus::Format(closest) + ")";
    }
    Note(&rep, "the verdicts disagree: Nyquist says " +
                   std::string(*rep.nyquist.stable ? "stable" : "unstable") + " (" +
                   rep.nyquist.detail + "), the closed-loop poles (" + cp.model + ") say " +
                   (*cp.stable ? "stable" : "unstable") + " (" + std::to_string(cp.rhp) +
                   " in the right half-plane, " + std::to_string(cp.on_axis) +
                   " on the axis); reason: " + reason);
  }
  if (rep.closed_loop_stable.has_value() && !*rep.closed_loop_stable &&
      !rep.gain_crossovers.empty()) {
    Note(&rep,
         "the closed loop is not stable: the delay margins are the delays at which a "
         "crossover reaches -1 (MATLAB's definition), not margins to instability");
  }
  return rep;
}

}  // namespace locus
