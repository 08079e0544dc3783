// The tracer's separation test (the method is described in root_locus.hpp): consecutive points
// of a branch closer to each other than to any other branch, steps split where they are not.
//
// A step of branch i is tested against another branch j by, in that order, j's start expansion
// (not started yet), j's bounding box over the segment, the box of j's step around the gain
// (FarBetween's box; for a law step, the box of its interpolant), j's interpolated point there
// with a margin, and j's corrected point. Every box a step of j has is formed once per call
// (SpanIndex; a branch's index rebuilt after its splits takes over the boxes of the steps the
// splits left alone). Most pairs of branches are far apart for many steps at once: the steps are
// grouped in slabs of gain, about kStepsPerSlab steps of each branch per slab, and a step is
// tested only against the branches whose boxes over its slab are within reach of the slab's
// steps of i; every other branch is one the per-step test would have skipped, or found too far
// to change the test or the split (the decisions are those of testing every pair).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

namespace {

constexpr double kSeparation = 0.8;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A slab holds about this many steps of each branch: the slab test costs n^2 box tests per
// slab, the per-step test up to n per step.
constexpr std::size_t kStepsPerSlab = 6;
constexpr std::size_t kMinSlabs = 4;  // fewer: one slab, no tubes (they would not pay)
constexpr std::size_t kMaxSlabs = 64;
// A branch farther than kReach times a step's length from the step's first point changes
// neither the step's test nor where it is split: Separate needs 1.25 (ell / kSeparation), the
// interpolated test with its chord margin 1.5625 (far * kSeparation >= 1.25 ell); 1e-9 of margin
// for the rounding of these tests.
constexpr double kReach = 1.5625 * (1.0 + 1e-9);

struct Box {
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  static Box Everything() { return {-kInf, kInf, -kInf, kInf}; }
  void Add(Complex s) {
    x0 = std::min(x0, s.real());
    x1 = std::max(x1, s.real());
    y0 = std::min(y0, s.imag());
    y1 = std::max(y1, s.imag());
  }
  void Add(const Box& b) {
    x0 = std::min(x0, b.x0);
    x1 = std::max(x1, b.x1);
    y0 = std::min(y0, b.y0);
    y1 = std::max(y1, b.y1);
  }
  void Pad(double p) {
    x0 -= p;
    x1 += p;
    y0 -= p;
    y1 += p;
  }
  // Whether s is farther than d from the box (squared distances: no hypot in this loop). The
  // maxima are std::max({a, 0.0, b})'s left to right (NaN and signed zeros included), without
  // its initializer list. The tests are inlined (GCC left some as calls in Separate's loop).
  [[gnu::always_inline]] bool Farther(Complex s, double d) const {
    const double dx = std::max(std::max(x0 - s.real(), 0.0), s.real() - x1);
    const double dy = std::max(std::max(y0 - s.imag(), 0.0), s.imag() - y1);
    return dx * dx + dy * dy > d * d;
  }
  // FarBetween's test: Farther with 1e-12 of margin.
  [[gnu::always_inline]] bool FartherBetween(Complex s, double d) const {
    const double dx = std::max(std::max(x0 - s.real(), s.real() - x1), 0.0);
    const double dy = std::max(std::max(y0 - s.imag(), s.imag() - y1), 0.0);
    return dx * dx + dy * dy > d * d * (1.0 + 1e-12);
  }
  // Whether every point of `box` is farther than d from this box (the same test as Farther's,
  // from the nearest corners: as large or smaller at every point). An empty box is farther than
  // anything.
  [[gnu::always_inline]] bool Farther(const Box& box, double d) const {
    const double dx = std::max(std::max(x0 - box.x1, 0.0), box.x0 - x1);
    const double dy = std::max(std::max(y0 - box.y1, 0.0), box.y0 - y1);
    return dx * dx + dy * dy > d * d;
  }
  bool Contains(Complex s) const {
    return s.real() >= x0 && s.real() <= x1 && s.imag() >= y0 && s.imag() <= y1;
  }
};

// Moduli bounded above by |re| + |im| (no square roots in these tests).
double L1(Complex z) {
  return std::abs(z.real()) + std::abs(z.imag());
}

// Whether (after - 1, after) are the nodes n0, n1 around t that Interpolate and FarBetween take
// for `after` (nodes[after - 1].t <= t < nodes[after].t): neither special, n1 not placed by a
// repair. Otherwise they decide nothing there or give a node's exact point.
bool PlainPair(const std::vector<Node>& nodes, std::size_t after) {
  return after >= 1 && after < nodes.size() && !nodes[after - 1].special && !nodes[after].special &&
         !nodes[after].jump;
}

// FarBetween's box of the Hermite step (n0, n1) (see there).
Box HermiteBox(const Node& n0, const Node& n1, double chord, double scale_floor) {
  const double h = std::abs(n1.t - n0.t);
  const double bulge = (4.0 / 27.0) * h * (L1(n0.v) + L1(n1.v));
  const double local = std::max({L1(n0.s), L1(n1.s), scale_floor});
  const double pad = (bulge + 4.0 * chord * (local + bulge)) * (1.0 + 1e-12);
  return {std::min(n0.s.real(), n1.s.real()) - pad, std::max(n0.s.real(), n1.s.real()) + pad,
          std::min(n0.s.imag(), n1.s.imag()) - pad, std::max(n0.s.imag(), n1.s.imag()) + pad};
}

// The box of a law step (n0, n1) that Separate's interpolated test needs. Its interpolant
// c + (s0 - c) ((K - Kp) / (K0 - Kp))^e at the gains K between K0 and K1 runs along the segment
// from s0 to c + (s0 - c) u1, u1 = ((K1 - Kp) / (K0 - Kp))^e (u is monotone in K); it is computed
// within 1e-12 of |c| + |s0 - c| max(1, u1), far above the rounding of the interpolant and of
// the gains. The box is padded further by Separate's margin 4 chord LocalScale at any of its
// points: a point farther than d from it is farther than d from the interpolant less that
// margin, and from n0. None when the law's base is not positive or the values are not finite.
std::optional<Box> LawBox(const Node& n0, const Node& n1, double chord, double scale_floor) {
  const Law& law = *n1.law;
  const double base = (n1.gain - law.pivot) / (n0.gain - law.pivot);
  if (!(base > 0.0)) return std::nullopt;
  const double u1 = std::pow(base, law.exponent);
  const Complex d0 = n0.s - law.centre;
  const double size = L1(law.centre) + L1(d0) * std::max(1.0, u1);
  if (!std::isfinite(u1) || !std::isfinite(size)) return std::nullopt;
  const double rounding = 1e-12 * size;
  Box box;
  box.Add(n0.s);
  box.Add(law.centre + d0 * u1);
  const double local = std::max(std::max(std::abs(box.x0), std::abs(box.x1)) +
                                    std::max(std::abs(box.y0), std::abs(box.y1)) + 2.0 * rounding,
                                scale_floor);
  box.Pad(rounding + 4.0 * chord * local * (1.0 + 1e-9));
  return box;
}

// Where a split of the law step (n0, n1) goes: the bisection on the predictor asks at each
// midpoint t whether |P(t) - s0| < want, P(t) = c + (s0 - c) u(t), u(t) = ((K - Kp) /
// (K0 - Kp))^e, K = sign e^t. |P - s0| = |s0 - c| |u - 1| grows with t (u is monotone and
// starts at 1), so the answer is t < t* with u(t*) = 1 +- want / |s0 - c|, formed here in
// closed form, except within `margin` of t* (the rounding of P, of the comparison and of t*,
// with a factor 16 on their bounds): the bisection evaluates P only there, and takes the same
// halves as evaluating it at every midpoint. None when t* is not formed with a margin below an
// eighth of the step (the bisection then evaluates every midpoint).
struct Crossing {
  double t = 0.0;
  double margin = 0.0;
};

std::optional<Crossing> LawCrossing(const Node& n0, const Node& n1, double want, double sign) {
  constexpr double eps = tol::kEps;
  const Law& law = *n1.law;
  const double kp = law.pivot, e = law.exponent;
  const double k0 = n0.gain - kp;
  const double rho1 = (n1.gain - kp) / k0;
  if (!(rho1 > 0.0) || e == 0.0 || !(want > 0.0)) return std::nullopt;
  const Complex d0 = n0.s - law.centre;
  const double dist = Modulus(d0);
  const double u1 = std::pow(rho1, e);
  if (!(dist > 0.0) || !std::isfinite(u1) || u1 == 1.0) return std::nullopt;
  const double u = u1 > 1.0 ? 1.0 + want / dist : 1.0 - want / dist;
  if (!(u > 0.0)) return std::nullopt;
  const double rho = std::pow(u, 1.0 / e);
  const double k = kp + rho * k0;
  if (!(k * sign > 0.0) || !std::isfinite(k)) return std::nullopt;
  const double t = std::log(std::abs(k));
  const double h = n1.t - n0.t;
  // d|P - s0|/dt = |s0 - c| |e| u |K / (K - Kp)| at t*; the rounding of |P - s0| there (P's
  // terms, and u through K - Kp and the power) over that slope, and the rounding of t* itself.
  const double rel_k = (std::abs(k) + std::abs(kp)) / std::abs(k - kp);
  const double slope = dist * std::abs(e) * u * std::abs(k) / std::abs(k - kp);
  const double error =
      8.0 * eps *
      (L1(law.centre) + L1(n0.s) + L1(d0) * std::max(u, 1.0) * (2.0 + std::abs(e) * rel_k));
  const double t_error = 8.0 * eps *
                         ((1.0 + std::abs(std::log(u) / e)) * rho * std::abs(k0) / std::abs(k) +
                          std::abs(kp) / std::abs(k) + std::abs(t) + 1.0);
  const double margin = 16.0 * (error / slope + t_error) + 1e-12 * std::abs(h);
  if (!std::isfinite(t) || !std::isfinite(margin) || !(margin < 0.125 * std::abs(h)))
    return std::nullopt;
  return Crossing{t, margin};
}

// Where every branch is indexed for one Separate call: the slabs of gain, per branch its nodes'
// gains (for the cursors), the box of each of its steps that can hold a tested gain, and the
// union of those boxes per slab.
enum class SpanKind : unsigned char { kUnknown, kNone, kHermite, kLaw };

struct Span {
  Box box;
  SpanKind kind = SpanKind::kUnknown;
};

struct SpanIndex {
  const std::vector<Node>* nodes = nullptr;
  std::size_t first = 0;    // the first node whose t exceeds the lowest tested gain
  std::vector<Span> span;   // span[m - first]: the step (nodes[m - 1], nodes[m]), formed once
  double cover_lo = kInf;   // the first non-special node's t
  double cover_hi = -kInf;  // the last node's t
  // Below this t the branch is on its start expansion from its pole (not started yet: the
  // special start node and a pole); -inf for any other branch.
  double start_t = -kInf;
  double chord = 0.0, scale_floor = 0.0;
  const Span& Of(std::size_t m) {
    Span& sp = span[m - first];
    if (sp.kind != SpanKind::kUnknown) return sp;
    sp.kind = SpanKind::kNone;
    const std::vector<Node>& n = *nodes;
    if (!PlainPair(n, m)) return sp;
    if (!n[m].law) {
      sp = {HermiteBox(n[m - 1], n[m], chord, scale_floor), SpanKind::kHermite};
    } else if (const std::optional<Box> law = LawBox(n[m - 1], n[m], chord, scale_floor)) {
      sp = {*law, SpanKind::kLaw};
    }
    return sp;
  }
  const Span* At(std::size_t after) {
    return after >= first && after < nodes->size() ? &Of(after) : nullptr;
  }
  bool Covers(double at) const { return cover_hi >= at && cover_lo <= at; }
};

}  // namespace

bool Tracer::FarBetween(const Branch& b, std::size_t after, Complex s, double d) const {
  // The nodes n0, n1 around t that Interpolate would take (a law or exact node: not decided
  // here). The cubic Hermite interpolant is the chord point plus tau (1 - tau)^2 h v0 - tau^2
  // (1 - tau) h v1, within (4/27) |h| (|v0| + |v1|) of the segment; Separate's margin
  // 4 chord LocalScale at the interpolant is at most 4 chord (max LocalScale of n0, n1 + that
  // bound). A box padded by both and farther than d from s: the interpolant minus its margin is
  // farther than d, and so is the branch between n0 and n1 (Separate's local box).
  const auto& nodes = b.nodes;
  if (!PlainPair(nodes, after) || nodes[after].law) return false;
  return HermiteBox(nodes[after - 1], nodes[after], set_.chord, loop_.scale_floor)
      .FartherBetween(s, d);
}

void Tracer::Separate(double t_from, double t_to) {
  // Consecutive points of a branch must be closer to each other than to any other branch at the
  // first point's gain: a step longer than kSeparation times that distance is split in two.
  constexpr int kMaxSplits = 40;
  constexpr double kNearSlack = 0.1;
  const std::size_t nb = branches_.size();
  if (nb == 0) return;
  auto first_index = [&](const Branch& b) {
    std::size_t k = 0;
    while (k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_from) ++k;
    return k;
  };
  // The steps tested are k = first .. last - 1 (n0 = nodes[k], n1 = nodes[k + 1]).
  auto last_index = [&](const Branch& b, std::size_t k) {
    while (k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_to) ++k;
    return k;
  };
  std::vector<Box> boxes(nb);
  std::size_t steps = 0;
  double t_lo = kInf, t_hi = -kInf;
  for (std::size_t i = 0; i < nb; ++i) {
    const Branch& b = branches_[i];
    double pad = 0.0;
    const std::size_t first = first_index(b);
    for (std::size_t k = first; k < b.nodes.size() && b.nodes[k].t <= t_to; ++k) {
      boxes[i].Add(b.nodes[k].s);
      pad = std::max(pad, 4.0 * set_.chord * loop_.LocalScale(b.nodes[k].s));
    }
    boxes[i].Pad(pad);
    for (std::size_t k = first, last = last_index(b, first); k < last; ++k) {
      if (!std::isfinite(b.nodes[k].t)) continue;
      ++steps;
      t_lo = std::min(t_lo, b.nodes[k].t);
      t_hi = std::max(t_hi, b.nodes[k].t);
    }
  }
  // Slab boundaries, about as many steps in each (from a histogram of the steps' gains):
  // slab s is bound[s] <= t < bound[s + 1], bound[0] the lowest tested gain.
  std::vector<double> bound = {t_lo};
  const std::size_t slabs_wanted =
      std::clamp<std::size_t>(steps / (kStepsPerSlab * nb), 1, kMaxSlabs);
  if (slabs_wanted >= kMinSlabs && t_hi > t_lo) {
    const std::size_t bins = 8 * slabs_wanted;
    const double width = (t_hi - t_lo) / static_cast<double>(bins);
    std::vector<std::size_t> count(bins, 0);
    for (const Branch& b : branches_) {
      for (std::size_t k = first_index(b), last = last_index(b, k); k < last; ++k) {
        if (std::isfinite(b.nodes[k].t))
          ++count[std::min(bins - 1, static_cast<std::size_t>((b.nodes[k].t - t_lo) / width))];
      }
    }
    std::size_t sum = 0, next = 1;
    for (std::size_t q = 0; q + 1 < bins && next < slabs_wanted; ++q) {
      sum += count[q];
      if (sum * slabs_wanted < next * steps) continue;
      bound.push_back(t_lo + static_cast<double>(q + 1) * width);
      while (next < slabs_wanted && sum * slabs_wanted >= next * steps) ++next;
    }
  }
  const std::size_t slabs = bound.size();
  auto slab_of = [&](double t) {
    const auto it = std::upper_bound(bound.begin() + 1, bound.end(), t);
    return static_cast<std::size_t>(it - bound.begin()) - 1;
  };
  // tube[j * slabs + s]: a box that holds, at every gain of slab s, what the per-step test
  // bounds branch j by (the union of its steps' boxes there, and its nodes' points: a node at
  // the tested gain is taken exactly, and the box of a law step need not hold its end node),
  // everything where a step of j is not decided by a box; not formed for a single slab (the
  // candidates are then those of the boxes over the segment).
  std::vector<SpanIndex> index(nb);
  std::vector<Box> tube(nb * slabs);
  // fresh (a rebuild after splits): per node, whether a split inserted it; the boxes of the
  // steps between two nodes that were neighbours before are taken over (the same two nodes).
  auto build_index = [&](std::size_t j, const std::vector<char>* fresh) {
    const Branch& bj = branches_[j];
    const auto& nodes = bj.nodes;
    SpanIndex& ix = index[j];
    std::vector<Span> old_span;
    const std::size_t old_first = ix.first;
    if (fresh) old_span = std::move(ix.span);
    ix.nodes = &nodes;
    ix.chord = set_.chord;
    ix.scale_floor = loop_.scale_floor;
    ix.cover_lo = kInf;
    for (const Node& n : nodes) {
      if (!n.special) {
        ix.cover_lo = n.t;
        break;
      }
    }
    ix.cover_hi = nodes.empty() ? -kInf : nodes.back().t;
    ix.start_t = nodes.size() >= 2 && nodes[0].special && bj.pole >= 0 ? nodes[1].t : -kInf;
    ix.first =
        static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), t_lo,
                                                  [](double x, const Node& n) { return x < n.t; }) -
                                 nodes.begin());
    ix.first = std::max<std::size_t>(ix.first, 1);
    if (slabs == 1) return;  // no spans, no tubes: FarBetween decides each step
    ix.span.assign(nodes.size() > ix.first ? nodes.size() - ix.first : 0, Span{});
    if (fresh && !old_span.empty()) {
      std::size_t inserted = 0;  // fresh nodes at or before m
      for (std::size_t m = 0; m < nodes.size(); ++m) {
        inserted += static_cast<std::size_t>((*fresh)[m]);
        if (m < ix.first || (*fresh)[m] || (*fresh)[m - 1]) continue;
        const std::size_t was = m - inserted;  // the step's index before the splits
        if (was >= old_first && was - old_first < old_span.size())
          ix.span[m - ix.first] = old_span[was - old_first];
      }
    }
    Box* row = tube.data() + j * slabs;
    std::fill(row, row + slabs, Box{});
    if (ix.first >= nodes.size()) return;
    // The slabs of nodes m - 1 and m, walked forward (the nodes, so their slabs, ascend in t):
    // slab_of's values (0 for the start node's t of -inf).
    auto advance = [&](std::size_t s, double t) {
      while (s + 1 < slabs && bound[s + 1] <= t) ++s;
      return s;
    };
    std::size_t lo = advance(0, nodes[ix.first - 1].t);
    for (std::size_t m = ix.first; m < nodes.size(); ++m) {
      const Span& sp = ix.Of(m);
      const Box& box = sp.kind == SpanKind::kNone ? Box::Everything() : sp.box;
      const std::size_t hi = advance(lo, nodes[m].t);
      for (std::size_t s = lo; s <= hi; ++s) row[s].Add(box);
      row[hi].Add(nodes[m].s);
      lo = hi;
    }
  };
  for (std::size_t j = 0; j < nb; ++j) build_index(j, nullptr);
  std::vector<char> fresh;
  // Per slab of branch i: the box of its steps' first points, their longest step and lowest
  // gain. A step of the slab that starts in that box and is no longer is tested against the
  // slab's candidates only: the branches not unstarted there whose box over the segment and
  // whose tube over the slab are not provably farther than the reach of the slab's steps.
  std::vector<Box> reach(slabs);
  std::vector<double> ell_slab(slabs), t_slab(slabs);
  std::vector<std::size_t> candidates, every(nb);
  candidates.reserve(nb);
  for (std::size_t j = 0; j < nb; ++j) every[j] = j;

  std::vector<char> have_ip(nb), have_at(nb);
  std::vector<std::optional<Interpolant>> ips(nb);
  std::vector<std::optional<Complex>> ats(nb);
  std::vector<std::pair<double, std::size_t>> near;  // (lower bound of the distance, branch)
  near.reserve(nb);
  // Per other branch, the index of its first node after n0's t: n0's t does not decrease along
  // branch i (a split inserts a node after n0), so each cursor only moves forward.
  std::vector<std::size_t> after(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    Branch& b = branches_[i];
    // A mirror's steps are its primary's mirrored, tested there against branches that are
    // mirrored too (root_locus_mirror.cpp); its splits are the primary's, synced below.
    if (b.mirror >= 0) continue;
    int splits = 0;
    bool split_any = false;
    fresh.assign(b.nodes.size(), 0);
    for (std::size_t j = 0; j < nb; ++j) after[j] = index[j].first;
    const std::size_t first = first_index(b);
    std::fill(reach.begin(), reach.end(), Box{});
    std::fill(ell_slab.begin(), ell_slab.end(), 0.0);
    std::fill(t_slab.begin(), t_slab.end(), kInf);
    for (std::size_t k = first, last = last_index(b, first); k < last; ++k) {
      if (!std::isfinite(b.nodes[k].t)) continue;
      const std::size_t s = slab_of(b.nodes[k].t);
      reach[s].Add(b.nodes[k].s);
      ell_slab[s] = std::max(ell_slab[s], Modulus(b.nodes[k + 1].s - b.nodes[k].s));
      t_slab[s] = std::min(t_slab[s], b.nodes[k].t);
    }
    std::size_t cand_slab = slabs;
    bool qualified = false;
    // The other branches at n0's gain, interpolated and located, kept while n0 stays the same
    // node (a split shortens the step but moves neither n0 nor the other branches): the same
    // values a repeated Interpolate or Locate would give.
    std::size_t cached_k = std::numeric_limits<std::size_t>::max();
    for (std::size_t k = first; k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_to;) {
      if (Spend(1, b.nodes[k].gain)) return;
      // References: b.nodes changes only by the insertion that ends a split's iteration.
      const Node& n0 = b.nodes[k];
      const Node& n1 = b.nodes[k + 1];
      const double ell = Modulus(n1.s - n0.s);
      if (k != cached_k) {
        std::fill(have_ip.begin(), have_ip.end(), 0);
        std::fill(have_at.begin(), have_at.end(), 0);
        cached_k = k;
        // Decided on n0's first test (the later ones, after splits, have shorter steps).
        const std::size_t s = std::isfinite(n0.t) ? slab_of(n0.t) : slabs;
        qualified = s < slabs && n0.t >= t_slab[s] && ell <= ell_slab[s] && reach[s].Contains(n0.s);
        if (qualified && s != cand_slab) {
          cand_slab = s;
          candidates.clear();
          for (std::size_t j = 0; j < nb; ++j) {
            const Branch& other = branches_[j];
            if (j == i || other.nodes.size() < 2) continue;
            const bool unstarted =
                other.nodes[0].special && other.pole >= 0 && other.nodes[1].t > t_slab[s];
            if (!unstarted &&
                (boxes[j].Farther(reach[s], ell_slab[s] / kSeparation) ||
                 (slabs > 1 && tube[j * slabs + s].Farther(reach[s], kReach * ell_slab[s]))))
              continue;
            candidates.push_back(j);
          }
        }
      }
      if (n0.special || n1.special || n1.jump || ell == 0.0 || splits >= kMaxSplits) {
        if (splits >= kMaxSplits) {
          Note("a step at K = " + locus::Format(n0.gain) +
               " could not be split until it was shorter than the distance to the next branch");
        }
        ++k;
        splits = 0;
        continue;
      }
      double dmin = std::numeric_limits<double>::infinity();
      for (const std::size_t j : qualified ? candidates : every) {
        if (j == i) continue;
        const Branch& other = branches_[j];
        const std::size_t size = other.nodes.size();
        if (size < 2) continue;
        SpanIndex& ix = index[j];
        if (ix.start_t > n0.t) {
          // Not started yet at this gain: on its start expansion from the pole.
          const Factor& p = loop_.fden.factors[static_cast<std::size_t>(other.pole)];
          const double ratio = std::abs(n0.gain / other.nodes[1].gain);
          const Complex s =
              p.root + (other.nodes[1].s - p.root) *
                           (p.multiplicity == 1 ? ratio : std::pow(ratio, 1.0 / p.multiplicity));
          dmin = std::min(dmin, Modulus(s - n0.s));
          continue;
        }
        // Farther than ell / kSeparation = 1.25 ell: passes the split test whatever its
        // located point (a bound of ell let a branch 1 to 1.25 steps away go unchecked).
        if (boxes[j].Farther(n0.s, ell / kSeparation) || !ix.Covers(n0.t)) continue;
        std::size_t& next = after[j];
        while (next < size && other.nodes[next].t <= n0.t) ++next;
        if (slabs == 1) {
          if (!have_ip[j] && FarBetween(other, next, n0.s, ell / kSeparation)) continue;
        } else if (const Span* sp = ix.At(next)) {
          // FarBetween's test, and a law step whose interpolant, less the margin below, is
          // too far to matter (the test below would find it so).
          if (sp->kind == SpanKind::kHermite && !have_ip[j] &&
              sp->box.FartherBetween(n0.s, ell / kSeparation))
            continue;
          if (sp->kind == SpanKind::kLaw && sp->box.Farther(n0.s, kReach * ell)) continue;
        }
        // The interpolated position (within the chord tolerance of the branch, margin 4x) is
        // enough where it is clearly far; the corrected one where the test could go either way.
        if (!have_ip[j]) {
          ips[j] = InterpolateFrom(other, next, n0.t, std::abs(n0.gain));
          have_ip[j] = 1;
        }
        const std::optional<Interpolant>& ip = ips[j];
        if (!ip) continue;  // nothing to locate there either
        const double margin = 4.0 * set_.chord * loop_.LocalScale(ip->s);
        const double far = Modulus(ip->s - n0.s) - margin;
        if (ip->exact || far * kSeparation >= 1.25 * ell) {
          dmin = std::min(dmin, ip->exact ? Modulus(ip->s - n0.s) : far);
          continue;
        }
        // The other branch is, between its two nodes around n0's gain, within its chord error
        // (at most chord * scale) of their segment: when the padded box of that segment is
        // farther than ell / kSeparation from n0, so is the located point, and a distance of at
        // least 1.25 ell changes neither the split test nor where a split goes (0.7 dmin >
        // 0.5 ell): no Newton polish needed.
        Box local;
        for (const Node* n : {ip->n0, ip->n1}) {
          const double pad = 4.0 * set_.chord * loop_.LocalScale(n->s);
          local.x0 = std::min(local.x0, n->s.real() - pad);
          local.x1 = std::max(local.x1, n->s.real() + pad);
          local.y0 = std::min(local.y0, n->s.imag() - pad);
          local.y1 = std::max(local.y1, n->s.imag() + pad);
        }
        if (local.Farther(n0.s, ell / kSeparation)) continue;
        near.emplace_back(far, j);
      }
      // The branches that need their corrected point, nearest first by the lower bound `far`:
      // one whose bound is beyond both the nearest located distance and 1.25 ell changes neither
      // dmin where it decides anything (it is then not the nearest, or too far to split or to
      // move the split) nor the split test, so it is not polished (kNearSlack ell of margin for
      // interpolants off by more than the chord margin, law leaps along an asymptote).
      if (near.size() > 1) std::sort(near.begin(), near.end());
      for (const auto& [far, j] : near) {
        if (far - kNearSlack * ell >= std::min(dmin, ell / kSeparation)) break;
        if (!have_at[j]) {
          ats[j] = Locate(branches_[j], n0.t, std::abs(n0.gain));
          have_at[j] = 1;
        }
        if (const std::optional<Complex>& s = ats[j]) dmin = std::min(dmin, Modulus(*s - n0.s));
      }
      near.clear();
      if (ell <= kSeparation * dmin) {
        ++k;
        splits = 0;
        continue;
      }
      // Split where the predicted curve is 0.7 dmin away from n0 (bisection on the predictor).
      auto predict = [&](double t) {
        if (n1.law) return n1.law->Predict(n0.s, n0.gain, Gain(std::exp(t)));
        const double h = n1.t - n0.t, tau = (t - n0.t) / h;
        const double tau2 = tau * tau, tau3 = tau2 * tau;
        return (2 * tau3 - 3 * tau2 + 1) * n0.s + (tau3 - 2 * tau2 + tau) * h * n0.v +
               (-2 * tau3 + 3 * tau2) * n1.s + (tau3 - tau2) * h * n1.v;
      };
      const double want = std::min(0.7 * dmin, 0.5 * ell);
      // To 2^-24 of the step in t (the split's place needs no more: 50 halvings cost a law
      // step's 50 exp and pow calls each). On a law step the predictor is evaluated only next
      // to its crossing (LawCrossing), with the same halves taken.
      const std::optional<Crossing> cross =
          n1.law ? LawCrossing(n0, n1, want, loop_.sign) : std::nullopt;
      double lo = n0.t, hi = n1.t;
      for (int it = 0; it < 24; ++it) {
        const double t = 0.5 * (lo + hi);
        bool below = false;
        if (cross && t < cross->t - cross->margin) {
          below = true;
        } else if (cross && t > cross->t + cross->margin) {
          below = false;
        } else {
          below = Modulus(predict(t) - n0.s) < want;
        }
        (below ? lo : hi) = t;
      }
      const double t_mid = lo > n0.t ? lo : 0.5 * (n0.t + n1.t);
      const double mag_mid = std::exp(t_mid);
      // The corrector starts from the refined interpolant of the step (Refine) at t_mid.
      const Complex guess = Refine(Interpolant{predict(t_mid), false, &n0, &n1}, t_mid, mag_mid);
      std::optional<Node> mid = Correct(guess, t_mid, Gain(mag_mid), n0.real && n1.real, ell);
      if (!mid) {
        splits = kMaxSplits;
        continue;
      }
      mid->law = n1.law;
      b.nodes.insert(b.nodes.begin() + static_cast<long>(k) + 1, *mid);
      fresh.insert(fresh.begin() + static_cast<long>(k) + 1, 1);
      ++splits;
      split_any = true;
    }
    if (split_any) {
      build_index(i, &fresh);
      if (b.mirrored_by >= 0) {
        const auto m = static_cast<std::size_t>(b.mirrored_by);
        SyncMirror(m);
        const Branch& bm = branches_[m];
        std::vector<char> fresh_m(bm.nodes.size(), 0);
        for (std::size_t k = bm.mirror_base; k < bm.nodes.size(); ++k)
          fresh_m[k] = fresh[k - bm.mirror_base + bm.mirror_from];
        build_index(m, &fresh_m);
      }
    }
  }
}

}  // namespace locus::detail::trace
