// The tracer's orchestration: branch starts at the poles, breakaway and escape events, the
// checkpoints that prove the branches continuous, repairs, and the automatic end of the range.
#include <algorithm>
#include <cmath>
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

std::string BranchList(const std::vector<std::size_t>& idx) {
  std::string out;
  for (std::size_t i : idx) out += (out.empty() ? "" : ", ") + std::to_string(i);
  return out;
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

void Tracer::BuildEvents(const std::vector<BreakawayPoint>& breakaways, double gain_min) {
  const double radius = tol::kLocusStartRadius * std::sqrt(set_.chord);
  for (std::size_t i = 0; i < breakaways.size();) {
    std::size_t j = i + 1;
    const double k0 = std::abs(breakaways[i].gain);
    while (j < breakaways.size() && std::abs(std::abs(breakaways[j].gain) - k0) <= 1e-6 * k0) ++j;
    Event e;
    double sum = 0.0;
    for (std::size_t k = i; k < j; ++k) sum += std::abs(breakaways[k].gain);
    e.gain = Gain(sum / static_cast<double>(j - i));
    e.delta = 0.1 * std::abs(e.gain);
    const std::vector<Complex> roots = Resolve(std::abs(e.gain), true);
    const Polynomial c = loop_.den + e.gain * loop_.num;
    for (std::size_t k = i; k < j; ++k) {
      const BreakawayPoint& bp = breakaways[k];
      const Complex cmu = c.Derivative(bp.multiplicity).Evaluate(bp.s);
      Complex coeff = Factorial(bp.multiplicity) * loop_.num.Evaluate(bp.s) / cmu;
      if (!std::isfinite(coeff.real()) || coeff == 0.0) {
        Note("the breakaway point " + locus::Format(bp.s) +
             " has no usable local expansion; the branches are traced through it");
        continue;
      }
      if (bp.s.imag() == 0.0) coeff = coeff.real();
      std::vector<double> dist;
      for (Complex r : roots) dist.push_back(std::abs(r - bp.s));
      std::sort(dist.begin(), dist.end());
      const auto mu = static_cast<std::size_t>(bp.multiplicity);
      const double d = dist.size() > mu ? dist[mu] : loop_.scale;
      // The branches through s_b: u = s - s_b with u^mu = -(K - K_b) coeff to first order.
      const Complex gamma =
          c.Derivative(bp.multiplicity + 1).Evaluate(bp.s) / Factorial(bp.multiplicity + 1);
      const Complex q = gamma / (cmu / Factorial(bp.multiplicity)) -
                        loop_.num.Derivative().Evaluate(bp.s) / loop_.num.Evaluate(bp.s);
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
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const Complex p = poles[i].root;
    const int mu = poles[i].multiplicity;
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < poles.size(); ++j)
      if (j != i) d = std::min(d, std::abs(p - poles[j].root));
    for (const Factor& z : loop_.fnum.factors) d = std::min(d, std::abs(p - z.root));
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
      b.nodes = {start, *n};
      b.pole = static_cast<int>(i);
      b.leave = Law{p, 0.0, 1.0 / mu};
      b.leave_reach = 0.1 * d;
      b.leave_limit = std::isfinite(conv_lo_) ? 0.5 * conv_lo_ : 0.0;
      branches_.push_back(std::move(b));
    }
  }
}

std::optional<double> Tracer::Certify(double mag, const std::vector<Complex>& at) const {
  // Weierstrass corrections W_i = C(z_i) / (lead(C) prod_{j != i} (z_i - z_j)) of C = D + K N
  // at the located points, C(z_i) in the factored form with its rounding bound; the discs
  // |s - z_i| <= n |W_i|, when pairwise disjoint, hold one root each (root_locus_roots.cpp).
  const int n = loop_.n;
  if (n < 1 || static_cast<int>(at.size()) != n) return std::nullopt;
  const double eps = tol::kEps;
  const double gain = Gain(mag);
  const bool proper = loop_.m == n;
  const double lead = proper ? loop_.fden.lead + gain * loop_.fnum.lead : loop_.fden.lead;
  const double lead_err =
      proper ? 2.0 * eps * (std::abs(loop_.fden.lead) + std::abs(gain * loop_.fnum.lead)) : 0.0;
  if (!(std::abs(lead) > 2.0 * lead_err) || !std::isfinite(lead)) return std::nullopt;
  const double slack = (1.0 + 8.0 * n * eps) / (1.0 - lead_err / std::abs(lead));
  std::vector<double> radius(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    const Complex z = at[i];
    const ScaledComplex dv = loop_.fden.Value(z);
    ScaledComplex kv = loop_.fnum.Value(z);
    kv.mantissa *= gain;
    int e = dv.exponent;
    if (kv.mantissa != 0.0) e = dv.mantissa != 0.0 ? std::max(e, kv.exponent) : kv.exponent;
    const Complex d = dv.mantissa * std::ldexp(1.0, dv.exponent - e);
    const Complex k =
        kv.mantissa == 0.0 ? Complex(0.0) : kv.mantissa * std::ldexp(1.0, kv.exponent - e);
    ScaledComplex num;
    num.mantissa = Modulus(d + k) + 4.0 * (n + 2) * eps * (Modulus(d) + Modulus(k));
    num.exponent = e;
    ScaledComplex prod;
    prod.mantissa = lead;
    for (std::size_t j = 0; j < at.size(); ++j) {
      if (j == i) continue;
      if (at[j] == z) return std::nullopt;
      prod.Multiply(z - at[j]);
    }
    if (prod.mantissa == 0.0) return std::nullopt;
    radius[i] = n * Modulus(num.Ratio(prod)) * slack;
    if (!std::isfinite(radius[i])) return std::nullopt;
  }
  if (!DiscsDisjoint(at, radius)) return std::nullopt;
  double worst = 0.0;
  for (std::size_t i = 0; i < at.size(); ++i)
    worst = std::max(worst, radius[i] / loop_.LocalScale(at[i]));
  return worst;
}

std::vector<std::pair<std::size_t, Complex>> Tracer::LocateAll(double mag) const {
  const double t = std::log(mag);
  std::vector<std::pair<std::size_t, Complex>> out;
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    const Branch& b = branches_[i];
    if (b.nodes.empty() || b.Last().t < t) continue;
    if (const std::optional<Complex> s = Locate(b, t, mag)) out.emplace_back(i, *s);
  }
  return out;
}

std::vector<std::size_t> Tracer::Check(double mag, bool resolve, int decade) {
  const std::vector<std::pair<std::size_t, Complex>> located = LocateAll(mag);
  if (decade != kNoDecade) marks_[decade] = located;
  std::vector<std::size_t> who;
  std::vector<Complex> at;
  for (const auto& [i, s] : located) {
    who.push_back(i);
    at.push_back(s);
  }
  ++diag_->checkpoints;
  // The inclusion certificate: each located point in its own disc that provably holds exactly
  // one root of D + K N, so the branches sit on n distinct roots; the radii bound the distance
  // to those roots. Otherwise the distinctness test and the full re-solve below decide.
  if (const std::optional<double> bound = Certify(mag, at)) {
    ++diag_->certified;
    diag_->max_match_distance = std::max(diag_->max_match_distance, *bound);
    return {};
  }
  std::vector<char> dup(who.size(), 0);
  for (std::size_t i = 0; i < at.size(); ++i) {
    for (std::size_t j = i + 1; j < at.size(); ++j) {
      const double scale = std::max(loop_.LocalScale(at[i]), loop_.LocalScale(at[j]));
      if (Modulus(at[i] - at[j]) <= tol::kLocusDistinct * scale) dup[i] = dup[j] = 1;
    }
  }
  // The located points being pairwise distinct roots proves that no branch sits on another's;
  // the full re-solve measures how well they match and is what a repair draws on.
  const bool any_dup = std::find(dup.begin(), dup.end(), 1) != dup.end();
  const std::vector<Complex> roots = (resolve || any_dup) ? Resolve(mag) : std::vector<Complex>{};
  if (!roots.empty()) ++diag_->resolves;
  double match = 0.0;
  if (!roots.empty() && !at.empty()) {
    const std::size_t size = std::max(roots.size(), at.size());
    std::vector<std::vector<double>> cost(size, std::vector<double>(size, 0.0));
    double big = 0.0;
    for (std::size_t i = 0; i < at.size(); ++i)
      for (std::size_t j = 0; j < roots.size(); ++j) {
        cost[i][j] = Modulus(at[i] - roots[j]) / loop_.LocalScale(at[i]);
        big = std::max(big, cost[i][j]);
      }
    for (std::size_t i = 0; i < size; ++i)
      for (std::size_t j = 0; j < size; ++j)
        if (i >= at.size() || j >= roots.size()) cost[i][j] = 2.0 * big + 1.0;
    const std::vector<int> col = Assign(cost);
    for (std::size_t i = 0; i < at.size(); ++i) {
      const auto j = static_cast<std::size_t>(col[i]);
      if (j < roots.size()) match = std::max(match, cost[i][j]);
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < who.size(); ++i)
    if (dup[i]) out.push_back(who[i]);
  if (out.empty()) diag_->max_match_distance = std::max(diag_->max_match_distance, match);
  return out;
}

void Tracer::Rollback(Branch& b, double t_keep) {
  if (!diag_->complete) return;
  while (b.nodes.size() > 1 && b.Last().t > t_keep && !b.Last().special) b.nodes.pop_back();
  b.law_failed_at = std::numeric_limits<std::size_t>::max();
  b.h = std::min(b.h, 0.5);
  if (b.end.kind != BranchEnd::Kind::kInfinity) b.active = true;
}

void Tracer::HardRepair(const std::vector<std::size_t>& dups, double t_prev, double mag_cp,
                        double t_to, double mag_to) {
  const double t_cp = std::log(mag_cp);
  std::vector<Complex> pool = Resolve(mag_cp);
  // Roots claimed by the branches that are not in question.
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    if (std::find(dups.begin(), dups.end(), i) != dups.end()) continue;
    const Branch& b = branches_[i];
    if (b.nodes.empty() || b.Last().t < t_cp || pool.empty()) continue;
    const std::optional<Complex> s = Locate(b, t_cp, mag_cp);
    if (!s) continue;
    auto it = std::min_element(pool.begin(), pool.end(), [&](Complex x, Complex y) {
      return std::abs(x - *s) < std::abs(y - *s);
    });
    pool.erase(it);
  }
  std::vector<Complex> at;
  for (std::size_t i : dups) at.push_back(Locate(branches_[i], t_cp, mag_cp).value_or(0.0));
  const std::size_t size = std::max(pool.size(), at.size());
  if (pool.empty()) return;
  std::vector<std::vector<double>> cost(size, std::vector<double>(size, 1e300));
  for (std::size_t i = 0; i < at.size(); ++i)
    for (std::size_t j = 0; j < pool.size(); ++j) cost[i][j] = std::abs(at[i] - pool[j]);
  const std::vector<int> col = Assign(cost);
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto j = static_cast<std::size_t>(col[i]);
    if (j >= pool.size()) continue;
    if (std::abs(at[i] - pool[j]) <= tol::kLocusDistinct * loop_.LocalScale(at[i])) continue;
    if (!diag_->complete) return;
    Branch& b = branches_[dups[i]];
    Rollback(b, t_prev);
    const Complex r = pool[j];
    const bool real = r.imag() == 0.0;
    std::optional<Node> n = Correct(r, t_cp, Gain(mag_cp), real, 1e-6 * loop_.LocalScale(r));
    if (!n)
      n = MakeNode(r, t_cp, Gain(mag_cp), real, EvaluateCharacteristic(loop_, r, Gain(mag_cp)));
    n->jump = true;
    b.nodes.push_back(*n);
    ++diag_->discontinuities;
    Note("branch " + std::to_string(dups[i]) + " was moved to the unclaimed root " +
         locus::Format(r) + " at K = " + locus::Format(Gain(mag_cp)) +
         " (a discontinuity in the trace)");
    Advance(b, t_to, mag_to);
  }
}

void Tracer::VerifySegment(double t_from, double mag_to, double t_separate_from) {
  const double t_to = std::log(mag_to);
  std::vector<double> cps;
  std::vector<int> decades;
  const double ln10 = std::numbers::ln10;
  // The decade marks start no lower than the smallest normal double: a t_from of -inf (a
  // start at gain 0) would never end this loop.
  const double t_lo = std::max(t_from, std::log(std::numeric_limits<double>::min()));
  for (double j = std::floor(t_lo / ln10) + 1.0; j * ln10 < t_to; j += 1.0) {
    const double mag = std::pow(10.0, j);
    if (std::log(mag) > t_from && std::log(mag) < t_to) {
      cps.push_back(mag);
      decades.push_back(static_cast<int>(j));
    }
  }
  cps.push_back(mag_to);
  const double j_to = std::round(std::log10(mag_to));
  decades.push_back(std::abs(j_to) < 400.0 && std::pow(10.0, j_to) == mag_to
                        ? static_cast<int>(j_to)
                        : kNoDecade);
  std::vector<int> rounds(cps.size(), 0);
  for (std::size_t c = 0; c < cps.size();) {
    if (Spend(1, Gain(cps[c]))) break;
    const bool sync = c + 1 == cps.size();
    const bool resolve = sync || (++decade_checks_ % kResolveEvery == 0);
    const std::vector<std::size_t> dups = Check(cps[c], resolve, decades[c]);
    if (dups.empty()) {
      if (rounds[c] > 0) {
        ++diag_->jumps_repaired;
        rounds[c] = 0;
      }
      ++c;
      continue;
    }
    if (rounds[c] == 0) {
      ++diag_->jumps_detected;
      Note("branches " + BranchList(dups) + " were on one root at K = " +
           locus::Format(Gain(cps[c])) + "; traced again with tighter steps");
    }
    const double t_prev = c == 0 ? t_from : std::log(cps[c - 1]);
    if (rounds[c] < kRepairRounds) {
      ++rounds[c];
      for (std::size_t i : dups) {
        Branch& b = branches_[i];
        b.tighten = rounds[c];
        Rollback(b, t_prev);
        Advance(b, t_to, mag_to);
      }
      if (c > 0) {
        rounds[c - 1] = 0;
        --c;
      }
      continue;
    }
    HardRepair(dups, t_prev, cps[c], t_to, mag_to);
    // The repaired branches moved: their marks are located again.
    if (decades[c] != kNoDecade) marks_[decades[c]] = LocateAll(cps[c]);
    rounds[c] = 0;
    ++c;
  }
  for (Branch& b : branches_) b.tighten = 0;
  Separate(std::min(t_from, t_separate_from), t_to);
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
    b.nodes = {*node};
    b.h = 0.5;
    branches_.push_back(std::move(b));
    Note("one branch leaves to infinity as K -> K* = " + locus::Format(e.gain) +
         " (lead(D) + K lead(N) = 0) and another comes back from infinity on the other side");
    return;
  }
  std::vector<char> used(branches_.size(), 0);
  for (const EventPoint& p : e.points) {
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
    const bool real_input = p.s.imag() == 0.0 && p.c.imag() == 0.0;
    std::vector<Node> outs;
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
    const std::vector<int> col = Assign(cost);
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
      b.h = 0.5;
      b.leave = Law{p.s, e.gain, 1.0 / p.mu};
      b.leave_reach = p.reach / 3.0;
      b.leave_limit = 0.0;
      used[in[i]] = 1;
    }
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
    for (Branch& b : branches_)
      if (b.active) Advance(b, t_sync, sync.mag);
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
