#include "crossing_search.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "locus/io.hpp"
#include "locus/tolerances.hpp"
#include "loop_factors.hpp"
#include "vector_math.hpp"

namespace locus::detail {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

enum class Kind { kGain, kPhase };

struct Envelope {
  double up = 0.0;    // largest increase of f over the interval
  double down = 0.0;  // largest decrease
  double dmin = 0.0;  // bounds of f'
  double dmax = 0.0;
};

// The per-term part of an Envelope from the signed rows of two nodes (values va, vb, derivatives
// da, db; see NodeStore::Add), terms with skip(i) left out. Summed in any order (a few ulp apart):
// two at a time.
template <class Skip>
void SumTerms(int n, const double* va, const double* vb, const double* da, const double* db,
              Skip skip, Envelope* e) {
  double up = 0.0;
  double down = 0.0;
  double dmin = 0.0;
  double dmax = 0.0;
#pragma omp simd reduction(+ : up, down, dmin, dmax)
  for (int i = 0; i < n; ++i) {
    const bool keep = !skip(i);  // a skipped term may be infinite at b: selected, not scaled
    const double d = keep ? vb[i] - va[i] : 0.0;
    up += std::max(d, 0.0);
    down += std::max(-d, 0.0);
    dmin += keep ? std::min(da[i], db[i]) : 0.0;
    dmax += keep ? std::max(da[i], db[i]) : 0.0;
  }
  e->up += up;
  e->down += down;
  e->dmin += dmin;
  e->dmax += dmax;
}

// Frequencies with the per-term values the bounds are made of.
class NodeStore {
 public:
  explicit NodeStore(const FrequencyEvaluator& ev)
      : ev_(ev), f_(ev.Factors()), n_(static_cast<int>(f_.terms.size())) {}

  void Reserve(std::size_t nodes) {
    w_.reserve(nodes);
    side_.reserve(nodes);
    logmag_.reserve(nodes);
    phase_.reserve(nodes);
    data_.reserve(nodes * 4 * static_cast<std::size_t>(n_));
  }

  int Add(double w, int side) {
    const int id = static_cast<int>(w_.size());
    w_.push_back(w);
    side_.push_back(side);
    data_.resize(static_cast<std::size_t>(id + 1) * 4 * static_cast<std::size_t>(n_));
    double* lm = Lm(id);
    double* ph = Ph(id);
    double* dlm = Dlm(id);
    double* dph = Dph(id);
    double root_lm = std::log(std::abs(f_.gain)) + f_.OriginOrder() * std::log(w);
    double root_ph = (f_.gain < 0.0 ? kPi : 0.0) + 0.5 * kPi * f_.OriginOrder() - w * f_.delay_s;
    EvaluateTerms(f_, w, side, lm, ph, dlm, dph);
    // Stored with the term's sign, and 0 in the magnitude rows for a mirrored term (it cancels
    // in |L|): Bounds then sums plain arrays.
    for (int i = 0; i < n_; ++i) {
      const RootTerm& t = f_.terms[static_cast<std::size_t>(i)];
      root_lm += t.sign * lm[i];
      root_ph += t.sign * ph[i];
      const double gain_sign = t.magnitude_mirrored ? 0.0 : t.sign;
      lm[i] *= gain_sign;
      dlm[i] *= gain_sign;
      ph[i] *= t.sign;
      dph[i] *= t.sign;
    }
    if (side == 0) {
      const Complex le = ev_.Loop().LogEvaluate(Complex(0.0, w));
      const double corr = Remainder2Pi(le.imag() - root_ph);
      max_correction_ = std::max(max_correction_, std::abs(corr));
      logmag_.push_back(le.real());
      phase_.push_back(root_ph + corr);
    } else {
      logmag_.push_back(root_lm);
      phase_.push_back(root_ph);
    }
    return id;
  }

  double W(int i) const { return w_[static_cast<std::size_t>(i)]; }
  int Side(int i) const { return side_[static_cast<std::size_t>(i)]; }
  double LogMag(int i) const { return logmag_[static_cast<std::size_t>(i)]; }
  double Phase(int i) const { return phase_[static_cast<std::size_t>(i)]; }
  double Value(Kind k, int i) const { return k == Kind::kGain ? LogMag(i) : Phase(i); }
  int Count() const { return static_cast<int>(w_.size()); }
  double MaxCorrection() const { return max_correction_; }

  // Bounds over [a, b]; terms for which skip(i) is true are left out.
  template <class Skip>
  Envelope Bounds(Kind kind, int a, int b, Skip skip) const {
    Envelope e;
    const double* va = kind == Kind::kGain ? Lm(a) : Ph(a);
    const double* vb = kind == Kind::kGain ? Lm(b) : Ph(b);
    const double* da = kind == Kind::kGain ? Dlm(a) : Dph(a);
    const double* db = kind == Kind::kGain ? Dlm(b) : Dph(b);
    SumTerms(n_, va, vb, da, db, skip, &e);
    const double wa = W(a);
    const double wb = W(b);
    if (kind == Kind::kGain) {
      const int q = f_.OriginOrder();
      if (q != 0) {
        const double d = q * (std::log(wb) - std::log(wa));
        (d > 0.0 ? e.up : e.down) += std::abs(d);
        e.dmin += std::min(q / wa, q / wb);
        e.dmax += std::max(q / wa, q / wb);
      }
    } else if (f_.delay_s > 0.0) {
      e.down += f_.delay_s * std::abs(wb - wa);
      e.dmin -= f_.delay_s;
      e.dmax -= f_.delay_s;
    }
    return e;
  }
  Envelope Bounds(Kind kind, int a, int b) const {
    return Bounds(kind, a, b, [](int) { return false; });
  }

  const RootTerm& Term(int i) const { return f_.terms[static_cast<std::size_t>(i)]; }
  int TermCount() const { return n_; }

 private:
  double* Lm(int i) { return data_.data() + static_cast<std::size_t>(i) * 4 * n_; }
  double* Ph(int i) { return Lm(i) + n_; }
  double* Dlm(int i) { return Lm(i) + 2 * n_; }
  double* Dph(int i) { return Lm(i) + 3 * n_; }
  const double* Lm(int i) const { return data_.data() + static_cast<std::size_t>(i) * 4 * n_; }
  const double* Ph(int i) const { return Lm(i) + n_; }
  const double* Dlm(int i) const { return Lm(i) + 2 * n_; }
  const double* Dph(int i) const { return Lm(i) + 3 * n_; }

  const FrequencyEvaluator& ev_;
  const LoopFactors& f_;
  int n_;
  std::vector<double> w_;
  std::vector<int> side_;
  std::vector<double> logmag_;
  std::vector<double> phase_;
  std::vector<double> data_;
  double max_correction_ = 0.0;
};

class Search {
 public:
  Search(const FrequencyEvaluator& ev, const SearchRequest& req)
      : ev_(ev), f_(ev.Factors()), req_(req), nodes_(ev) {}

  SearchResult Run();

 private:
  void Process(Kind kind, const std::vector<int>& chain);
  struct Point {
    double log_magnitude = 0.0;
    double phase_rad = 0.0;
    double dlog_magnitude_dt = 0.0;
    double dphase_dt = 0.0;
  };
  // phase_lo..phase_hi, when narrower than pi, brackets the unwrapped phase at w (a monotone
  // bracket's end values): its branch then follows from the principal value alone.
  Point EvaluateAt(double w, bool phase, bool dgain, bool dphase, double phase_lo = 0.0,
                   double phase_hi = kTwoPi) const;
  // monotone: f is proven monotone on [a, b] (then its values between the bracket's ends lie
  // between theirs).
  void Refine(Kind kind, int a, int b, double level, double ga, double gb, bool monotone);
  std::vector<int> GainChainAt(double b, int side, const AxisMode& mode,
                               const std::vector<double>& breakpoints);

  const FrequencyEvaluator& ev_;
  const LoopFactors& f_;
  SearchRequest req_;
  NodeStore nodes_;
  SearchResult out_;
};

// ln|L|, the unwrapped phase and their derivatives in t = ln w at w, as far as asked for.
Search::Point Search::EvaluateAt(double w, bool phase, bool dgain, bool dphase, double phase_lo,
                                 double phase_hi) const {
  Point p;
  const Complex le = ev_.Loop().LogEvaluate(Complex(0.0, w));
  p.log_magnitude = le.real();
  if (phase && phase_hi - phase_lo < kPi) {
    // |phase - mid| <= pi/2: the representative of the principal value nearest mid is it.
    const double mid = 0.5 * (phase_lo + phase_hi);
    p.phase_rad = mid + Remainder2Pi(le.imag() - mid);
    phase = false;
  }
  double root_phase = 0.0;
  double dg = f_.OriginOrder() / w;
  double dp = -f_.delay_s;
  if (phase) {
    root_phase = (f_.gain < 0.0 ? kPi : 0.0) + 0.5 * kPi * f_.OriginOrder() - w * f_.delay_s;
  }
  for (const RootTerm& t : f_.terms) {
    if (phase) root_phase += t.sign * TermPhase(t, w, 0);
    if (dgain && !t.magnitude_mirrored) dg += t.sign * TermDLogMag(t, w);
    if (dphase) dp += t.sign * TermDPhase(t, w);
  }
  if (phase) p.phase_rad = root_phase + Remainder2Pi(le.imag() - root_phase);
  p.dlog_magnitude_dt = w * dg;
  p.dphase_dt = w * dp;
  return p;
}

// Newton's method in t = ln w on the bracket [a, b] (sign change of f - level), the derivative
// from the per-root terms; a step that leaves the bracket is replaced by bisection, and the
// bracket shrinks with every evaluation, so the iteration cannot fail to converge. Stops when
// the step is below tol::kCrossoverRelTol (relative in w).
void Search::Refine(Kind kind, int a, int b, double level, double ga, double gb, bool monotone) {
  const bool gain = kind == Kind::kGain;
  double ta = std::log(nodes_.W(a));
  double tb = std::log(nodes_.W(b));
  double fa = ga;
  double t = ta - ga * (tb - ta) / (gb - ga);  // secant start
  if (!(t > ta && t < tb)) t = 0.5 * (ta + tb);
  double fb = gb;
  auto bracket_lo = [&] { return monotone ? level + std::min(fa, fb) : 0.0; };
  auto bracket_hi = [&] { return monotone ? level + std::max(fa, fb) : kTwoPi; };
  Point p;
  bool converged = false;
  for (int it = 0; it < 100; ++it) {
    p = EvaluateAt(std::exp(t), !gain, gain, !gain, bracket_lo(), bracket_hi());
    const double g = (gain ? p.log_magnitude : p.phase_rad) - level;
    const double dg = gain ? p.dlog_magnitude_dt : p.dphase_dt;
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
      // other side would take some 40 halvings).
      t = std::clamp(t - newton, ta, tb);
      converged = true;
      break;
    }
    double next = t - newton;
    if (!(next > ta && next < tb)) next = 0.5 * (ta + tb);
    const double step = std::abs(next - t);
    t = next;
    if (step <= tol::kCrossoverRelTol || tb - ta <= tol::kCrossoverRelTol) {
      converged = true;
      break;
    }
  }
  Crossing c;
  c.omega_rad_s = std::exp(t);
  c.level = level;
  c.direction = gb > ga ? 1 : -1;
  c.converged = converged;
  p = EvaluateAt(c.omega_rad_s, true, false, false, gain ? 0.0 : bracket_lo(),
                 gain ? kTwoPi : bracket_hi());
  c.log_magnitude = p.log_magnitude;
  c.phase_rad = p.phase_rad;
  (gain ? out_.gain : out_.phase).push_back(c);
}

void Search::Process(Kind kind, const std::vector<int>& chain) {
  struct Item {
    int a;
    int b;
  };
  std::vector<Item> stack;
  for (std::size_t i = chain.size(); i-- > 1;) stack.push_back({chain[i - 1], chain[i]});
  const double slack = tol::kEnvelopeSlack;
  while (!stack.empty()) {
    if (++out_.intervals > tol::kSearchMaxIntervals) {
      out_.capped = true;
      return;
    }
    const Item it = stack.back();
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
        c.log_magnitude = ev_.LogMagnitude(c.omega_rad_s);
        c.phase_rad = ev_.PhaseRad(c.omega_rad_s);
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
    out_.notes.push_back("a gain crossover within " + io::Format(eta * 100.0, 3) +
                         " relative of the j omega axis " + (mode.poles > 0 ? "pole" : "zero") +
                         " at " + io::Format(b) + " rad/s cannot be excluded");
  }
  if (side > 0) std::reverse(chain.begin(), chain.end());
  return chain;
}

SearchResult Search::Run() {
  const double lo = req_.lo_rad_s;
  const double hi = req_.hi_rad_s;
  if (f_.zero_loop || !(hi > lo)) return out_;
  std::vector<double> grid;
  const double decades = std::log10(hi / lo);
  const int count =
      std::max(2, static_cast<int>(std::ceil(decades * tol::kSearchPointsPerDecade)) + 1);
  for (int i = 0; i < count; ++i) {
    grid.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (count - 1)));
  }
  grid.front() = lo;
  grid.back() = hi;
  const std::vector<double> breakpoints = f_.Breakpoints(lo, hi);
  grid.insert(grid.end(), breakpoints.begin(), breakpoints.end());
  if (f_.delay_s > 0.0) {
    const double step = tol::kSearchDelayStepFraction * kPi / f_.delay_s;
    const double n = std::floor(hi / step) - std::ceil(lo / step) + 1.0;
    if (n <= tol::kSearchMaxDelayPoints) {
      for (double k = std::ceil(lo / step); k * step < hi; k += 1.0) grid.push_back(k * step);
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
  std::vector<int> grid_id(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) grid_id[i] = nodes_.Add(grid[i], 0);

  std::vector<double> bounds = {lo};
  bounds.insert(bounds.end(), axis.begin(), axis.end());
  bounds.push_back(hi);
  auto is_axis = [&](double w) { return std::find(axis.begin(), axis.end(), w) != axis.end(); };
  auto mode_at = [&](double w) {
    return *std::find_if(f_.axis_modes.begin(), f_.axis_modes.end(),
                         [&](const AxisMode& m) { return m.omega_rad_s == w; });
  };

  for (std::size_t s = 0; s + 1 < bounds.size(); ++s) {
    const double s0 = bounds[s];
    const double s1 = bounds[s + 1];
    if (req_.phase) {
      std::vector<int> chain;
      if (is_axis(s0)) chain.push_back(nodes_.Add(s0, 1));
      for (std::size_t i = 0; i < grid.size(); ++i) {
        if (grid[i] >= s0 && grid[i] <= s1) chain.push_back(grid_id[i]);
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
      std::vector<int> chain = left;
      for (std::size_t i = 0; i < grid.size(); ++i) {
        const bool inside = left.empty() ? grid[i] >= inner_lo : grid[i] > inner_lo;
        const bool below = right.empty() ? grid[i] <= inner_hi : grid[i] < inner_hi;
        if (inside && below) chain.push_back(grid_id[i]);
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
  return out_;
}

}  // namespace

SearchResult FindCrossings(const FrequencyEvaluator& loop, const SearchRequest& request) {
  Search search(loop, request);
  return search.Run();
}

}  // namespace locus::detail
