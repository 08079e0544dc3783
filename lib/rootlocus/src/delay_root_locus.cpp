// The exact-delay root locus inside a window: boundary events, continuation in ln|K|, breakaway
// crossings and the argument-principle checkpoints (delay_root_locus.hpp).
#include "locus/rootlocus/delay_root_locus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <utility>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/quasi_polynomial.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;

/// Angle between two directions, radians in [0, pi] (0 when either is zero).
double AngleBetween(Complex a, Complex b) {
  if (std::abs(a) == 0.0 || std::abs(b) == 0.0) return 0.0;
  return std::abs(std::arg(b / a));
}

/// Distance from p to the segment [a, b].
double SegmentDistance(Complex p, Complex a, Complex b) {
  const Complex d = b - a;
  const double len2 = std::norm(d);
  const double t = len2 > 0.0 ? std::clamp(((p - a) * std::conj(d)).real() / len2, 0.0, 1.0) : 0.0;
  return std::abs(p - (a + t * d));
}

/// What happens at a station of the trace.
struct Station {
  bool mark = false;             ///< |K| = 10^n: gain marks
  int breakaway = -1;            ///< index: cross this breakaway point from here
  double breakaway_after = 0.0;  ///< |K| where the branches leave it
};

struct Branch {
  std::vector<LocusPoint> points;
  std::vector<LocusPoint> marks;
  double dt = 0.05;
  bool alive = true;
  BranchEnd end;
  std::optional<WindowCrossing> entry, exit;
};

class Tracer {
 public:
  Tracer(const QuasiPolynomial& q, const SPlaneWindow& w, const DelayRootLocusOptions& o,
         std::vector<WindowCrossing> events, std::vector<Complex> zeros_in, double r_scale,
         double r_min, RootLocusDiagnostics* diag)
      : q_(q),
        w_(w),
        o_(o),
        sign_(o.negative ? -1.0 : 1.0),
        events_(std::move(events)),
        claimed_(events_.size(), false),
        zeros_(std::move(zeros_in)),
        r_(r_scale),
        r_min_(r_min),
        diag_(diag) {}

  std::vector<Branch> branches;

  double Sign() const { return sign_; }
  bool Stopped() const { return stopped_; }

  /// ds/dt, t = ln|K|.
  Complex Tangent(Complex s, double k) const {
    const QuasiPolynomialValue v = q_.Evaluate(s, k);
    return -k * v.f_k / v.f_s;
  }

  double Scale(Complex s) const { return std::max(std::abs(s), r_min_); }

  /// A new branch from (|K| = u, s).
  void Start(double u, Complex s, std::optional<WindowCrossing> entry) {
    Branch b;
    b.points.push_back({sign_ * u, s});
    b.entry = entry;
    branches.push_back(std::move(b));
  }

  /// Entering events with |K| in (lo, hi]: a branch from each.
  void StartEntries(double lo, double hi) {
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const double u = std::abs(events_[i].gain);
      if (events_[i].entering && !claimed_[i] && u > lo && u <= hi) {
        claimed_[i] = true;
        Start(u, events_[i].s, events_[i]);
      }
    }
  }

  /// Traces every live branch to |K| = u.
  void AdvanceAll(double u) {
    for (std::size_t i = 0; i < branches.size() && !stopped_; ++i) Advance(&branches[i], u);
  }

  void Advance(Branch* b, double u_to) {
    const double slack = 1e-12 * w_.Size();
    while (b->alive && !stopped_) {
      const LocusPoint p = b->points.back();
      const double u = std::abs(p.gain);
      if (u >= u_to) return;
      if (++work_ > o_.max_work) {
        Stop("the trace reached its work bound of " + std::to_string(o_.max_work) +
             " steps at |K| = " + locus::Format(u));
        return;
      }
      const double dt_full = std::log(u_to / u);
      const bool reach = b->dt >= dt_full;
      const double dt = reach ? dt_full : b->dt;
      const double u1 = reach ? u_to : u * std::exp(dt);
      const double k1 = sign_ * u1;
      const Complex t0 = Tangent(p.s, p.gain);
      const Complex predicted = p.s + t0 * dt;
      QuasiPolynomialNewtonOptions newton;
      newton.max_iterations = 12;
      const QuasiPolynomialRootResult r = QuasiPolynomialRoot(q_, k1, predicted, newton);
      // A root within rounding: Newton's step rule can be out of reach next to a double root
      // (linear convergence down to a floor of eps / separation), its residual is not.
      bool ok = std::isfinite(r.s.real()) && std::isfinite(r.s.imag()) &&
                r.residual <= tol::kQuasiPolynomialResidual;
      double chord = 0.0, turn = 0.0;
      if (ok) {
        const double scale = Scale(r.s);
        const double length = std::abs(r.s - p.s);
        const Complex t1 = Tangent(r.s, k1);
        chord = std::abs(t0 - t1) * dt / 8.0 / scale;
        turn = AngleBetween(t0, t1) * 180.0 / kPi;
        ok =
            std::abs(r.s - predicted) <= o_.predictor_tolerance * std::max(length, 1e-14 * scale) &&
            chord <= o_.chord_tolerance && turn <= o_.max_turn_deg;
      }
      if (!ok) {
        ++diag_->steps_rejected;
        b->dt = dt * 0.5;
        if (b->dt < 1e-14) {
          b->alive = false;
          b->end.kind = BranchEnd::Kind::kStopped;
          Incomplete("a branch stalled at K = " + locus::Format(p.gain) +
                     ", s = " + locus::Format(p.s));
        }
        continue;
      }
      if (!w_.Contains(r.s, slack)) {
        // Left the window between u and u1: the exit event on this step.
        int best = -1;
        double best_d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < events_.size(); ++i) {
          const double ue = std::abs(events_[i].gain);
          if (events_[i].entering || claimed_[i]) continue;
          if (ue < u * (1.0 - 1e-6) || ue > u1 * (1.0 + 1e-9)) continue;
          const double d = SegmentDistance(events_[i].s, p.s, r.s);
          if (d < best_d) {
            best_d = d;
            best = static_cast<int>(i);
          }
        }
        const double length = std::abs(r.s - p.s);
        if (best >= 0 && best_d <= std::max(0.5 * length, 1e-9 * Scale(r.s))) {
          const WindowCrossing& e = events_[static_cast<std::size_t>(best)];
          claimed_[static_cast<std::size_t>(best)] = true;
          b->points.push_back({e.gain, e.s});
          b->alive = false;
          b->end.kind = BranchEnd::Kind::kBoundary;
          b->end.target = e.s;
          b->exit = e;
          ++diag_->steps_accepted;
          return;
        }
        if (dt > 1e-9) {
          b->dt = dt * 0.25;
          ++diag_->steps_rejected;
          continue;
        }
        b->points.push_back({k1, r.s});
        b->alive = false;
        b->end.kind = BranchEnd::Kind::kBoundary;
        b->end.target = r.s;
        diag_->notes.push_back("a branch left the window near " + locus::Format(r.s) +
                               " at no boundary crossing found by the edge scan");
        return;
      }
      ++diag_->steps_accepted;
      b->points.push_back({k1, r.s});
      diag_->max_residual = std::max(diag_->max_residual, r.residual);
      if (!reach && chord <= o_.chord_tolerance / 4.0 && turn <= o_.max_turn_deg / 2.0)
        b->dt = std::min(2.0 * dt, 1.0);
      for (Complex z : zeros_) {
        if (std::abs(r.s - z) <= o_.end_tolerance * r_) {
          b->alive = false;
          b->end.kind = BranchEnd::Kind::kZero;
          b->end.target = z;
          return;
        }
      }
      if (static_cast<int>(b->points.size()) >= o_.max_points_per_branch) {
        b->alive = false;
        b->end.kind = BranchEnd::Kind::kStopped;
        Incomplete("a branch reached " + std::to_string(o_.max_points_per_branch) + " points");
      }
    }
  }

  /// At |K| = u (all live branches there): the boundary count against the branches.
  void Checkpoint(double u) {
    const double k = sign_ * u;
    ++diag_->checkpoints;
    ++work_;
    std::vector<std::size_t> live;
    for (std::size_t i = 0; i < branches.size(); ++i)
      if (branches[i].alive && std::abs(branches[i].points.back().gain) == u) live.push_back(i);
    // Branches that ended at a zero inside the window still have their root next to it.
    std::vector<Complex> at_zeros;
    for (const Branch& b : branches)
      if (!b.alive && b.end.kind == BranchEnd::Kind::kZero) at_zeros.push_back(b.end.target);
    bool distinct = true;
    for (std::size_t a = 0; a < live.size(); ++a)
      for (std::size_t c = a + 1; c < live.size(); ++c) {
        const Complex sa = branches[live[a]].points.back().s;
        const Complex sc = branches[live[c]].points.back().s;
        if (std::abs(sa - sc) <= tol::kLocusDistinct * Scale(sa)) distinct = false;
      }
    const WindowCount count = CountRootsInWindow(q_, k, w_);
    if (count.ok && distinct && count.count == static_cast<int>(live.size() + at_zeros.size())) {
      ++diag_->certified;
      return;
    }
    ++diag_->resolves;
    std::vector<Complex> seeds;
    for (std::size_t i : live) seeds.push_back(branches[i].points.back().s);
    const WindowRoots roots = QuasiPolynomialRootsInWindow(q_, k, w_, seeds);
    if (!roots.certified) {
      Incomplete("at K = " + locus::Format(k) +
                 " the roots in the window could not be "
                 "certified: " +
                 roots.why);
    }
    // Match branches to roots (nearest first); duplicates and missing roots are repaired.
    std::vector<bool> used(roots.roots.size(), false);
    std::vector<std::size_t> unmatched;
    for (std::size_t i : live) {
      const Complex s = branches[i].points.back().s;
      int best = -1;
      for (std::size_t j = 0; j < roots.roots.size(); ++j) {
        if (used[j]) continue;
        if (std::abs(roots.roots[j] - s) <= 1e-6 * Scale(s) &&
            (best < 0 || std::abs(roots.roots[j] - s) <
                             std::abs(roots.roots[static_cast<std::size_t>(best)] - s)))
          best = static_cast<int>(j);
      }
      if (best >= 0)
        used[static_cast<std::size_t>(best)] = true;
      else
        unmatched.push_back(i);
    }
    for (std::size_t i : unmatched) {
      ++diag_->jumps_detected;
      std::size_t j = 0;
      while (j < used.size() && used[j]) ++j;
      if (j < used.size()) {
        used[j] = true;
        ++diag_->discontinuities;
        branches[i].points.back().s = roots.roots[j];
        diag_->notes.push_back("at K = " + locus::Format(k) +
                               " a branch was on another's root and was moved to " +
                               locus::Format(roots.roots[j]));
      } else {
        branches[i].alive = false;
        branches[i].end.kind = BranchEnd::Kind::kStopped;
        Incomplete("at K = " + locus::Format(k) + " a branch matched no root in the window");
      }
    }
    // The roots next to zeros where branches ended belong to those branches.
    for (Complex z : at_zeros) {
      int best = -1;
      for (std::size_t j = 0; j < used.size(); ++j) {
        if (used[j] || std::abs(roots.roots[j] - z) > 2.0 * o_.end_tolerance * r_) continue;
        if (best < 0 || std::abs(roots.roots[j] - z) <
                            std::abs(roots.roots[static_cast<std::size_t>(best)] - z))
          best = static_cast<int>(j);
      }
      if (best >= 0) used[static_cast<std::size_t>(best)] = true;
    }
    for (std::size_t j = 0; j < used.size(); ++j) {
      if (used[j]) continue;
      ++diag_->discontinuities;
      diag_->notes.push_back("at K = " + locus::Format(k) + " the root " +
                             locus::Format(roots.roots[j]) +
                             " was found by the count, not by a traced branch; it starts one");
      Start(u, roots.roots[j], std::nullopt);
    }
  }

  void Incomplete(const std::string& why) {
    diag_->complete = false;
    if (diag_->why_incomplete.empty()) diag_->why_incomplete = why;
  }
  void Stop(const std::string& why) {
    stopped_ = true;
    Incomplete(why);
    for (Branch& b : branches)
      if (b.alive) {
        b.alive = false;
        b.end.kind = BranchEnd::Kind::kStopped;
      }
  }
  long Work() const { return work_; }
  const std::vector<WindowCrossing>& Events() const { return events_; }
  const std::vector<bool>& Claimed() const { return claimed_; }

 private:
  const QuasiPolynomial& q_;
  SPlaneWindow w_;
  DelayRootLocusOptions o_;
  double sign_ = 1.0;
  std::vector<WindowCrossing> events_;
  std::vector<bool> claimed_;
  std::vector<Complex> zeros_;
  double r_ = 1.0, r_min_ = 1.0;
  RootLocusDiagnostics* diag_ = nullptr;
  long work_ = 0;
  bool stopped_ = false;
};

/// d^m F / ds^m at (s, K): D^(m) + K e^(-sT) sum_j C(m, j) N^(j) (-T)^(m-j).
Complex DerivativeOfF(const QuasiPolynomial& q, Complex s, double k, int m) {
  Complex sum = 0.0;
  double binom = 1.0;
  for (int j = 0; j <= m; ++j) {
    if (j > 0) binom = binom * (m - j + 1) / j;
    sum += binom * q.Num().Derivative(j).Evaluate(s) * std::pow(-q.Delay(), m - j);
  }
  return q.Den().Derivative(m).Evaluate(s) + k * std::exp(-s * q.Delay()) * sum;
}

double Factorial(int m) {
  double f = 1.0;
  for (int i = 2; i <= m; ++i) f *= i;
  return f;
}

/// The m-th roots of z, l = 0..m-1.
std::vector<Complex> Roots(Complex z, int m) {
  std::vector<Complex> out;
  const double r = std::pow(std::abs(z), 1.0 / m);
  const double a = std::arg(z);
  for (int l = 0; l < m; ++l) out.push_back(std::polar(r, (a + 2.0 * kPi * l) / m));
  return out;
}

}  // namespace

bool DelayRootLocusOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!std::isfinite(gain_min) || gain_min < 0.0) return fail("gain_min must be finite and >= 0");
  if (!std::isfinite(gain_max)) return fail("gain_max must be finite (<= 0: automatic)");
  if (gain_max > 0.0 && gain_max <= gain_min) return fail("gain_max must exceed gain_min");
  if (at_gain && !std::isfinite(*at_gain)) return fail("at_gain must be finite");
  if (!(chord_tolerance > 0.0 && chord_tolerance < 1.0))
    return fail("chord_tolerance must be in (0, 1)");
  if (!(max_turn_deg > 0.0 && max_turn_deg <= 90.0)) return fail("max_turn_deg must be in (0, 90]");
  if (!(predictor_tolerance > 0.0 && predictor_tolerance <= 100.0))
    return fail("predictor_tolerance must be in (0, 100]");
  if (!(end_tolerance > 0.0 && end_tolerance < 1.0)) return fail("end_tolerance must be in (0, 1)");
  if (max_points_per_branch < 2) return fail("max_points_per_branch must be >= 2");
  if (max_work < 1) return fail("max_work must be >= 1");
  if (window) {
    std::string w;
    if (!window->IsValid(&w)) return fail("the window is invalid");
  }
  return true;
}

DelayRootLocusResult DelayRootLocus(const TransferFunction& g,
                                    const DelayRootLocusOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "DelayRootLocusOptions"}, why);
  if (!g.HasDelay())
    throw InputError({.input = "loop", .text = g.ToString()},
                     "G has no delay: its root locus is RootLocus's");
  if (g.Num().IsZero()) throw InputError({.input = "loop"}, "G = 0 has no root locus");
  if (g.Num().Degree() > g.Den().Degree())
    throw InputError({.input = "loop", .text = g.ToString()},
                     "G is improper (deg N > deg D): the locus needs deg N <= deg D");
  const double sign = options.negative ? -1.0 : 1.0;
  const double reference = options.at_gain ? *options.at_gain : sign;
  DelayRootLocusResult out;
  out.window_automatic = !options.window;
  out.window =
      options.window ? *options.window : DefaultDelayLocusWindow(g, reference, options.negative);
  const SPlaneWindow& w = out.window;
  // The exact special points (RootLocus computes them for a delay loop without tracing).
  RootLocusOptions special;
  special.gain_min = options.gain_min;
  special.gain_max = options.gain_max;
  special.negative = options.negative;
  special.trace = false;
  RootLocusResult& r = out.locus;
  r = RootLocus(g, special);
  RootLocusDiagnostics& diag = r.diagnostics;
  diag.why_not_traced.clear();
  diag.notes.clear();
  diag.traced = true;
  {
    std::vector<JwCrossing> in;
    for (const JwCrossing& c : r.jw_crossings)
      if (w.Contains(Complex(0.0, c.omega_rad_s))) in.push_back(c);
    r.jw_crossings = in;
    std::vector<BreakawayPoint> b;
    for (const BreakawayPoint& p : r.breakaway)
      if (w.Contains(p.s)) b.push_back(p);
    r.breakaway = b;
  }
  const QuasiPolynomial q(g);
  const RootsResult den_roots = g.Den().Roots();
  std::vector<Complex> poles = den_roots.All();
  std::vector<Complex> zeros =
      g.Num().Degree() > 0 ? g.Num().Roots().All() : std::vector<Complex>{};
  std::vector<WindowCrossing> events =
      WindowBoundaryCrossings(q, w, poles, zeros, options.negative);
  double r_scale = 0.0, r_min = std::numeric_limits<double>::infinity();
  for (const std::vector<Complex>* v : {&poles, &zeros})
    for (Complex z : *v) {
      r_scale = std::max(r_scale, std::abs(z));
      if (std::abs(z) > 0.0) r_min = std::min(r_min, std::abs(z));
    }
  if (r_scale == 0.0) r_scale = 1.0;
  r_scale = std::max(r_scale, 1e-3 * w.Size());
  if (!std::isfinite(r_min)) r_min = r_scale;
  r_min = std::min(r_min, 1e-2 * w.Size());
  diag.scale = r_scale;
  // The gain range.
  double last = 0.0;
  for (const WindowCrossing& e : events) last = std::max(last, std::abs(e.gain));
  for (const BreakawayPoint& b : r.breakaway) last = std::max(last, std::abs(b.gain));
  for (const JwCrossing& c : r.jw_crossings) last = std::max(last, std::abs(c.gain));
  if (options.at_gain) last = std::max(last, std::abs(*options.at_gain));
  const bool automatic = options.gain_max <= 0.0;
  double gain_max = automatic ? std::pow(10.0, std::ceil(std::log10(std::max(last, 1e-300) * 10.0)))
                              : options.gain_max;
  if (automatic && last == 0.0) gain_max = 10.0;
  const double gain_min = options.gain_min;
  diag.gain_min = gain_min;
  diag.gain_max_automatic = automatic;
  std::vector<Complex> zeros_in;
  for (Complex z : zeros)
    if (w.Contains(z)) zeros_in.push_back(z);
  std::vector<WindowCrossing> in_range;
  for (const WindowCrossing& e : events)
    if (std::abs(e.gain) > gain_min) in_range.push_back(e);
  Tracer tr(q, w, options, in_range, zeros_in, r_scale, r_min, &diag);
  // Starting points.
  double u_start = gain_min;
  if (gain_min > 0.0) {
    const WindowRoots start = QuasiPolynomialRootsInWindow(q, sign * gain_min, w);
    if (!start.certified)
      tr.Incomplete("the roots in the window at K = " + locus::Format(sign * gain_min) +
                    " could not be certified: " + start.why);
    for (Complex s : start.roots) tr.Start(gain_min, s, std::nullopt);
  } else {
    // Every pole's branches start at one gain K1 (the smallest of the poles' own), so that all
    // are present at every checkpoint.
    double k_common = std::numeric_limits<double>::infinity();
    for (const Root& p : den_roots.roots) {
      if (!w.Contains(p.value)) continue;
      double d = w.Size();
      for (const std::vector<Complex>* v : {&poles, &zeros})
        for (Complex z : *v)
          if (std::abs(z - p.value) > 0.0) d = std::min(d, std::abs(z - p.value));
      const int m = p.multiplicity;
      const Complex d1 = q.Den().Derivative(m).Evaluate(p.value) / Factorial(m);
      const Complex c = q.Num().Evaluate(p.value) * std::exp(-p.value * q.Delay()) / d1;
      k_common = std::min(k_common, std::pow(1e-2 * d, m) / std::abs(c));
    }
    for (const Root& p : den_roots.roots) {
      if (!w.Contains(p.value)) continue;
      const int m = p.multiplicity;
      double d = w.Size();
      for (const std::vector<Complex>* v : {&poles, &zeros})
        for (Complex z : *v)
          if (std::abs(z - p.value) > 0.0) d = std::min(d, std::abs(z - p.value));
      const Complex d1 = q.Den().Derivative(m).Evaluate(p.value) / Factorial(m);
      const Complex c = q.Num().Evaluate(p.value) * std::exp(-p.value * q.Delay()) / d1;
      double k1 = k_common;
      for (int attempt = 0; attempt < 6; ++attempt, k1 *= std::pow(0.1, m)) {
        const double rho = std::pow(k1 * std::abs(c), 1.0 / m);
        std::vector<Complex> s1;
        for (Complex z : Roots(-sign * k1 * c, m)) {
          const QuasiPolynomialRootResult nr = QuasiPolynomialRoot(q, sign * k1, p.value + z);
          if (nr.converged && std::abs(nr.s - (p.value + z)) <= 0.1 * rho) s1.push_back(nr.s);
        }
        bool ok = static_cast<int>(s1.size()) == m;
        for (std::size_t a = 0; ok && a < s1.size(); ++a)
          for (std::size_t b = a + 1; b < s1.size(); ++b)
            if (std::abs(s1[a] - s1[b]) <= 1e-3 * rho) ok = false;
        if (!ok && attempt < 5) continue;
        for (int l = 0; l < m; ++l) {
          Branch b;
          b.points.push_back({0.0, p.value});
          if (ok) b.points.push_back({sign * k1, s1[static_cast<std::size_t>(l)]});
          tr.branches.push_back(std::move(b));
        }
        if (!ok) tr.Incomplete("the branches could not leave the pole " + locus::Format(p.value));
        break;
      }
    }
    // Branches that could not start have only the pole: nothing to trace from.
    for (Branch& b : tr.branches)
      if (b.points.size() < 2) {
        b.alive = false;
        b.end.kind = BranchEnd::Kind::kStopped;
      }
    u_start = 0.0;
  }
  // Stations.
  std::map<double, Station> stations;
  // The first station lies above every branch's start (all are present at every checkpoint).
  double first = u_start;
  for (const Branch& b : tr.branches)
    if (b.alive) first = std::max(first, std::abs(b.points.back().gain));
  auto add_decades = [&](double lo, double hi) {
    const double top = std::floor(std::log10(hi));
    for (double n = std::max(top - 14.0, std::ceil(std::log10(std::max(lo, 1e-300)))); n <= top;
         ++n) {
      const double u = std::pow(10.0, n);
      if (u > lo && u <= hi) stations[u].mark = true;
    }
  };
  add_decades(first, gain_max);
  for (const JwCrossing& c : r.jw_crossings)
    if (std::abs(c.gain) > first && std::abs(c.gain) <= gain_max) stations[std::abs(c.gain)];
  if (options.at_gain && std::abs(*options.at_gain) > first &&
      std::abs(*options.at_gain) <= gain_max)
    stations[std::abs(*options.at_gain)];
  stations[gain_max];
  std::vector<std::pair<double, double>> breakaway_windows;
  for (std::size_t i = 0; i < r.breakaway.size(); ++i) {
    const BreakawayPoint& bp = r.breakaway[i];
    const double ub = std::abs(bp.gain);
    if (ub <= first || ub >= gain_max) continue;
    const int mu = bp.multiplicity;
    const Complex fm = DerivativeOfF(q, bp.s, bp.gain, mu);
    const Complex cb = Factorial(mu) * q.Num().Evaluate(bp.s) * std::exp(-bp.s * q.Delay()) / fm;
    const double rho = 1e-2 * std::max(std::abs(bp.s), r_min);
    const double delta = std::min(std::pow(rho, mu) / std::abs(cb), 1e-3 * ub);
    if (!(delta > 0.0) || !std::isfinite(delta)) continue;
    stations[ub - delta].breakaway = static_cast<int>(i);
    stations[ub - delta].breakaway_after = ub + delta;
    breakaway_windows.push_back({ub - delta, ub + delta});
  }
  // Stations inside a breakaway window are skipped (the branches are past them).
  double u_prev = u_start;
  double top = gain_max;
  int extensions = 0;
  while (!tr.Stopped()) {
    for (auto it = stations.begin(); it != stations.end() && !tr.Stopped(); ++it) {
      const double u = it->first;
      if (u <= u_prev) continue;
      bool inside = false;
      for (const auto& bw : breakaway_windows) inside |= u > bw.first && u < bw.second;
      if (inside) continue;
      tr.StartEntries(u_prev, u);
      tr.AdvanceAll(u);
      if (tr.Stopped()) break;
      tr.Checkpoint(u);
      if (it->second.mark)
        for (Branch& b : tr.branches)
          if (b.alive && std::abs(b.points.back().gain) == u) b.marks.push_back(b.points.back());
      u_prev = u;
      if (it->second.breakaway >= 0) {
        const BreakawayPoint& bp = r.breakaway[static_cast<std::size_t>(it->second.breakaway)];
        const double after = it->second.breakaway_after;
        const int mu = bp.multiplicity;
        std::vector<std::size_t> near;
        for (std::size_t i = 0; i < tr.branches.size(); ++i)
          if (tr.branches[i].alive) near.push_back(i);
        std::sort(near.begin(), near.end(), [&](std::size_t a, std::size_t b) {
          return std::abs(tr.branches[a].points.back().s - bp.s) <
                 std::abs(tr.branches[b].points.back().s - bp.s);
        });
        const Complex fm = DerivativeOfF(q, bp.s, bp.gain, mu);
        const Complex cb =
            Factorial(mu) * q.Num().Evaluate(bp.s) * std::exp(-bp.s * q.Delay()) / fm;
        std::vector<Complex> leave;
        for (Complex z : Roots(-(sign * after - bp.gain) * cb, mu)) {
          const QuasiPolynomialRootResult nr = QuasiPolynomialRoot(q, sign * after, bp.s + z);
          leave.push_back(nr.converged ? nr.s : bp.s + z);
        }
        if (static_cast<int>(near.size()) >= mu) {
          near.resize(static_cast<std::size_t>(mu));
          std::vector<std::size_t> perm(static_cast<std::size_t>(mu));
          std::iota(perm.begin(), perm.end(), 0);
          std::vector<std::size_t> best = perm;
          double best_cost = std::numeric_limits<double>::infinity();
          do {
            double cost = 0.0;
            for (std::size_t i = 0; i < near.size(); ++i) {
              const Complex in = bp.s - tr.branches[near[i]].points.back().s;
              cost += AngleBetween(in, leave[perm[i]] - bp.s);
            }
            if (cost < best_cost) {
              best_cost = cost;
              best = perm;
            }
          } while (std::next_permutation(perm.begin(), perm.end()));
          for (std::size_t i = 0; i < near.size(); ++i) {
            Branch& b = tr.branches[near[i]];
            b.points.push_back({bp.gain, bp.s});
            b.points.push_back({sign * after, leave[best[i]]});
          }
          for (Branch& b : tr.branches)
            if (b.alive && std::abs(b.points.back().gain) < after) tr.Advance(&b, after);
          u_prev = after;
        }
      }
    }
    bool pending = false;
    for (const Branch& b : tr.branches) pending |= b.alive;
    if (!automatic || !pending || extensions >= 6 || tr.Stopped()) break;
    ++extensions;
    top *= 10.0;
    stations[top].mark = true;
  }
  diag.gain_max = top;
  // Results.
  for (Branch& b : tr.branches) {
    r.branches.push_back(b.points);
    r.gain_marks.push_back(b.marks);
    r.branch_ends.push_back(b.end);
    out.entries.push_back(b.entry);
    out.exits.push_back(b.exit);
    diag.points += static_cast<int>(b.points.size());
  }
  for (const WindowCrossing& e : tr.Events())
    if (std::abs(e.gain) <= top) out.crossings.push_back(e);
  int unclaimed = 0;
  for (std::size_t i = 0; i < tr.Events().size(); ++i)
    if (!tr.Claimed()[i] && std::abs(tr.Events()[i].gain) <= top) ++unclaimed;
  if (unclaimed > 0 && diag.complete)
    diag.notes.push_back(std::to_string(unclaimed) +
                         " boundary crossing(s) in the range were reached by no branch");
  diag.work = tr.Work();
  if (options.at_gain) r.at_gain = ClosedLoopPolesInWindow(g, *options.at_gain, w);
  return out;
}

}  // namespace locus
