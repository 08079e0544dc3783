// Root locus: the continuation tracer against what the peers do, in the same run.
//
//   BM_Trace/<order>      locus::RootLocus: continuation, special points, checkpoints
//   BM_TracePeer/<loop>   locus::RootLocus on the root-locus loops of the peer comparison
//                         (tests/bench/peers_bench.cpp, delays replaced by their [4/4] Pade
//                         approximant): 0 Hess row 6 (built-in scenario hess-row6, order 8 with
//                         the Pade), 1 order 30 (14 pairs over three decades); counters: points,
//                         accepted and rejected steps, checkpoints, certified, re-solves, work
//   BM_PeerBaseline/<order>  balanced companion eigenvalues (Eigen, no polishing: numpy.roots'
//                         and Octave's roots) of D + K N at log-spaced
//                         gains plus the breakaway gains, nearest-neighbour matching of the roots
//                         from one gain to the next (greedy, as python-control's _RLSortRoots),
//                         with just enough gains to reach the tracer's largest chord error
//
// Loops: order 3, 1/(s (s+1)(s+2)); order 10, four zeros, poles over a decade; order 30, a
// lightly damped flexible structure with 14 pole pairs and 13 interlaced zero pairs (the branches
// make small loops from each pole to the next zero). Both methods cover the tracer's automatic
// gain range.
//
// Chord error of a segment between consecutive points (K_a, s_a), (K_b, s_b): the branch is
// followed from s_a to K_b by an independent reference (Newton on the expanded D + K N in long
// double, adaptive sub-steps no longer than 1% of the local scale); the error is the largest
// distance of the reference curve from the segment, or the distance between where the
// reference ends and s_b (a swap of branches), relative to max(|s|, smallest non-zero pole/zero
// modulus); a segment along the real axis between two real points is exact when the gain along
// it is monotone (ExactRealSegment). Counters: points (all branches), max_chord (largest chord
// error), and on the baseline points_ratio = baseline points / tracer points for the same largest
// chord error (the first gain count on a x1.2 grid that reaches it, then bisected down to the count
// after the last one that failed; log-spaced from the tracer's first positive gain, see Compare).
// The tracer's points are its default output (straight real-axis stretches by their ends).
#include <benchmark/benchmark.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/pade.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace {

using locus::Complex;
using locus::LocusPoint;
using locus::Polynomial;
using locus::TransferFunction;
using LComplex = std::complex<long double>;
using Branches = std::vector<std::vector<LocusPoint>>;

TransferFunction Loop(int order) {
  if (order == 3) return TransferFunction::FromZpk({}, {0.0, -1.0, -2.0}, 1.0);
  if (order == 10) {
    return TransferFunction::FromZpk(
        {-1.5, {-0.8, 0.6}, {-0.8, -0.6}, -4.0},
        {0.0, -0.5, {-1, 2}, {-1, -2}, {-2, 0.5}, {-2, -0.5}, -3.0, {-0.2, 1}, {-0.2, -1}, -5.0},
        1.0);
  }
  std::vector<Complex> poles = {0.0, -3.0}, zeros;
  for (int k = 0; k < 14; ++k) {
    const double w = 0.5 + 0.3 * k;
    const Complex p(-0.02 * w, w * std::sqrt(1 - 0.02 * 0.02));
    poles.push_back(p);
    poles.push_back(std::conj(p));
    if (k < 13) {
      const double wz = w + 0.15;
      const Complex z(-0.03 * wz, wz * std::sqrt(1 - 0.03 * 0.03));
      zeros.push_back(z);
      zeros.push_back(std::conj(z));
    }
  }
  return TransferFunction::FromZpk(zeros, poles, 1.0);
}

double Floor(const TransferFunction& g) {
  double f = std::numeric_limits<double>::infinity();
  for (Complex r : g.Poles())
    if (std::abs(r) > 0) f = std::min(f, std::abs(r));
  for (Complex r : g.Zeros())
    if (std::abs(r) > 0) f = std::min(f, std::abs(r));
  return std::isfinite(f) ? f : 1.0;
}

// --- the independent reference: Newton in long double on D + K N --------------------------------
struct Reference {
  std::vector<long double> d, n;  // ascending
  double floor = 1.0;
  explicit Reference(const TransferFunction& g) : floor(Floor(g)) {
    for (double c : g.Den().Ascending()) d.push_back(c);
    for (double c : g.Num().Ascending()) n.push_back(c);
  }
  // Newton on f = D + K N; converged when the step is below 1e-9 of the local scale (Newton is
  // only linear at a multiple root, whose position is that uncertain anyway).
  bool Newton(LComplex* s, long double k) const {
    for (int it = 0; it < 40; ++it) {
      LComplex f = 0, fp = 0;
      for (std::size_t i = d.size(); i-- > 0;) {
        const long double c = d[i] + (i < n.size() ? k * n[i] : 0.0L);
        fp = fp * *s + f;
        f = f * *s + c;
      }
      if (fp == LComplex(0)) return false;
      const LComplex step = f / fp;
      *s -= step;
      if (!std::isfinite(std::abs(*s))) return false;
      if (std::abs(step) <= 1e-19L * std::max(std::abs(*s), static_cast<long double>(floor)))
        return true;
    }
    return true_if_small(*s, k);
  }
  bool true_if_small(LComplex s, long double k) const {
    LComplex f = 0, fp = 0;
    for (std::size_t i = d.size(); i-- > 0;) {
      const long double c = d[i] + (i < n.size() ? k * n[i] : 0.0L);
      fp = fp * s + f;
      f = f * s + c;
    }
    return fp != LComplex(0) &&
           std::abs(f / fp) <= 1e-9L * std::max(std::abs(s), static_cast<long double>(floor));
  }
  double Scale(Complex s) const { return std::max(std::abs(s), floor); }
  // K = -D(x)/N(x) at a real x: the gain that puts a closed-loop pole there.
  long double RealGain(long double x) const {
    long double dv = 0.0L, nv = 0.0L;
    for (std::size_t i = d.size(); i-- > 0;) dv = dv * x + d[i];
    for (std::size_t i = n.size(); i-- > 0;) nv = nv * x + n[i];
    return -dv / nv;
  }
};

double SegmentDistance(Complex p, Complex a, Complex b) {
  const Complex ab = b - a;
  const double len2 = std::norm(ab);
  double u = len2 > 0 ? ((p - a) * std::conj(ab)).real() / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::abs(p - (a + u * ab));
}

// Follows the root from (ka, sa) to kb; returns the chord error of the segment to sb.
double ChordError(const Reference& ref, double ka, Complex sa, double kb, Complex sb) {
  if (ka == kb) return std::abs(sa - sb) / ref.Scale(sb);
  LComplex s(sa.real(), sa.imag()), prev = s;
  long double k = ka, prev_k = ka;
  long double dk = (kb - ka) / 8.0L;
  double worst = 0.0;
  int guard = 0;
  while (k != kb && ++guard < 20000) {
    long double k1 = k + dk;
    if ((dk > 0 && k1 > kb) || (dk < 0 && k1 < kb)) k1 = kb;
    // secant predictor in K
    LComplex guess = s;
    if (k != prev_k) guess = s + (s - prev) * ((k1 - k) / (k - prev_k));
    LComplex t = guess;
    bool ok = ref.Newton(&t, k1);
    if (!ok || std::abs(t - s) > 0.01L * ref.Scale(Complex(static_cast<double>(s.real()),
                                                           static_cast<double>(s.imag())))) {
      if (std::abs(dk) > 1e-12L * std::max(std::abs(k), 1.0L)) {
        dk /= 2;
        continue;
      }
      // Through a multiple root: leave it off the axis either way, keep the one nearer sb.
      LComplex best = t;
      double best_d = std::numeric_limits<double>::infinity();
      for (long double side : {1.0L, -1.0L}) {
        LComplex u = s + LComplex(0, side * 1e-6L * ref.floor);
        if (ref.Newton(&u, k1)) {
          const double dist =
              std::abs(Complex(static_cast<double>(u.real()), static_cast<double>(u.imag())) - sb);
          if (dist < best_d) {
            best_d = dist;
            best = u;
          }
        }
      }
      t = best;
    }
    prev = s;
    prev_k = k;
    s = t;
    k = k1;
    const Complex c(static_cast<double>(s.real()), static_cast<double>(s.imag()));
    worst = std::max(worst, SegmentDistance(c, sa, sb) / ref.Scale(c));
    dk *= 1.5L;
  }
  const Complex end(static_cast<double>(s.real()), static_cast<double>(s.imag()));
  return std::max(worst, std::abs(end - sb) / ref.Scale(sb));
}

bool MultipleRootAt(const TransferFunction& g, double k, Complex s) {
  // |C'(s)| small against |D'| + |K N'|: start the reference from the other end instead.
  const Complex cp = g.Den().Derivative().Evaluate(s) + k * g.Num().Derivative().Evaluate(s);
  const double scale = std::abs(g.Den().Derivative().Evaluate(s)) +
                       std::abs(k * g.Num().Derivative().Evaluate(s)) + 1e-300;
  return std::abs(cp) <= 1e-6 * scale;
}

// A segment with both ends on the real axis is the branch itself (chord error 0) when every point
// x of it is on the locus at a gain between the ends', in order: K(x) = -D(x)/N(x) (long double,
// from the coefficients) strictly monotone from K_p to K_q at 256 interior points. This is how a
// straight real-axis stretch between two special points (two breakaway points, say, where the
// reference below cannot start) is measured; anything else goes to the reference.
bool ExactRealSegment(const Reference& ref, const LocusPoint& p, const LocusPoint& q) {
  if (p.s.imag() != 0.0 || q.s.imag() != 0.0 || p.gain == q.gain) return false;
  const long double dir = q.gain > p.gain ? 1.0L : -1.0L;
  long double prev = p.gain;
  for (int j = 1; j < 256; ++j) {
    const long double x =
        p.s.real() + (static_cast<long double>(q.s.real()) - p.s.real()) * j / 256.0L;
    const long double k = ref.RealGain(x);
    if (!(dir * (k - prev) > 0.0L)) return false;
    prev = k;
  }
  return dir * (static_cast<long double>(q.gain) - prev) > 0.0L;
}

double MaxChordError(const TransferFunction& g, const Branches& branches) {
  const Reference ref(g);
  double worst = 0.0;
  for (const auto& b : branches) {
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
      const LocusPoint& p = b[i];
      const LocusPoint& q = b[i + 1];
      if (ExactRealSegment(ref, p, q)) continue;
      const bool backward = MultipleRootAt(g, p.gain, p.s);
      const double e = backward ? ChordError(ref, q.gain, q.s, p.gain, p.s)
                                : ChordError(ref, p.gain, p.s, q.gain, q.s);
      worst = std::max(worst, e);
    }
  }
  return worst;
}

// --- the peer-style baseline --------------------------------------------------------------------
// Parlett-Reinsch balancing (radix 2), what LAPACK's geev does before the QR iteration (and so
// numpy.roots and Octave's roots).
void Balance(Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  for (int sweep = 0, changed = 1; sweep < 100 && changed; ++sweep) {
    changed = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(a(j, i));
        r += std::abs(a(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double total = c + r;
      while (c < r / 2) {
        f *= 2;
        c *= 4;
      }
      while (c > 2 * r) {
        f /= 2;
        c /= 4;
      }
      if ((c + r) / f < 0.95 * total) {
        changed = 1;
        a.row(i) /= f;
        a.col(i) *= f;
      }
    }
  }
}

std::vector<Complex> CompanionRoots(const Polynomial& p) {
  const int n = p.Degree();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) c(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) c(i, n - 1) = -p[i] / p.Leading();
  Balance(c);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(c, false);
  std::vector<Complex> out;
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i)
    out.push_back(solver.eigenvalues()(i));
  return out;
}

std::vector<double> BaselineGains(int count, double k_first, double k_max,
                                  const std::vector<double>& breakaway) {
  std::vector<double> k = {0.0};
  const double a = std::log(k_first), b = std::log(k_max);
  for (int i = 0; i < count - 1; ++i)
    k.push_back(std::exp(a + (b - a) * i / std::max(1, count - 2)));
  k.insert(k.end(), breakaway.begin(), breakaway.end());
  std::sort(k.begin(), k.end());
  return k;
}

Branches Baseline(const TransferFunction& g, const std::vector<double>& gains) {
  Branches out;
  std::vector<Complex> previous;
  for (double k : gains) {
    std::vector<Complex> roots = CompanionRoots(g.Den() + k * g.Num());
    if (previous.empty()) {
      previous = roots;
      out.resize(roots.size());
    } else {
      // Greedy nearest neighbour: each previous root, in order, takes the nearest free new one.
      std::vector<Complex> sorted(previous.size());
      std::vector<char> used(roots.size(), 0);
      for (std::size_t i = 0; i < previous.size(); ++i) {
        std::size_t best = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < roots.size(); ++j) {
          if (used[j]) continue;
          const double dist = std::abs(roots[j] - previous[i]);
          if (dist < best_d) {
            best_d = dist;
            best = j;
          }
        }
        used[best] = 1;
        sorted[i] = roots[best];
      }
      previous = sorted;
    }
    for (std::size_t i = 0; i < previous.size(); ++i) out[i].push_back({k, previous[i]});
  }
  return out;
}

struct Comparison {
  int tracer_points = 0;
  double tracer_chord = 0.0;
  int baseline_gains = 0;
  int baseline_points = 0;
  double baseline_chord = 0.0;
  bool reached = false;
  double k_first = 0.0, k_max = 0.0;
  std::vector<double> breakaway;
};

int Points(const Branches& b) {
  int n = 0;
  for (const auto& x : b) n += static_cast<int>(x.size());
  return n;
}

const Comparison& Compare(int order) {
  static std::map<int, Comparison> cache;
  auto it = cache.find(order);
  if (it != cache.end()) return it->second;
  const TransferFunction g = Loop(order);
  const locus::RootLocusResult r = locus::RootLocus(g);
  Comparison c;
  c.tracer_points = r.diagnostics.points;
  c.tracer_chord = MaxChordError(g, r.branches);
  c.k_max = r.diagnostics.gain_max;
  for (const auto& b : r.breakaway) c.breakaway.push_back(b.gain);
  // The baseline's gain count for a first positive gain k_first: the first count on a x1.2 grid
  // whose largest chord error reaches the tracer's (the baseline's error is not monotone in the
  // count: where the samples fall decides whether two branches swap, so the first success is
  // taken, in the baseline's favour), then bisection between the last count that failed and that
  // one (a count below the grid point may reach it too). 0 when the cap is reached.
  constexpr int kMaxGains = 16384;
  auto count_for = [&](double k_first) {
    auto ok = [&](int count) {
      return MaxChordError(g, Baseline(g, BaselineGains(count, k_first, c.k_max, c.breakaway))) <=
             c.tracer_chord;
    };
    int lo = 0, hi = 16;
    while (hi < kMaxGains && !ok(hi)) {
      lo = hi;
      hi = static_cast<int>(std::ceil(1.2 * hi));
    }
    if (hi >= kMaxGains && !ok(kMaxGains)) return 0;
    hi = std::min(hi, kMaxGains);
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      (ok(mid) ? hi : lo) = mid;
    }
    return hi;
  };
  // The first positive gain of the log-spaced grid is the tracer's first step (both cover the
  // same gain range), taken from the trace with every point kept (keep_all_points: the default
  // output leaves out the collinear points of straight real-axis stretches, the first steps among
  // them, which would move the baseline's grid). The count depends on it: with
  // LOCUS_BENCH_FIRST_GAIN_SEARCH=1 in the environment the baseline takes the best of the tracer's
  // first gain and k_max 10^-j (j = 1, 2, ... down to the tracer's first gain) instead, in its
  // favour (slow: minutes at order 10, more at order 30).
  locus::RootLocusOptions all_points;
  all_points.keep_all_points = true;
  double k_tracer = c.k_max;
  for (const auto& b : locus::RootLocus(g, all_points).branches)
    for (const LocusPoint& p : b)
      if (p.gain > 0) k_tracer = std::min(k_tracer, p.gain);
  std::vector<double> candidates = {k_tracer};
  const char* search = std::getenv("LOCUS_BENCH_FIRST_GAIN_SEARCH");
  if (search != nullptr && std::string(search) == "1")
    for (double k = c.k_max / 10.0; k > k_tracer; k /= 10.0) candidates.push_back(k);
  int hi = 0;
  for (double k : candidates) {
    const int n = count_for(k);
    if (n > 0 && (hi == 0 || n < hi)) {
      hi = n;
      c.k_first = k;
    }
  }
  c.reached = hi > 0;
  if (!c.reached) {
    hi = kMaxGains;
    c.k_first = k_tracer;
  }
  const Branches base = Baseline(g, BaselineGains(hi, c.k_first, c.k_max, c.breakaway));
  c.baseline_gains = hi;
  c.baseline_points = Points(base);
  c.baseline_chord = MaxChordError(g, base);
  std::fprintf(stderr,
               "order %d: tracer %d points, max chord error %.3g; baseline %d gains from K = %.3g "
               "(%d points), max chord error %.3g%s; ratio %.1f\n",
               order, c.tracer_points, c.tracer_chord, c.baseline_gains, c.k_first,
               c.baseline_points, c.baseline_chord, c.reached ? "" : " (cap reached)",
               static_cast<double>(c.baseline_points) / c.tracer_points);
  return cache.emplace(order, c).first->second;
}

void BM_Trace(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const TransferFunction g = Loop(order);
  const Comparison& c = Compare(order);
  for (auto _ : state) {
    locus::RootLocusResult r = locus::RootLocus(g);
    benchmark::DoNotOptimize(r.branches.data());
  }
  state.counters["points"] = c.tracer_points;
  state.counters["max_chord"] = c.tracer_chord;
}

void BM_PeerBaseline(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const TransferFunction g = Loop(order);
  const Comparison& c = Compare(order);
  const std::vector<double> gains =
      BaselineGains(c.baseline_gains, c.k_first, c.k_max, c.breakaway);
  for (auto _ : state) {
    Branches b = Baseline(g, gains);
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["points"] = c.baseline_points;
  state.counters["max_chord"] = c.baseline_chord;
  state.counters["points_ratio"] = static_cast<double>(c.baseline_points) / c.tracer_points;
  state.counters["reached"] = c.reached ? 1 : 0;
}

// The loops of BM_PeerLocus in tests/bench/peers_bench.cpp (same definitions), [4/4] Pade.
TransferFunction PeerLoop(int index) {
  if (index == 0) {
    const locus::pilot::BuiltinScenario* row6 = locus::pilot::FindBuiltinScenario("hess-row6");
    return locus::SubstitutePade(row6->Build().OuterLoop().ToTransferFunction(), 4);
  }
  std::vector<Complex> poles = {0.0, -20.0};
  double k = 1.5 * 20.0;
  for (int i = 0; i < 14; ++i) {
    const double w = 0.5 * std::pow(1000.0, i / 13.0), z = 0.05 + 0.02 * i;
    const Complex p(-z * w, w * std::sqrt(1.0 - z * z));
    poles.push_back(p);
    poles.push_back(std::conj(p));
    k *= w * w;
  }
  return TransferFunction::FromZpk({}, poles, k);
}

void BM_TracePeer(benchmark::State& state) {
  const TransferFunction g = PeerLoop(static_cast<int>(state.range(0)));
  locus::RootLocusDiagnostics d;
  for (auto _ : state) {
    locus::RootLocusResult r = locus::RootLocus(g);
    benchmark::DoNotOptimize(r.branches.data());
    d = r.diagnostics;
  }
  state.counters["points"] = d.points;
  state.counters["accepted"] = d.steps_accepted;
  state.counters["rejected"] = d.steps_rejected;
  state.counters["checkpoints"] = d.checkpoints;
  state.counters["certified"] = d.certified;
  state.counters["resolves"] = d.resolves;
  state.counters["work"] = static_cast<double>(d.work);
  state.SetLabel(state.range(0) == 0 ? "row6 pade4" : "order30 peers");
}

}  // namespace

BENCHMARK(BM_TracePeer)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Trace)->Arg(3)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PeerBaseline)->Arg(3)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
