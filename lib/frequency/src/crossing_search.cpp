#include "crossing_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "crossing_nodes.hpp"
#include "locus/core/detail/vector_math.hpp"
#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/frequency/tolerances.hpp"
#include "log_response.hpp"
#include "loop_factors.hpp"

namespace locus::detail {

namespace {

using namespace crossing;  // NOLINT: Kind, Envelope, NodeStore, kPi, kTwoPi

class Search {
 public:
  // storage: the buffers to work in (their capacity reused; see SearchStorage).
  Search(const TransferFunction& g, const LoopFactors& f, const SearchRequest& req,
         SearchStorage* storage)
      : loop_(g),
        f_(f),
        req_(req),
        nodes_(g, f, storage),
        stack_(storage->stack),
        chain_(storage->chain),
        grid_(storage->grid),
        breakpoints_(storage->breakpoints) {}

  SearchResult Run();

 private:
  void Process(Kind kind, const std::vector<int>& chain);
  struct Point {
    JwResponse response;         // N(jw), D(jw): ln|L| on demand
    double log_magnitude = 0.0;  // when asked for (EvaluateAt's magnitude), else 0
    double phase_rad = 0.0;
    double dlog_magnitude_dt = 0.0;
    double dphase_dt = 0.0;
    double d2log_magnitude_dt2 = 0.0;  // the second derivatives in t, with the first ones
    double d2phase_dt2 = 0.0;
    bool curvature_known = false;  // both finite (else both 0)
  };
  // phase_lo..phase_hi, when narrower than pi, brackets the unwrapped phase at w (a monotone
  // bracket's end values): its branch then follows from the principal value alone. Else
  // rational_lo..rational_hi, when narrower than pi, brackets the rational part's phase, arg L +
  // w T, which then follows from the principal value (the delay's part -w T is exact).
  // node_a < node_b: nodes around w whose rows may bracket the phase (NodeStore::TermPhaseBracket)
  // when the brackets above are too wide. Into *out, every member set (as a fresh Point's, where
  // not asked for): the refinement's point is overwritten in place, not copied.
  void EvaluateAt(Point* out, double w, bool magnitude, bool phase, bool dgain, bool dphase,
                  double phase_lo = 0.0, double phase_hi = kTwoPi, double rational_lo = 0.0,
                  double rational_hi = kTwoPi, int node_a = -1, int node_b = -1) const;
  // monotone: f is proven monotone on [a, b] (then its values between the bracket's ends lie
  // between theirs).
  void Refine(Kind kind, int a, int b, double level, double ga, double gb, bool monotone);
  std::vector<int> GainChainAt(double b, int side, const AxisMode& mode,
                               const std::vector<double>& breakpoints);

  const TransferFunction& loop_;
  const LoopFactors& f_;
  SearchRequest req_;
  NodeStore nodes_;
  SearchResult out_;
  std::vector<SearchStorage::Interval>& stack_;  // Process's intervals to examine
  std::vector<int>& chain_;    // Run's chain of nodes for Process (one buffer for every segment)
  std::vector<double>& grid_;  // Run's grid
  std::vector<double>& breakpoints_;  // f_.Breakpoints over the search's interval
};

// ln|L|, the unwrapped phase and their derivatives in t = ln w at w, as far as asked for.
void Search::EvaluateAt(Point* out, double w, bool magnitude, bool phase, bool dgain, bool dphase,
                        double phase_lo, double phase_hi, double rational_lo, double rational_hi,
                        int node_a, int node_b) const {
  Point& p = *out;
  p.response = JwResponse(loop_, w);
  p.log_magnitude = magnitude ? p.response.LogMagnitude() : 0.0;
  p.phase_rad = 0.0;
  p.d2log_magnitude_dt2 = 0.0;
  p.d2phase_dt2 = 0.0;
  p.curvature_known = false;
  const double principal = phase ? p.response.Phase() : 0.0;
  if (phase && phase_hi - phase_lo < kPi) {
    // |phase - mid| <= pi/2: the representative of the principal value nearest mid is it.
    const double mid = 0.5 * (phase_lo + phase_hi);
    p.phase_rad = mid + Remainder2Pi(principal - mid);
    phase = false;
  } else if (phase && rational_hi - rational_lo < kPi) {
    const double mid = 0.5 * (rational_lo + rational_hi);
    const double wt = w * f_.delay_s;
    p.phase_rad = mid + Remainder2Pi(principal + wt - mid) - wt;
    phase = false;
  } else if (double lo = 0.0, hi = 0.0; phase && node_a >= 0 &&
                                        f_.root_sum_error <= tol::kRootSumTrust &&
                                        nodes_.TermPhaseBracket(node_a, node_b, w, &lo, &hi)) {
    // The rational part's phase, arg L + w T, is c + the per-term sum, bracketed in [lo, hi]
    // (narrower than pi); the root sums are trusted (tol::kRootSumTrust), so arg L(jw) is within
    // tol::kEnvelopeSlack of them (as for the nodes' values): within pi/2 of mid, the branch of
    // the principal value nearest mid is its own, the one TermSums' path below takes (nearest the
    // root sum at w); the value from the principal one and mid instead of the root sum (the same
    // to rounding).
    const double c = (f_.gain < 0.0 ? kPi : 0.0) + 0.5 * kPi * f_.OriginOrder();
    const double mid = c + 0.5 * (lo + hi);
    const double wt = w * f_.delay_s;
    p.phase_rad = mid + Remainder2Pi(principal + wt - mid) - wt;
    phase = false;
  }
  double root_phase = 0.0;
  double dg = f_.OriginOrder() / w;
  double dp = -f_.delay_s;
  if (phase) {
    root_phase = (f_.gain < 0.0 ? kPi : 0.0) + 0.5 * kPi * f_.OriginOrder() - w * f_.delay_s;
  }
  double slopes[2];
  double sums[3];
  const bool curved = dgain || dphase;  // the second derivatives too (below)
  double curvatures[2] = {0.0, 0.0};
  bool have_curvatures = false;
  if (!phase && nodes_.TermSlopes(w, slopes, curved ? curvatures : nullptr) &&
      std::isfinite(slopes[0]) && std::isfinite(slopes[1])) {
    if (dgain) dg += slopes[0];
    if (dphase) dp += slopes[1];
    have_curvatures = curved;
  } else if (phase && nodes_.TermSums(w, sums)) {
    root_phase += sums[0];
    if (dgain) dg += sums[1];
    if (dphase) dp += sums[2];
  } else {
    for (const RootTerm& t : f_.terms) {
      if (phase) root_phase += t.sign * TermPhase(t, w, 0);
      if (dgain && !t.magnitude_mirrored) dg += t.sign * TermDLogMag(t, w);
      if (dphase) dp += t.sign * TermDPhase(t, w);
    }
  }
  if (phase) p.phase_rad = root_phase + Remainder2Pi(principal - root_phase);
  p.dlog_magnitude_dt = w * dg;
  p.dphase_dt = w * dp;
  if (curved) {
    // d^2 f / dt^2 = w f_w + w^2 f_ww: the origin's q ln w gives -q / w^2, the delay nothing.
    double cg = -f_.OriginOrder() / (w * w);
    double cp = 0.0;
    if (have_curvatures || nodes_.TermCurvatures(w, curvatures)) {
      cg += curvatures[0];
      cp += curvatures[1];
    } else {
      for (const RootTerm& t : f_.terms) {
        const double x = w - t.im;
        const double d = t.re * t.re + x * x;
        if (!(d > 0.0)) continue;  // at an axis root: no derivative (TermDLogMag's 0)
        const double inv_d2 = 1.0 / d / d;
        if (!t.magnitude_mirrored) cg += t.sign * (t.re - x) * (t.re + x) * inv_d2;
        cp += t.sign * 2.0 * t.re * x * inv_d2;
      }
    }
    p.d2log_magnitude_dt2 = w * dg + w * w * cg;
    p.d2phase_dt2 = w * dp + w * w * cp;
    p.curvature_known = std::isfinite(p.d2log_magnitude_dt2) && std::isfinite(p.d2phase_dt2);
    if (!p.curvature_known) p.d2log_magnitude_dt2 = p.d2phase_dt2 = 0.0;
  }
}

// A start for Refine: the root in (0, 1) of the cubic Hermite interpolant of g on [ta, tb] in
// u = (t - ta) / (tb - ta), from the values ga, gb (opposite signs) and the slopes da, db in t at
// the ends, by safeguarded Newton on the cubic. Its error is O((tb - ta)^4) where the secant's is
// O((tb - ta)^2); -1 when the slopes are not finite.
double HermiteStart(double ga, double gb, double da, double db, double h) {
  if (!std::isfinite(da) || !std::isfinite(db)) return -1.0;
  const double m0 = h * da;
  const double m1 = h * db;
  // p(u) = c0 + c1 u + c2 u^2 + c3 u^3.
  const double c0 = ga;
  const double c1 = m0;
  const double c2 = -3.0 * ga - 2.0 * m0 + 3.0 * gb - m1;
  const double c3 = 2.0 * ga + m0 - 2.0 * gb + m1;
  double lo = 0.0;
  double hi = 1.0;
  double u = ga / (ga - gb);
  for (int it = 0; it < 50; ++it) {
    const double v = c0 + u * (c1 + u * (c2 + u * c3));
    if (v == 0.0) break;
    ((v < 0.0) == (ga < 0.0) ? lo : hi) = u;
    const double dv = c1 + u * (2.0 * c2 + 3.0 * u * c3);
    if (dv != 0.0 && std::abs(v / dv) <= 1e-14) {
      // Newton's step is below the tolerance: u is the root to it, even when u - v / dv rounds
      // onto a bracket end (bisecting towards that end would take some 40 halvings).
      u = std::clamp(u - v / dv, lo, hi);
      break;
    }
    double next = dv != 0.0 ? u - v / dv : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - u);
    u = next;
    if (step <= 1e-14) break;
  }
  return u;
}

// Halley's method (Newton's where Halley's correction is large) in t = ln w on the bracket
// [a, b] (sign change of f - level), the first and second derivatives from the per-root terms,
// from the root of the bracket's cubic Hermite interpolant (the nodes' values and slopes); a step
// that leaves the bracket is replaced by bisection, and the bracket shrinks with every
// evaluation, so the iteration cannot fail to converge. Stops when the Newton step is below
// tol::kCrossoverRelTol (relative in w), or early (crossing_search.hpp). The crossing's ln|L| and
// phase are those of the last point evaluated carried to the frequency reported by their first
// and second derivatives.
void Search::Refine(Kind kind, int a, int b, double level, double ga, double gb, bool monotone) {
  const bool gain = kind == Kind::kGain;
  double ta = nodes_.T(a);
  double tb = nodes_.T(b);
  double fa = ga;
  double fb = gb;
  const double u = HermiteStart(ga, gb, nodes_.Slope(kind, a), nodes_.Slope(kind, b), tb - ta);
  double t = u > 0.0 && u < 1.0 ? ta + u * (tb - ta) : ta - ga * (tb - ta) / (gb - ga);
  if (!(t > ta && t < tb)) t = 0.5 * (ta + tb);
  // The phase's branch at each point: from a bracket of the phase narrower than pi, or of its
  // rational part arg L + w T over [a, b] (the per-root terms' envelope; a delay's phase turns
  // fast, the rest slowly), else from the per-root terms. At a gain crossing the phase over
  // [a, b] is bracketed by its envelope.
  double phase_lo = 0.0;
  double phase_hi = kTwoPi;
  double rational_lo = 0.0;
  double rational_hi = kTwoPi;
  const double slack = tol::kEnvelopeSlack;
  if (gain) {
    const Envelope pe = nodes_.Bounds(Kind::kPhase, a, b);
    phase_lo = nodes_.Phase(a) - pe.down - slack;
    phase_hi = nodes_.Phase(a) + pe.up + slack;
    if (!(phase_hi - phase_lo < kPi)) {
      phase_lo = 0.0;
      phase_hi = kTwoPi;
    }
  }
  if (f_.delay_s > 0.0) {
    const Envelope re = nodes_.TermBounds(Kind::kPhase, a, b);
    const double r0 = nodes_.Phase(a) + nodes_.W(a) * f_.delay_s;
    rational_lo = r0 - re.down - slack;
    rational_hi = r0 + re.up + slack;
  }
  const bool phase_each = gain && (phase_hi - phase_lo < kPi || rational_hi - rational_lo < kPi);
  auto bracket_lo = [&] { return !gain ? (monotone ? level + std::min(fa, fb) : 0.0) : phase_lo; };
  auto bracket_hi = [&] {
    return !gain ? (monotone ? level + std::max(fa, fb) : kTwoPi) : phase_hi;
  };
  // The per-root derivatives are those of the values (the coefficient-based response) to
  // rounding only where the root sums are (tol::kRootSumTrust); elsewhere plain Newton steps to
  // the tolerance (no Halley step, no early stop on predicted convergence).
  const bool derivatives_trusted = f_.root_sum_error <= tol::kRootSumTrust;
  Point p;
  bool converged = false;
  double prev_step = 0.0;   // the step that reached t (0: t was not reached by one)
  bool prev_known = false;  // the point before t had its curvatures
  double prev_t = 0.0;      // the point before t, and its curvatures (when prev_step > 0)
  double prev_cl = 0.0;
  double prev_cp = 0.0;
  double extrapolate = 0.0;  // the step past the last point evaluated (stopped early)
  for (int it = 0; it < 100; ++it) {
    EvaluateAt(&p, std::exp(t), gain, !gain || phase_each, true, true, bracket_lo(), bracket_hi(),
               rational_lo, rational_hi, a, b);
    const double g = (gain ? p.log_magnitude : p.phase_rad) - level;
    const double dg = gain ? p.dlog_magnitude_dt : p.dphase_dt;
    const double d2g = gain ? p.d2log_magnitude_dt2 : p.d2phase_dt2;
    if (g == 0.0) {
      converged = true;
      break;
    }
    if ((g < 0.0) == (fa < 0.0)) {
      ta = t;
      fa = g;
    } else {
      tb = t;
      fb = g;
    }
    const double newton = dg != 0.0 ? g / dg : kPi;  // kPi: no Newton step
    if (std::abs(newton) <= tol::kCrossoverRelTol) {
      // Newton's step is below the tolerance: done, even when t - newton rounds onto or past a
      // bracket end (an end that is the crossing to rounding: bisecting towards it from the
      // other side would take some 40 halvings). The values are carried there from this point
      // (first order: the move is at most the tolerance).
      const double moved_to = std::clamp(t - newton, ta, tb);
      extrapolate = t - moved_to;
      t = moved_to;
      converged = true;
      break;
    }
    // Halley's step newton / (1 - newton g'' / (2 g')), g'' from the per-root terms, where its
    // correction is modest (at most half the Newton step); else Newton's.
    const double correction = dg != 0.0 ? 0.5 * newton * d2g / dg : 0.0;
    const bool halley = derivatives_trusted && p.curvature_known && std::abs(correction) <= 0.5;
    const double step = halley ? newton / (1.0 - correction) : newton;
    double next = t - step;
    const bool step_inside = next > ta && next < tb;
    // Fast convergence seen (the step shrank at least tenfold): the step after this one would be
    // about step r^2 (r = step / prev_step; C e^2, C estimated from the last two steps, Newton's
    // rate, which bounds Halley's: C e^3 is smaller still). When that is below a thousandth of the
    // tolerance, the new point is the crossing to rounding: stop there without evaluating it,
    // provided its values follow from this point's to second order within rounding (the third-order
    // term, step^3 / 6 times the third derivative of ln|L| and of the phase from the curvatures at
    // the last two points, below 1e-17).
    if (derivatives_trusted && step_inside && prev_step > 0.0 &&
        std::abs(step) <= 0.1 * prev_step && p.curvature_known && prev_known) {
      const double r = std::abs(step) / prev_step;
      const double rate = r * r;  // Newton's rate: an upper bound after Halley steps
      const double dt = std::abs(t - prev_t);
      const double third =
          std::max(std::abs(p.d2log_magnitude_dt2 - prev_cl), std::abs(p.d2phase_dt2 - prev_cp)) /
          dt;
      const double size = std::abs(step);
      if (size * rate <= 1e-3 * tol::kCrossoverRelTol &&
          size * size * size * third / 6.0 <= 1e-17) {
        t = next;
        extrapolate = step;
        converged = true;
        break;
      }
    }
    prev_step = step_inside ? std::abs(step) : 0.0;
    prev_known = p.curvature_known;
    prev_t = t;
    prev_cl = p.d2log_magnitude_dt2;
    prev_cp = p.d2phase_dt2;
    if (!step_inside) next = 0.5 * (ta + tb);
    const double moved = std::abs(next - t);
    if (moved <= tol::kCrossoverRelTol || tb - ta <= tol::kCrossoverRelTol) {
      extrapolate = t - next;  // at most the tolerance (or the bracket's width): first order
      t = next;
      converged = true;
      break;
    }
    t = next;
  }
  Crossing c;
  c.omega_rad_s = std::exp(t);
  c.level = level;
  c.direction = gb > ga ? 1 : -1;
  c.converged = converged;
  if (!converged || (gain && !phase_each)) {
    // The phase at a gain crossing whose bracket is too wide; after 100 steps, the last point.
    EvaluateAt(&p, c.omega_rad_s, gain, true, false, false, bracket_lo(), bracket_hi(), rational_lo,
               rational_hi, a, b);
    extrapolate = 0.0;  // evaluated at the crossing itself
  }
  // Carried past the last point by the step, to second order (extrapolate = 0: the point itself).
  const double half_square = 0.5 * extrapolate * extrapolate;
  c.log_magnitude = (gain ? p.log_magnitude : p.response.LogMagnitude()) -
                    extrapolate * p.dlog_magnitude_dt + half_square * p.d2log_magnitude_dt2;
  c.phase_rad = p.phase_rad - extrapolate * p.dphase_dt + half_square * p.d2phase_dt2;
  (gain ? out_.gain : out_.phase).push_back(c);
}

void Search::Process(Kind kind, const std::vector<int>& chain) {
  std::vector<SearchStorage::Interval>& stack = stack_;  // kept: no allocation once grown
  stack.clear();
  for (std::size_t i = chain.size(); i-- > 1;) stack.push_back({chain[i - 1], chain[i]});
  const double slack = tol::kEnvelopeSlack;
  while (!stack.empty()) {
    if (++out_.intervals > tol::kSearchMaxIntervals) {
      out_.capped = true;
      return;
    }
    const SearchStorage::Interval it = stack.back();
    stack.pop_back();
    const int a = it.a;
    const int b = it.b;
    const double wa = nodes_.W(a);
    const double wb = nodes_.W(b);
    if (kind == Kind::kPhase && (wb <= req_.phase_lo_rad_s || wa >= req_.phase_hi_rad_s) &&
        nodes_.Side(a) == 0 && nodes_.Side(b) == 0) {
      // Outside the reported range only crossings with |L| >= 1 matter (Nyquist).
      const Envelope g = nodes_.Bounds(Kind::kGain, a, b);
      if (nodes_.LogMag(a) + g.up < -slack) continue;
    }
    const Envelope e = nodes_.Bounds(kind, a, b);
    const double fa = nodes_.Value(kind, a);
    const double fb = nodes_.Value(kind, b);
    const double lo_v = fa - e.down - slack;
    const double hi_v = fa + e.up + slack;
    double kmin = 0.0;
    double kmax = 0.0;
    if (kind == Kind::kGain) {
      if (!(lo_v <= 0.0 && 0.0 <= hi_v)) continue;
    } else {
      kmin = std::ceil((lo_v + kPi) / kTwoPi);
      kmax = std::floor((hi_v + kPi) / kTwoPi);
      if (!(kmin <= kmax)) continue;
    }
    auto level_of = [&](double k) { return kind == Kind::kGain ? 0.0 : -kPi + kTwoPi * k; };
    if (e.up == 0.0 && e.down == 0.0) {
      for (double k = kmin; k <= kmax; k += 1.0) {
        if (std::abs(fa - level_of(k)) <= slack) {
          (kind == Kind::kGain ? out_.gain_on_level : out_.phase_on_level).push_back({wa, wb});
        }
      }
      continue;
    }
    const bool monotone = e.dmin > 0.0 || e.dmax < 0.0;
    const bool tiny = wb <= wa * (1.0 + tol::kSearchMinRelWidth);
    if (!monotone && !tiny) {
      const int m = nodes_.Add(std::sqrt(wa * wb), 0);
      stack.push_back({m, b});
      stack.push_back({a, m});
      continue;
    }
    for (double k = kmin; k <= kmax; k += 1.0) {
      const double level = level_of(k);
      const double ga = fa - level;
      const double gb = fb - level;
      if ((ga < 0.0 && gb >= 0.0) || (ga > 0.0 && gb <= 0.0)) {
        Refine(kind, a, b, level, ga, gb, monotone);
      } else if (!monotone && std::min(std::abs(ga), std::abs(gb)) <= tol::kTangentCrossing) {
        Crossing c;
        c.omega_rad_s = std::abs(ga) <= std::abs(gb) ? wa : wb;
        c.level = level;
        c.direction = 0;
        c.log_magnitude = JwResponse(loop_, c.omega_rad_s).LogMagnitude();
        c.phase_rad = LoopPhaseRad(loop_, f_, c.omega_rad_s);
        (kind == Kind::kGain ? out_.gain : out_.phase).push_back(c);
      }
    }
  }
}

// Nodes approaching the axis mode at b from `side` until the gap to b is proven free of gain
// crossings; ascending in omega.
std::vector<int> Search::GainChainAt(double b, int side, const AxisMode& mode,
                                     const std::vector<double>& breakpoints) {
  const int limit = nodes_.Add(b, side);
  auto at_b = [&](int i) {
    const RootTerm& t = nodes_.Term(i);
    return t.re == 0.0 && std::abs(t.im) == b;
  };
  std::vector<int> chain;
  double eta = 1e-6;
  bool ok = false;
  for (int it = 0; it < 5 && !ok; ++it, eta *= 1e-2) {
    const double w = b * (1.0 + side * eta);
    const int id = nodes_.Add(w, 0);
    chain.push_back(id);
    const double lo = std::min(w, b);
    const double hi = std::max(w, b);
    const bool breakpoint_inside =
        std::any_of(breakpoints.begin(), breakpoints.end(),
                    [&](double x) { return x > lo && x < hi && x != b; });
    if (breakpoint_inside) continue;
    const Envelope e = nodes_.Bounds(Kind::kGain, id, limit, at_b);
    if (mode.poles > 0) {
      ok = nodes_.LogMag(id) - e.down > tol::kEnvelopeSlack;
    } else {
      ok = nodes_.LogMag(id) + e.up < -tol::kEnvelopeSlack;
    }
  }
  if (!ok) {
    out_.notes.push_back("a gain crossover within " + locus::Format(eta * 100.0, 3) +
                         " relative of the j omega axis " + (mode.poles > 0 ? "pole" : "zero") +
                         " at " + locus::Format(b) + " rad/s cannot be excluded");
  }
  if (side > 0) std::reverse(chain.begin(), chain.end());
  return chain;
}

SearchResult Search::Run() {
  const double lo = req_.lo_rad_s;
  const double hi = req_.hi_rad_s;
  if (f_.zero_loop || !(hi > lo)) return out_;
  std::vector<double>& grid = grid_;
  grid.clear();
  const double decades = std::log10(hi / lo);
  const int count =
      std::max(2, static_cast<int>(std::ceil(decades * tol::kSearchPointsPerDecade)) + 1);
  const double delay_step =
      f_.delay_s > 0.0 ? tol::kSearchDelayStepFraction * kPi / f_.delay_s : 0.0;
  const double delay_points =
      f_.delay_s > 0.0 ? std::floor(hi / delay_step) - std::ceil(lo / delay_step) + 1.0 : 0.0;
  const bool delay_grid = f_.delay_s > 0.0 && delay_points <= tol::kSearchMaxDelayPoints;
  const std::vector<double>& breakpoints = breakpoints_;
  f_.Breakpoints(lo, hi, &breakpoints_);
  grid.reserve(static_cast<std::size_t>(count) + breakpoints.size() + 4 +
               (delay_grid ? static_cast<std::size_t>(std::max(delay_points, 0.0)) + 1 : 0));
  for (int i = 0; i < count; ++i) {
    grid.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (count - 1)));
  }
  grid.front() = lo;
  grid.back() = hi;
  grid.insert(grid.end(), breakpoints.begin(), breakpoints.end());
  if (delay_grid) {
    for (double k = std::ceil(lo / delay_step); k * delay_step < hi; k += 1.0) {
      grid.push_back(k * delay_step);
    }
  }
  for (double w :
       {req_.gain_lo_rad_s, req_.gain_hi_rad_s, req_.phase_lo_rad_s, req_.phase_hi_rad_s}) {
    if (w > lo && w < hi) grid.push_back(w);
  }
  std::vector<double> axis;
  for (const AxisMode& m : f_.axis_modes) {
    if (m.omega_rad_s > lo && m.omega_rad_s < hi) axis.push_back(m.omega_rad_s);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  grid.erase(std::remove_if(grid.begin(), grid.end(),
                            [&](double w) {
                              return std::find(axis.begin(), axis.end(), w) != axis.end() ||
                                     w < lo || w > hi;
                            }),
             grid.end());
  nodes_.Reserve(2 * grid.size() + 8 * axis.size() + 64);
  out_.gain.reserve(8);
  out_.phase.reserve(16);
  stack_.reserve(64);
  chain_.reserve(grid.size() + 16);
  // The grid's nodes are the store's first: grid[i] is node i (grid_id).
  for (const double w : grid) nodes_.Add(w, 0);
  auto grid_id = [](std::size_t i) { return static_cast<int>(i); };

  // The segments' ends: lo, the axis modes inside, hi (bound(s) for s = 0 .. axis.size() + 1).
  const std::size_t bound_count = axis.size() + 2;
  auto bound = [&](std::size_t s) {
    return s == 0 ? lo : (s + 1 == bound_count ? hi : axis[s - 1]);
  };
  auto is_axis = [&](double w) { return std::find(axis.begin(), axis.end(), w) != axis.end(); };
  auto mode_at = [&](double w) {
    return *std::find_if(f_.axis_modes.begin(), f_.axis_modes.end(),
                         [&](const AxisMode& m) { return m.omega_rad_s == w; });
  };

  for (std::size_t s = 0; s + 1 < bound_count; ++s) {
    const double s0 = bound(s);
    const double s1 = bound(s + 1);
    if (req_.phase) {
      std::vector<int>& chain = chain_;
      chain.clear();
      if (is_axis(s0)) chain.push_back(nodes_.Add(s0, 1));
      for (std::size_t i = 0; i < grid.size(); ++i) {
        if (grid[i] >= s0 && grid[i] <= s1) chain.push_back(grid_id(i));
      }
      if (is_axis(s1)) chain.push_back(nodes_.Add(s1, -1));
      Process(Kind::kPhase, chain);
    }
    if (req_.gain) {
      const double g0 = std::max(s0, req_.gain_lo_rad_s);
      const double g1 = std::min(s1, req_.gain_hi_rad_s);
      if (!(g1 > g0)) continue;
      std::vector<int> left;
      std::vector<int> right;
      if (g0 == s0 && is_axis(s0)) left = GainChainAt(s0, 1, mode_at(s0), breakpoints);
      if (g1 == s1 && is_axis(s1)) right = GainChainAt(s1, -1, mode_at(s1), breakpoints);
      const double inner_lo = left.empty() ? g0 : nodes_.W(left.back());
      const double inner_hi = right.empty() ? g1 : nodes_.W(right.front());
      std::vector<int>& chain = chain_;
      chain.assign(left.begin(), left.end());
      for (std::size_t i = 0; i < grid.size(); ++i) {
        const bool inside = left.empty() ? grid[i] >= inner_lo : grid[i] > inner_lo;
        const bool below = right.empty() ? grid[i] <= inner_hi : grid[i] < inner_hi;
        if (inside && below) chain.push_back(grid_id(i));
      }
      chain.insert(chain.end(), right.begin(), right.end());
      Process(Kind::kGain, chain);
    }
  }
  auto by_omega = [](const Crossing& x, const Crossing& y) {
    return x.omega_rad_s < y.omega_rad_s;
  };
  for (auto* list : {&out_.gain, &out_.phase}) {
    std::sort(list->begin(), list->end(), by_omega);
    // A tangent crossing can be seen from two neighbouring tiny intervals: keep one. Two
    // crossings of opposite directions are two crossings however close (|L| = 1 just below and
    // just above an undamped pole, 5e-12 apart for 1/(s^2 + 2e11 + 1)): never merged.
    list->erase(std::unique(list->begin(), list->end(),
                            [](const Crossing& x, const Crossing& y) {
                              const bool opposite = x.direction != 0 && y.direction != 0 &&
                                                    x.direction != y.direction;
                              return !opposite && x.level == y.level &&
                                     std::abs(x.omega_rad_s - y.omega_rad_s) <=
                                         1e-10 * y.omega_rad_s;
                            }),
                list->end());
  }
  out_.nodes = nodes_.Count();
  out_.max_phase_correction_rad = nodes_.MaxCorrection();
  if (out_.capped) {
    out_.notes.push_back("the crossing search stopped after " +
                         std::to_string(tol::kSearchMaxIntervals) +
                         " intervals: the crossover lists may be incomplete");
  }
  return std::move(out_);  // Run is called once per Search
}

}  // namespace

SearchResult FindCrossings(const TransferFunction& g, const LoopFactors& f,
                           const SearchRequest& request) {
  SearchStorageLease storage;
  Search search(g, f, request, &storage.Get());
  return search.Run();
}

}  // namespace locus::detail
