// The tracer's orchestration: branch starts at the poles, breakaway and escape events, and the
// automatic end of the range (the checkpoints are in root_locus_checkpoints.cpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

namespace {

double Factorial(int n) {
  double f = 1.0;
  for (int k = 2; k <= n; ++k) f *= k;
  return f;
}

// Radius around a special point s0 (a pole where branches start, a breakaway point) within which
// the straight segments from s0 to its mu branches stay within half the chord tolerance.
// Locally C(s0 + u) + delta N(s0 + u) = alpha u^mu + gamma u^(mu+1) + beta delta + eta u delta
// + ... (at a pole alpha = D_1(s0) with D = (s - s0)^mu D_1, gamma = D_1'(s0); at a breakaway
// point alpha = C^(mu)/mu!, gamma = C^(mu+1)/(mu+1)!; beta = N(s0), eta = N'(s0)), so along a
// branch u = a1 t + a2 t^2 + ..., t = |delta|^(1/mu), with a1^mu = -sign(delta) beta/alpha and
// a2 = -a1^2 q / mu, q = gamma/alpha - eta/beta. The segment from s0 to the point at radius
// r = |a1| t misses that curve by about |Im(a2 conj(a1))| t^2 / (4 |a1|) = r^2 |Im(e q)| /
// (4 mu), e = a1/|a1|: zero for a branch along which q keeps the direction (a real branch of a
// real loop). Directions: the mu-th roots of -x for each x in `coeff_signed` (beta/alpha times
// the signs of delta taken). The expansion holds only well inside the distance d to the other
// roots: the radius is at most kZoneReach d / 3 (the law zone of the branches) and at least
// `floor`.
double SegmentRadius(Complex q, int mu, std::initializer_list<Complex> coeff_signed, double d,
                     double floor, double chord, double scale) {
  double kappa = 0.0;
  for (Complex x : coeff_signed) {
    if (x == 0.0 || !std::isfinite(std::abs(x))) continue;
    const double phi = std::arg(-x) / mu;
    for (int k = 0; k < mu; ++k) {
      const double th = phi + 2.0 * std::numbers::pi * k / mu;
      const Complex e(std::cos(th), std::sin(th));
      kappa = std::max(kappa, std::abs((e * q).imag()) / mu);
    }
  }
  double r = kZoneReach * d / 3.0;
  if (std::isfinite(kappa) && kappa > 0.0) r = std::min(r, std::sqrt(2.0 * chord * scale / kappa));
  if (!std::isfinite(r)) r = floor;
  return std::max(r, floor);
}

}  // namespace

void Tracer::ComputeConvergenceBounds() {
  conv_lo_ = set_.branch_point_min;
  conv_hi_ = set_.branch_point_max;
}

std::optional<std::vector<Complex>> Tracer::OtherRoots(
    const Polynomial& c, const std::vector<BreakawayPoint>& breakaways, std::size_t first,
    std::size_t last) {
  // The roots of C = D + K_b N that BuildEvents measures distances to: C with the group's
  // multiple roots divided out, (s - s_b)^mu for each, is rooted (a polynomial without clusters)
  // and the group's points are added back, each once (a distance to a point is the distance to
  // its cluster). The full re-solve of C with its multiple roots instead when the divisor is
  // not real (a complex point without its conjugate) or leaves a remainder above the rounding
  // (nullopt: the caller re-solves).
  std::vector<Complex> points, multiple;
  for (std::size_t k = first; k < last; ++k) {
    points.push_back(breakaways[k].s);
    for (int m = 0; m < breakaways[k].multiplicity; ++m) multiple.push_back(breakaways[k].s);
  }
  if (static_cast<int>(multiple.size()) > c.Degree()) return std::nullopt;
  for (Complex z : points) {
    if (z.imag() == 0.0) continue;
    if (std::find(points.begin(), points.end(), std::conj(z)) == points.end()) return std::nullopt;
  }
  const Polynomial::DivMod qr = c.Divide(Polynomial::FromRoots(multiple));
  double size = 0.0, rest = 0.0;
  for (double a : c.Ascending()) size = std::max(size, std::abs(a));
  for (double a : qr.remainder.Ascending()) rest = std::max(rest, std::abs(a));
  if (!(rest <= 1e-8 * size)) return std::nullopt;
  Spend(loop_.n, Gain(std::abs(breakaways[first].gain)));  // as a re-solve
  std::vector<Complex> out =
      qr.quotient.Degree() > 0 ? LocusRoots(qr.quotient).All() : std::vector<Complex>{};
  out.insert(out.end(), points.begin(), points.end());
  return out;
}

void Tracer::BuildEvents(const std::vector<BreakawayPoint>& breakaways, double gain_min) {
  const double radius = tol::kLocusStartRadius * std::sqrt(set_.chord);
  const Polynomial num1 = breakaways.empty() ? Polynomial() : loop_.num.Derivative();  // N'
  std::vector<double> dist;
  for (std::size_t i = 0; i < breakaways.size();) {
    std::size_t j = i + 1;
    const double k0 = std::abs(breakaways[i].gain);
    while (j < breakaways.size() && std::abs(std::abs(breakaways[j].gain) - k0) <= 1e-6 * k0) ++j;
    Event e;
    double sum = 0.0;
    for (std::size_t k = i; k < j; ++k) sum += std::abs(breakaways[k].gain);
    e.gain = Gain(sum / static_cast<double>(j - i));
    e.delta = 0.1 * std::abs(e.gain);
    const Polynomial c = loop_.den + e.gain * loop_.num;
    const std::optional<std::vector<Complex>> others = OtherRoots(c, breakaways, i, j);
    const std::vector<Complex> roots = others ? *others : Resolve(std::abs(e.gain), true);
    for (std::size_t k = i; k < j; ++k) {
      const BreakawayPoint& bp = breakaways[k];
      // C^(mu) and its derivative C^(mu+1) (the same passes as c.Derivative(mu + 1)), N at s_b.
      const Polynomial cd = c.Derivative(bp.multiplicity);
      const Complex cmu = cd.Evaluate(bp.s);
      const Complex nv = loop_.num.Evaluate(bp.s);
      Complex coeff = Factorial(bp.multiplicity) * nv / cmu;
      if (!std::isfinite(coeff.real()) || coeff == 0.0) {
        Note("the breakaway point " + locus::Format(bp.s) +
             " has no usable local expansion; the branches are traced through it");
        continue;
      }
      if (bp.s.imag() == 0.0) coeff = coeff.real();
      dist.clear();
      for (Complex r : roots) dist.push_back(std::abs(r - bp.s));
      std::sort(dist.begin(), dist.end());
      // The nearest root outside bp's own cluster: bp itself is in `others` once, at distance
      // 0; a re-solve has the cluster's mu roots nearest.
      const std::size_t own = others ? 1 : static_cast<std::size_t>(bp.multiplicity);
      const double d = dist.size() > own ? dist[own] : loop_.scale;
      // The branches through s_b: u = s - s_b with u^mu = -(K - K_b) coeff to first order.
      const Complex gamma = cd.Derivative().Evaluate(bp.s) / Factorial(bp.multiplicity + 1);
      const Complex q = gamma / (cmu / Factorial(bp.multiplicity)) - num1.Evaluate(bp.s) / nv;
      const double r = SegmentRadius(q, bp.multiplicity, {coeff, -coeff}, d, radius * d, set_.chord,
                                     loop_.LocalScale(bp.s));
      e.delta = std::min(e.delta, std::pow(r, bp.multiplicity) / std::abs(coeff));
      e.points.push_back({bp.s, bp.multiplicity, coeff, kZoneReach * d});
    }
    if (!e.points.empty()) events_.push_back(e);
    i = j;
  }
  escape_radius_ = tol::kLocusEscapeRadius * loop_.scale;
  if (loop_.m == loop_.n && loop_.n >= 1) {
    const double k_star = -loop_.den[loop_.n] / loop_.num[loop_.n];
    const double a_star = loop_.den[loop_.n - 1] + k_star * loop_.num[loop_.n - 1];
    if (k_star * loop_.sign > 0.0) {
      if (a_star == 0.0) {
        Note("at K* = " + locus::Format(k_star) +
             " two branches leave to infinity at once; they are traced as far as they go");
      } else {
        Event e;
        e.escape = true;
        e.gain = k_star;
        escape_gain_ = k_star;
        e.delta = std::min(0.1 * std::abs(k_star),
                           std::abs(a_star) / (std::abs(loop_.num[loop_.n]) * escape_radius_));
        events_.push_back(e);
      }
    }
  }
  std::sort(events_.begin(), events_.end(),
            [](const Event& a, const Event& b) { return std::abs(a.gain) < std::abs(b.gain); });
  // Windows must not overlap each other nor contain gain_min.
  for (std::size_t k = 0; k < events_.size(); ++k) {
    const double g = std::abs(events_[k].gain);
    if (k > 0)
      events_[k].delta = std::min(events_[k].delta, 0.25 * (g - std::abs(events_[k - 1].gain)));
    if (k + 1 < events_.size())
      events_[k].delta = std::min(events_[k].delta, 0.25 * (std::abs(events_[k + 1].gain) - g));
    if (gain_min > 0.0 && gain_min != g)
      events_[k].delta = std::min(events_[k].delta, 0.5 * std::abs(g - gain_min));
  }
}

void Tracer::Start(double first_sync_mag) {
  const double radius = tol::kLocusStartRadius * std::sqrt(set_.chord);
  const auto& poles = loop_.fden.factors;
  branches_.reserve(branches_.size() + static_cast<std::size_t>(std::max(loop_.n, 0)));
  // The branch a simple pole above the real axis started from its corrected expansion: its
  // conjugate pole's branch is that one's mirror image (PairMirrors pairs the two and SyncMirror
  // copies the upper one's nodes conjugated, those of the start among them), so it starts at the
  // conjugated node instead of correcting the conjugated expansion again.
  std::vector<std::size_t> upper_start(poles.size(), std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const Complex p = poles[i].root;
    const int mu = poles[i].multiplicity;
    if (!mirrors_off_ && mu == 1 && p.imag() < 0.0) {
      std::size_t j = 0;
      while (j < i && !(poles[j].multiplicity == 1 && poles[j].root.real() == p.real() &&
                        poles[j].root.imag() == -p.imag()))
        ++j;
      if (j < i && upper_start[j] < branches_.size()) {
        const Branch& up = branches_[upper_start[j]];
        Branch b;
        b.nodes.reserve(kNodesReserved);
        b.nodes.push_back(up.nodes[0]);
        b.nodes[0].s = p;
        b.nodes.push_back(Conjugated(up.nodes[1]));
        b.pole = static_cast<int>(i);
        b.leave = Law{p, 0.0, 1.0};
        b.leave_reach = up.leave_reach;
        b.leave_limit = up.leave_limit;
        branches_.push_back(std::move(b));
        continue;
      }
    }
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < poles.size(); ++j)
      if (j != i) d = std::min(d, Modulus(p - poles[j].root));
    for (const Factor& z : loop_.fnum.factors) d = std::min(d, Modulus(p - z.root));
    if (!std::isfinite(d)) d = loop_.scale;
    Complex c = loop_.fnum.Value(p).Ratio(loop_.fden.ValueWithout(p, i));  // N(p) / D_1(p)
    if (p.imag() == 0.0) c = c.real();
    if (!std::isfinite(std::abs(c)) || c == 0.0) {
      Note("the pole " + locus::Format(p) + " is also a zero of G; its branches stay there");
      continue;
    }
    // q = D_1'/D_1 - N'/N at p, from the factors (see SegmentRadius).
    Complex q = 0.0;
    for (std::size_t j = 0; j < poles.size(); ++j)
      if (j != i) q += static_cast<double>(poles[j].multiplicity) / (p - poles[j].root);
    for (const Factor& z : loop_.fnum.factors)
      q -= static_cast<double>(z.multiplicity) / (p - z.root);
    const double reach =
        SegmentRadius(q, mu, {loop_.sign * c}, d, radius * d, set_.chord, loop_.LocalScale(p));
    // The gain where the branch leaves the reach of its start expansion, formed as a log: a
    // gain below the limits of gains (it would underflow, the trace start at t = -inf) is
    // refused by name.
    const double log_mag0 = mu * std::log(reach) - std::log(std::abs(c));
    double mag0 = std::pow(reach, mu) / std::abs(c);
    if (!(mag0 >= std::numeric_limits<double>::min() && mag0 <= limits::kMaxGain))
      mag0 = std::exp(std::min(log_mag0, std::log(limits::kMaxGain)));  // pow under/overflowed
    mag0 = std::min(mag0, 0.5 * first_sync_mag);
    if (std::isfinite(conv_lo_)) mag0 = std::min(mag0, 0.25 * conv_lo_);
    if (!(log_mag0 >= std::log(limits::kMinGain)) || !(mag0 >= 0.5 * limits::kMinGain)) {
      throw InputError(
          {.input = "loop"},
          "the branches leave the pole " + locus::Format(p) + " at gains near K = 1e" +
              std::to_string(
                  std::lround((log_mag0 < std::log(limits::kMinGain) ? log_mag0 : std::log(mag0)) /
                              std::numbers::ln10)) +
              ", below the smallest gain the trace resolves (" + locus::Format(limits::kMinGain) +
              "): the gain scale of G is beyond double precision; scale G by a constant so "
              "that its gain is near 1");
    }
    const double gain0 = Gain(mag0), t0 = std::log(mag0);
    const bool real_input = p.imag() == 0.0 && c.imag() == 0.0;
    for (Complex rt : MuthRoots(-gain0 * c, mu, real_input)) {
      const bool real = real_input && rt.imag() == 0.0;
      std::optional<Node> n = Correct(p + rt, t0, gain0, real, 0.5 * std::abs(rt));
      if (n && mu == 1 && p.imag() > 0.0) upper_start[i] = branches_.size();
      if (!n) {
        Note("the start of a branch at the pole " + locus::Format(p) +
             " needed a full re-solve (the local expansion did not converge)");
        const std::vector<Complex> roots = Resolve(mag0);
        Complex best = roots.empty() ? p + rt : roots.front();
        for (Complex r : roots)
          if (std::abs(r - p - rt) < std::abs(best - p - rt)) best = r;
        n = MakeNode(best, t0, gain0, real && best.imag() == 0.0,
                     EvaluateCharacteristic(loop_, best, gain0));
      }
      Branch b;
      Node start;
      start.t = -std::numeric_limits<double>::infinity();
      start.gain = 0.0;
      start.s = p;
      start.real = p.imag() == 0.0;
      start.special = true;
      b.nodes.reserve(kNodesReserved);
      b.nodes.push_back(start);
      b.nodes.push_back(*n);
      b.pole = static_cast<int>(i);
      b.leave = Law{p, 0.0, 1.0 / mu};
      b.leave_reach = 0.1 * d;
      b.leave_limit = std::isfinite(conv_lo_) ? 0.5 * conv_lo_ : 0.0;
      branches_.push_back(std::move(b));
    }
  }
  // The branches leaving conjugate poles (or a real multiple pole) on conjugate roots: the lower
  // one of each pair mirrors the upper one (root_locus_mirror.cpp).
  std::vector<std::pair<std::size_t, std::size_t>> fresh;
  for (std::size_t i = 0; i < branches_.size(); ++i) fresh.emplace_back(i, 0);
  PairMirrors(fresh);
}

void Tracer::OutsAndAssignment(const Event& e, const EventPoint& p,
                               const std::vector<std::size_t>& in, std::vector<Node>* outs_ptr,
                               std::vector<int>* col) {
  // The branches leaving p: its local expansion's mu roots corrected (a full re-solve's roots
  // nearest p when they are not distinct), assigned to the arriving branches by the least turn.
  std::vector<Node>& outs = *outs_ptr;
  const double t_post = std::log(e.PostMag());
  const double gain_post = Gain(e.PostMag());
  const bool real_input = p.s.imag() == 0.0 && p.c.imag() == 0.0;
  for (Complex rt : MuthRoots(-(gain_post - e.gain) * p.c, p.mu, real_input)) {
    const bool real = real_input && rt.imag() == 0.0;
    if (std::optional<Node> n = Correct(p.s + rt, t_post, gain_post, real, 0.5 * std::abs(rt)))
      outs.push_back(*n);
  }
  bool distinct = static_cast<int>(outs.size()) == p.mu;
  for (std::size_t i = 0; distinct && i < outs.size(); ++i)
    for (std::size_t j = i + 1; j < outs.size(); ++j)
      if (std::abs(outs[i].s - outs[j].s) <= tol::kLocusDistinct * loop_.LocalScale(p.s))
        distinct = false;
  if (!distinct) {
    outs.clear();
    std::vector<Complex> roots = Resolve(e.PostMag());
    std::sort(roots.begin(), roots.end(),
              [&](Complex x, Complex y) { return std::abs(x - p.s) < std::abs(y - p.s); });
    for (std::size_t k = 0; k < roots.size() && static_cast<int>(k) < p.mu; ++k) {
      const bool real = roots[k].imag() == 0.0;
      outs.push_back(MakeNode(roots[k], t_post, gain_post, real,
                              EvaluateCharacteristic(loop_, roots[k], gain_post)));
    }
    Note("the branches leaving the breakaway point " + locus::Format(p.s) +
         " were taken from a full re-solve");
  }
  const std::size_t size = std::max(in.size(), outs.size());
  std::vector<std::vector<double>> cost(size, std::vector<double>(size, 10.0));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Complex dir_in = p.s - branches_[in[i]].Last().s;
    for (std::size_t j = 0; j < outs.size(); ++j) {
      const Complex dir_out = outs[j].s - p.s;
      cost[i][j] = (dir_in == 0.0 || dir_out == 0.0) ? 0.0 : std::abs(std::arg(dir_out / dir_in));
    }
  }
  *col = Assign(cost);
}

void Tracer::ProcessEvent(const Event& e) {
  const double t_pre = std::log(e.PreMag()), t_post = std::log(e.PostMag());
  const double gain_post = Gain(e.PostMag());
  if (e.escape) {
    Branch* out = nullptr;
    for (Branch& b : branches_) {
      if (!b.active || b.Last().t != t_pre) continue;
      if (!out || std::abs(b.Last().s) > std::abs(out->Last().s)) out = &b;
    }
    // The escaping branch is real; were it one of a mirrored pair, both go on traced alone.
    if (out && (out->mirror >= 0 || out->mirrored_by >= 0)) {
      DissolveMirrors();
      out = nullptr;
      for (Branch& b : branches_) {
        if (!b.active || b.Last().t != t_pre) continue;
        if (!out || std::abs(b.Last().s) > std::abs(out->Last().s)) out = &b;
      }
    }
    if (!out || std::abs(out->Last().s) < 0.1 * escape_radius_) {
      Note("no branch was found escaping to infinity at K* = " + locus::Format(e.gain));
      return;
    }
    out->end.kind = BranchEnd::Kind::kInfinity;
    out->active = false;
    const int n = loop_.n;
    const double a = loop_.den[n - 1] + gain_post * loop_.num[n - 1];
    const double l = loop_.den[n] + gain_post * loop_.num[n];
    const Complex guess = -a / l;
    const std::optional<Node> node = Correct(guess, t_post, gain_post, true, 0.5 * std::abs(guess));
    if (!node) {
      Note("the branch coming back from infinity after K* = " + locus::Format(e.gain) +
           " could not be started");
      return;
    }
    Branch b;
    b.nodes.reserve(kNodesReserved);
    b.nodes.push_back(*node);
    b.h = 0.5;
    branches_.push_back(std::move(b));
    Note("one branch leaves to infinity as K -> K* = " + locus::Format(e.gain) +
         " (lead(D) + K lead(N) = 0) and another comes back from infinity on the other side");
    return;
  }
  std::vector<char> used(branches_.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> fresh;  // (branch, its special node's index)
  // The points on or above the real axis first: a point below it whose conjugate was handled
  // and that the mirrors of the branches that arrived there reach is handled as its mirror.
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> order, point_of(branches_.size(), kNone);
  for (int below = 0; below < 2; ++below)
    for (std::size_t k = 0; k < e.points.size(); ++k)
      if ((e.points[k].s.imag() < 0.0) == (below == 1)) order.push_back(k);
  for (const std::size_t pk : order) {
    const EventPoint& p = e.points[pk];
    const double r_pre = std::pow(e.delta * std::abs(p.c), 1.0 / p.mu);
    std::vector<std::size_t> in;
    for (std::size_t i = 0; i < branches_.size(); ++i) {
      const Branch& b = branches_[i];
      if (used[i] || !b.active || b.Last().t != t_pre) continue;
      if (std::abs(b.Last().s - p.s) <= 3.0 * r_pre) in.push_back(i);
    }
    if (static_cast<int>(in.size()) != p.mu) {
      Note("at the breakaway point " + locus::Format(p.s) + " " + std::to_string(in.size()) +
           " branches arrived where " + std::to_string(p.mu) + " were expected");
    }
    // Mirrored: every branch here mirrors one that left the conjugate point, which it leaves on
    // the conjugate way out (the mirror of that point's assignment, ties included).
    bool mirrored = p.s.imag() < 0.0 && !in.empty();
    for (std::size_t i : in) {
      const int x = branches_[i].mirror;
      const std::size_t q = x >= 0 ? point_of[static_cast<std::size_t>(x)] : kNone;
      mirrored = mirrored && q != kNone && e.points[q].mu == p.mu &&
                 e.points[q].s.real() == p.s.real() && e.points[q].s.imag() == -p.s.imag();
    }
    std::vector<Node> outs;
    std::vector<int> col;
    if (mirrored) {
      for (std::size_t i : in) {
        outs.push_back(Conjugated(branches_[static_cast<std::size_t>(branches_[i].mirror)].Last()));
        col.push_back(static_cast<int>(outs.size()) - 1);
      }
    } else {
      OutsAndAssignment(e, p, in, &outs, &col);
    }
    for (std::size_t i = 0; i < in.size(); ++i) {
      const auto j = static_cast<std::size_t>(col[i]);
      if (j >= outs.size()) continue;
      Branch& b = branches_[in[i]];
      Node special;
      special.t = std::log(std::abs(e.gain));
      special.gain = e.gain;
      special.s = p.s;
      special.real = p.s.imag() == 0.0;
      special.special = true;
      b.nodes.push_back(special);
      b.nodes.push_back(outs[j]);
      b.law_failed_at = std::numeric_limits<std::size_t>::max();
      // The first Taylor step: s(t) about the way-out point is a series in t that converges
      // only within the distance ln(K_post / K_b) to the branch point behind it, so the step is
      // three quarters of that (at most 0.5). On the 266-locus corpus: 47,977 corrected steps
      // (3,919 rejected) -> 47,408 (2,883), and 6 branch jumps (repaired) -> 1 (a first step
      // beyond that distance had landed on another way out).
      const double radius = std::log(e.PostMag()) - std::log(std::abs(e.gain));
      b.h = radius > 0.0 ? std::min(0.5, 0.75 * radius) : 0.5;
      b.leave = Law{p.s, e.gain, 1.0 / p.mu};
      b.leave_reach = p.reach / 3.0;
      b.leave_limit = 0.0;
      used[in[i]] = 1;
      point_of[in[i]] = pk;
      fresh.emplace_back(in[i], b.nodes.size() - 2);
    }
  }
  // The branches through the event leave it on their own: the pairs they were in end there, and
  // those leaving on conjugate roots of conjugate (or one real) points are paired anew.
  for (const auto& [i, base] : fresh) {
    Branch& b = branches_[i];
    if (b.mirror >= 0) branches_[static_cast<std::size_t>(b.mirror)].mirrored_by = -1;
    if (b.mirrored_by >= 0) branches_[static_cast<std::size_t>(b.mirrored_by)].mirror = -1;
    b.mirror = b.mirrored_by = -1;
  }
  PairMirrors(fresh);
  // Symmetric still: every branch off the real axis has its partner.
  for (const Branch& b : branches_) {
    if (mirrors_off_) break;
    if (b.mirror < 0 && b.mirrored_by < 0 && b.Last().s.imag() != 0.0) DissolveMirrors();
  }
}

TraceOutput Tracer::Run(const std::vector<BreakawayPoint>& breakaways) {
  const std::size_t first_note = diag_->notes.size();
  ComputeConvergenceBounds();
  const bool automatic = set_.gain_max <= 0.0;
  double gmax = automatic ? set_.auto_gain_max : set_.gain_max;
  BuildEvents(breakaways, set_.gain_min);
  std::vector<Sync> syncs;
  if (set_.gain_min > 0.0) syncs.push_back({set_.gain_min, -1, false});
  for (std::size_t k = 0; k < events_.size(); ++k)
    if (events_[k].PostMag() < gmax)
      syncs.push_back({events_[k].PreMag(), static_cast<int>(k), false});
  syncs.push_back({gmax, -1, true});
  std::sort(syncs.begin(), syncs.end(), [](const Sync& a, const Sync& b) { return a.mag < b.mag; });
  Start(syncs.front().mag);
  double t_verified = -std::numeric_limits<double>::infinity();
  double t_separate = std::numeric_limits<double>::infinity();
  for (const Branch& b : branches_) {
    t_verified = std::max(t_verified, b.nodes[1].t);
    t_separate = std::min(t_separate, b.nodes[1].t);
  }
  int extensions = 0;
  for (std::size_t k = 0; k < syncs.size(); ++k) {
    if (!diag_->complete) break;
    const Sync sync = syncs[k];
    pending_ = sync.event >= 0 ? &events_[static_cast<std::size_t>(sync.event)] : nullptr;
    const double t_sync = std::log(sync.mag);
    for (std::size_t i = 0; i < branches_.size(); ++i)
      if (branches_[i].active && branches_[i].mirror < 0) AdvancePair(i, t_sync, sync.mag);
    VerifySegment(t_verified, sync.mag, t_separate);
    t_separate = t_sync;
    t_verified = t_sync;
    if (pending_) {
      ProcessEvent(*pending_);
      t_verified = std::log(pending_->PostMag());
      pending_ = nullptr;
    }
    if (!sync.gmax || !automatic || extensions >= kMaxExtensions) continue;
    bool open = false;
    for (const Branch& b : branches_)
      if (b.active && Classify(b).kind == BranchEnd::Kind::kOpen) open = true;
    if (!open) continue;
    ++extensions;
    const double next = 10.0 * gmax;
    for (std::size_t e = 0; e < events_.size(); ++e) {
      if (events_[e].PreMag() > gmax && events_[e].PostMag() < next)
        syncs.push_back({events_[e].PreMag(), static_cast<int>(e), false});
    }
    syncs.push_back({next, -1, true});
    gmax = next;
    std::sort(syncs.begin() + static_cast<long>(k) + 1, syncs.end(),
              [](const Sync& a, const Sync& b) { return a.mag < b.mag; });
  }
  TraceOutput out = Output(gmax);
  if (extensions >= kMaxExtensions) {
    Note("the automatic gain range stopped at K = " + locus::Format(Gain(gmax)) +
         " with branches not yet at their zeros or asymptotes");
  }
  FinishNotes(first_note);
  return out;
}

}  // namespace locus::detail::trace

namespace locus::detail {

TraceOutput TraceBranches(const LoopData& loop, const std::vector<BreakawayPoint>& breakaways,
                          const LocusAsymptotes& asymptotes, const TraceSettings& settings,
                          RootLocusDiagnostics* diag) {
  trace::Tracer tracer(loop, asymptotes, settings, diag);
  return tracer.Run(breakaways);
}

}  // namespace locus::detail
