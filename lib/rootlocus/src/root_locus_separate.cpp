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
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "root_locus_separate_geometry.hpp"
#include "root_locus_thread_spare.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

using namespace separation;  // NOLINT: Box, HermiteBox, LawBox, LawCrossing, Mod

namespace {

constexpr double kSeparation = 0.8;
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

}  // namespace

// Separate's storage, kept from one call to the next (no allocation once it has grown).
struct Tracer::SeparateScratch {
  std::vector<SpanIndex> index;
  std::vector<Box> tube;
  std::vector<double> bound;
  std::vector<std::size_t> count;
  std::vector<Slab> slab;
  std::vector<std::size_t> candidates, every;
  std::vector<std::optional<Interpolant>> ips;
  std::vector<std::optional<Complex>> ats;
  std::vector<std::pair<double, std::size_t>> near;  // (lower bound of the distance, branch)
  std::vector<char> fresh, fresh_m;
  std::vector<Span> old_span;
  unsigned stamp = 0;
};

// Kept per thread from one tracer to the next: nothing carries over (ips and ats are read
// under the current call's stamps only).
template struct ThreadSpare<Tracer::SeparateScratch>;

bool Tracer::FarBetween(const Branch& b, std::size_t after, Complex s, double d) const {
  // The nodes n0, n1 around t that Interpolate would take (a law or exact node: not decided
  // here). The cubic Hermite interpolant is the chord point plus tau (1 - tau)^2 h v0 - tau^2
  // (1 - tau) h v1, within (4/27) |h| (|v0| + |v1|) of the segment; Separate's margin
  // 4 chord LocalScale at the interpolant is at most 4 chord (max LocalScale of n0, n1 + that
  // bound). A box padded by both and farther than d from s: the interpolant minus its margin is
  // farther than d, and so is the branch between n0 and n1 (Separate's local box).
  return FarBetweenNodes(b.nodes, after, s, d, set_.chord, loop_.scale_floor);
}

void Tracer::Separate(double t_from, double t_to) {
  // Consecutive points of a branch must be closer to each other than to any other branch at the
  // first point's gain: a step longer than kSeparation times that distance is split in two.
  constexpr int kMaxSplits = 40;
  constexpr double kNearSlack = 0.1;
  const std::size_t nb = branches_.size();
  if (nb == 0) return;
  if (!separate_) separate_.reset(ThreadSpare<SeparateScratch>::Take());
  SeparateScratch& sc = *separate_;
  std::vector<SpanIndex>& index = sc.index;
  if (index.size() < nb) index.resize(nb);
  // Per branch: the steps tested, k = from .. to - 1 (n0 = nodes[k], n1 = nodes[k + 1]), and
  // its box over the segment (its nodes up to t_to, padded by the margin of any of them).
  std::size_t steps = 0;
  double t_lo = kInf, t_hi = -kInf;
  const double margin_scale = 4.0 * set_.chord;
  const bool monotone = margin_scale >= 0.0;
  for (std::size_t i = 0; i < nb; ++i) {
    const std::vector<Node>& nodes = branches_[i].nodes;
    const std::size_t size = nodes.size();
    SpanIndex& ix = index[i];
    std::size_t first = 0;
    while (first + 1 < size && nodes[first + 1].t <= t_from) ++first;
    // The box over nodes first .. last, each at or below t_to (found on the way), padded by the
    // largest 4 chord LocalScale(s). Where |s| is a square root (Modulus), from the largest
    // |s|^2 (the square root and the product by 4 chord >= 0 are monotone).
    std::size_t last = first;
    Box box;
    double pad = 0.0;
    if (first < size && nodes[first].t <= t_to) {
      double norm_max = 0.0;
      for (std::size_t k = first;; ++k) {
        const Complex z = nodes[k].s;
        box.Add(z);
        const double n = z.real() * z.real() + z.imag() * z.imag();
        if (monotone && n > 1e-290 && n < 1e290) {
          norm_max = std::max(norm_max, n);
        } else {
          pad = std::max(pad, margin_scale * loop_.LocalScale(z));
        }
        if (!(k + 1 < size && nodes[k + 1].t <= t_to)) {
          last = k;
          break;
        }
      }
      if (norm_max > 0.0)
        pad = std::max(pad, margin_scale * std::max(std::sqrt(norm_max), loop_.scale_floor));
    } else {
      while (last + 1 < size && nodes[last + 1].t <= t_to) ++last;
    }
    box.Pad(pad);
    ix.box = box;
    ix.from = first;
    ix.to = last;
    // The steps first .. last - 1; for a branch not mirrored, its single slab (the longest step
    // from the largest |step|^2 where Modulus is its square root, as above).
    const bool tested = branches_[i].mirror < 0;
    Slab whole;
    double step_max = 0.0;
    for (std::size_t k = first; k < last; ++k) {
      if (!std::isfinite(nodes[k].t)) continue;
      ++steps;
      t_lo = std::min(t_lo, nodes[k].t);
      t_hi = std::max(t_hi, nodes[k].t);
      if (!tested) continue;
      whole.reach.Add(nodes[k].s);
      const Complex d = nodes[k + 1].s - nodes[k].s;
      const double n = d.real() * d.real() + d.imag() * d.imag();
      if (n > 1e-290 && n < 1e290) {
        step_max = std::max(step_max, n);
      } else {
        whole.ell = std::max(whole.ell, Modulus(d));
      }
      whole.t = std::min(whole.t, nodes[k].t);
    }
    if (step_max > 0.0) whole.ell = std::max(whole.ell, std::sqrt(step_max));
    ix.whole = whole;
  }
  // Slab boundaries, about as many steps in each (from a histogram of the steps' gains):
  // slab s is bound[s] <= t < bound[s + 1], bound[0] the lowest tested gain.
  std::vector<double>& bound = sc.bound;
  bound.assign(1, t_lo);
  const std::size_t slabs_wanted =
      std::clamp<std::size_t>(steps / (kStepsPerSlab * nb), 1, kMaxSlabs);
  if (slabs_wanted >= kMinSlabs && t_hi > t_lo) {
    const std::size_t bins = 8 * slabs_wanted;
    const double width = (t_hi - t_lo) / static_cast<double>(bins);
    std::vector<std::size_t>& count = sc.count;
    count.assign(bins, 0);
    for (std::size_t i = 0; i < nb; ++i) {
      const std::vector<Node>& nodes = branches_[i].nodes;
      for (std::size_t k = index[i].from; k < index[i].to; ++k) {
        if (std::isfinite(nodes[k].t))
          ++count[std::min(bins - 1, static_cast<std::size_t>((nodes[k].t - t_lo) / width))];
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
  // slab_of's value at a finite t (always 0 for a single slab).
  auto slab_of = [&](double t) __attribute__((always_inline))->std::size_t {
    if (slabs == 1) return 0;
    const auto it = std::upper_bound(bound.begin() + 1, bound.end(), t);
    return static_cast<std::size_t>(it - bound.begin()) - 1;
  };
  // tube[j * slabs + s]: a box that holds, at every gain of slab s, what the per-step test
  // bounds branch j by (the union of its steps' boxes there, and its nodes' points: a node at
  // the tested gain is taken exactly, and the box of a law step need not hold its end node),
  // everything where a step of j is not decided by a box; not formed for a single slab (the
  // candidates are then those of the boxes over the segment).
  std::vector<Box>& tube = sc.tube;
  if (slabs > 1) tube.resize(nb * slabs);
  // fresh (a rebuild after splits): per node, whether a split inserted it; the boxes of the
  // steps between two nodes that were neighbours before are taken over (the same two nodes).
  auto build_index = [&](std::size_t j, const std::vector<char>* fresh) {
    const Branch& bj = branches_[j];
    const auto& nodes = bj.nodes;
    SpanIndex& ix = index[j];
    std::vector<Span>& old_span = sc.old_span;
    old_span.clear();
    const std::size_t old_first = ix.first;
    if (fresh) old_span.swap(ix.span);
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
    ix.span.clear();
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
    // Row lo is formed in `cur` (the same additions in the same order), stored when the walk
    // leaves its slab.
    std::size_t lo = advance(0, nodes[ix.first - 1].t);
    Box cur = row[lo];
    for (std::size_t m = ix.first; m < nodes.size(); ++m) {
      const Span& sp = ix.Of(m);
      const Box& box = sp.kind == SpanKind::kNone ? Box::Everything() : sp.box;
      const std::size_t hi = advance(lo, nodes[m].t);
      cur.Add(box);
      if (hi != lo) {
        row[lo] = cur;
        for (std::size_t s = lo + 1; s < hi; ++s) row[s].Add(box);
        cur = row[hi];
        cur.Add(box);
      }
      cur.Add(nodes[m].s);
      lo = hi;
    }
    row[lo] = cur;
  };
  for (std::size_t j = 0; j < nb; ++j) build_index(j, nullptr);
  std::vector<char>& fresh = sc.fresh;
  // Per slab of branch i: the box of its steps' first points, their longest step and lowest
  // gain. A step of the slab that starts in that box and is no longer is tested against the
  // slab's candidates only: the branches not unstarted there whose box over the segment and
  // whose tube over the slab are not provably farther than the reach of the slab's steps.
  std::vector<Slab>& slab = sc.slab;
  std::vector<std::size_t>& candidates = sc.candidates;
  std::vector<std::size_t>& every = sc.every;
  every.resize(nb);
  for (std::size_t j = 0; j < nb; ++j) every[j] = j;
  candidates.reserve(nb);
  // The other branches at n0's gain, interpolated and located, kept while n0 stays the same
  // node (a split shortens the step but moves neither n0 nor the other branches): the same
  // values a repeated Interpolate or Locate would give. ips[j] and ats[j] hold them while
  // index[j]'s stamps are the current n0's.
  std::vector<std::optional<Interpolant>>& ips = sc.ips;
  std::vector<std::optional<Complex>>& ats = sc.ats;
  if (ips.size() < nb) ips.resize(nb);
  if (ats.size() < nb) ats.resize(nb);
  std::vector<std::pair<double, std::size_t>>& near = sc.near;
  near.clear();
  const double chord = set_.chord, scale_floor = loop_.scale_floor;
  std::size_t last_primary = 0;
  for (std::size_t i = 0; i < nb; ++i)
    if (branches_[i].mirror < 0) last_primary = i;
  for (std::size_t i = 0; i < nb; ++i) {
    Branch& b = branches_[i];
    // A mirror's steps are its primary's mirrored, tested there against branches that are
    // mirrored too (root_locus_mirror.cpp); its splits are the primary's, synced below.
    if (b.mirror >= 0) continue;
    int splits = 0;
    bool split_any = false;
    fresh.assign(b.nodes.size(), 0);
    // Per other branch, the index of its first node after n0's t: n0's t does not decrease
    // along branch i (a split inserts a node after n0), so each cursor only moves forward.
    for (std::size_t j = 0; j < nb; ++j) index[j].after = index[j].first;
    const std::size_t first = index[i].from;
    if (slabs == 1) {
      slab.assign(1, index[i].whole);
    } else {
      slab.assign(slabs, Slab{});
      for (std::size_t k = first, last = index[i].to; k < last; ++k) {
        if (!std::isfinite(b.nodes[k].t)) continue;
        Slab& sl = slab[slab_of(b.nodes[k].t)];
        sl.reach.Add(b.nodes[k].s);
        sl.ell = std::max(sl.ell, Mod(b.nodes[k + 1].s - b.nodes[k].s));
        sl.t = std::min(sl.t, b.nodes[k].t);
      }
    }
    std::size_t cand_slab = slabs;
    // A single slab without candidates: a step it qualifies meets no branch (dmin infinite)
    // and is not split. Until a split moves the nodes, it qualifies each step from .. to - 1
    // with a finite t and |step|^2 in Mod's range (the slab is formed from them); once the
    // candidates are found empty (at the first qualified step), those steps are only counted.
    bool no_candidates = false;
    const std::size_t slab_to = index[i].to;
    bool qualified = false;
    std::size_t cached_k = std::numeric_limits<std::size_t>::max();
    for (std::size_t k = first; k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_to;) {
      if (Spend(1, b.nodes[k].gain)) return;
      // References: b.nodes changes only by the insertion that ends a split's iteration.
      const Node& n0 = b.nodes[k];
      const Node& n1 = b.nodes[k + 1];
      if (no_candidates && k < slab_to && std::isfinite(n0.t)) {
        const Complex d = n1.s - n0.s;
        const double n = d.real() * d.real() + d.imag() * d.imag();
        if (n > 1e-290 && n < 1e290) {
          ++k;
          splits = 0;
          continue;
        }
      }
      const double ell = Mod(n1.s - n0.s);
      if (k != cached_k) {
        if (++sc.stamp == 0) {  // wrapped: no stamp may match a new one
          for (SpanIndex& ix : index) ix.ip_stamp = ix.at_stamp = 0;
          sc.stamp = 1;
        }
        cached_k = k;
        // Decided on n0's first test (the later ones, after splits, have shorter steps).
        const std::size_t s = std::isfinite(n0.t) ? slab_of(n0.t) : slabs;
        qualified =
            s < slabs && n0.t >= slab[s].t && ell <= slab[s].ell && slab[s].reach.Contains(n0.s);
        if (qualified && s != cand_slab) {
          cand_slab = s;
          candidates.clear();
          const Slab& sl = slab[s];
          const double box_reach = sl.ell / kSeparation, tube_reach = kReach * sl.ell;
          const double box_reach2 = box_reach * box_reach, tube_reach2 = tube_reach * tube_reach;
          for (std::size_t j = 0; j < nb; ++j) {
            if (j == i || branches_[j].nodes.size() < 2) continue;
            // Unstarted at the slab's lowest gain (start_t: its start node's gain, see there).
            const SpanIndex& ix = index[j];
            const bool unstarted = ix.start_t > sl.t;
            if (!unstarted && (ix.box.FartherSq(sl.reach, box_reach2) ||
                               (slabs > 1 && tube[j * slabs + s].FartherSq(sl.reach, tube_reach2))))
              continue;
            candidates.push_back(j);
          }
          no_candidates = slabs == 1 && candidates.empty() && !split_any;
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
      const unsigned stamp = sc.stamp;
      // Farther than ell / kSeparation = 1.25 ell: passes the split test whatever its located
      // point (a bound of ell let a branch 1 to 1.25 steps away go unchecked).
      const double reach_split = ell / kSeparation;
      const double reach_split2 = reach_split * reach_split;
      const double s0x = n0.s.real(), s0y = n0.s.imag();
      double dmin = std::numeric_limits<double>::infinity();
      // The candidates are neither branch i nor a branch of fewer than two nodes (the other
      // branches do not change while branch i is tested).
      const std::vector<std::size_t>& tested = qualified ? candidates : every;
      for (const std::size_t j : tested) {
        if (!qualified && (j == i || branches_[j].nodes.size() < 2)) continue;
        SpanIndex& ix = index[j];
        if (ix.start_t > n0.t) {
          // Not started yet at this gain: on its start expansion from the pole.
          const Branch& other = branches_[j];
          const Factor& p = loop_.fden.factors[static_cast<std::size_t>(other.pole)];
          const double ratio = std::abs(n0.gain / other.nodes[1].gain);
          const Complex s =
              p.root + (other.nodes[1].s - p.root) *
                           (p.multiplicity == 1 ? ratio : std::pow(ratio, 1.0 / p.multiplicity));
          dmin = std::min(dmin, Modulus(s - n0.s));
          continue;
        }
        if (ix.box.FartherSq(s0x, s0y, reach_split2) || !ix.Covers(n0.t)) continue;
        const Branch& other = branches_[j];
        const std::size_t size = other.nodes.size();
        std::size_t& next = ix.after;
        while (next < size && other.nodes[next].t <= n0.t) ++next;
        const bool have_ip = ix.ip_stamp == stamp;
        if (slabs == 1) {
          if (!have_ip && FarBetweenNodes(other.nodes, next, n0.s, reach_split, chord, scale_floor))
            continue;
        } else if (const Span* sp = ix.At(next)) {
          // FarBetween's test, and a law step whose interpolant, less the margin below, is
          // too far to matter (the test below would find it so).
          if (sp->kind == SpanKind::kHermite && !have_ip &&
              sp->box.FartherBetween(n0.s, reach_split))
            continue;
          if (sp->kind == SpanKind::kLaw && sp->box.Farther(n0.s, kReach * ell)) continue;
        }
        // The interpolated position (within the chord tolerance of the branch, margin 4x) is
        // enough where it is clearly far; the corrected one where the test could go either way.
        if (!have_ip) {
          ips[j] = InterpolateFrom(other, next, n0.t, std::abs(n0.gain));
          ix.ip_stamp = stamp;
        }
        const std::optional<Interpolant>& ip = ips[j];
        if (!ip) continue;  // nothing to locate there either
        const double margin = 4.0 * chord * loop_.LocalScale(ip->s);
        const double far = Mod(ip->s - n0.s) - margin;
        if (ip->exact || far * kSeparation >= 1.25 * ell) {
          dmin = std::min(dmin, ip->exact ? Mod(ip->s - n0.s) : far);
          continue;
        }
        // The other branch is, between its two nodes around n0's gain, within its chord error
        // (at most chord * scale) of their segment: when the padded box of that segment is
        // farther than ell / kSeparation from n0, so is the located point, and a distance of at
        // least 1.25 ell changes neither the split test nor where a split goes (0.7 dmin >
        // 0.5 ell): no Newton polish needed.
        Box local;
        for (const Node* n : {ip->n0, ip->n1}) {
          const double pad = 4.0 * chord * loop_.LocalScale(n->s);
          local.x0 = std::min(local.x0, n->s.real() - pad);
          local.x1 = std::max(local.x1, n->s.real() + pad);
          local.y0 = std::min(local.y0, n->s.imag() - pad);
          local.y1 = std::max(local.y1, n->s.imag() + pad);
        }
        if (local.Farther(n0.s, reach_split)) continue;
        near.emplace_back(far, j);
      }
      // The branches that need their corrected point, nearest first by the lower bound `far`:
      // one whose bound is beyond both the nearest located distance and 1.25 ell changes neither
      // dmin where it decides anything (it is then not the nearest, or too far to split or to
      // move the split) nor the split test, so it is not polished (kNearSlack ell of margin for
      // interpolants off by more than the chord margin, law leaps along an asymptote).
      if (near.size() > 1) std::sort(near.begin(), near.end());
      for (const auto& [far, j] : near) {
        if (far - kNearSlack * ell >= std::min(dmin, reach_split)) break;
        if (index[j].at_stamp != stamp) {
          ats[j] = Locate(branches_[j], n0.t, std::abs(n0.gain));
          index[j].at_stamp = stamp;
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
      auto predict = [&](double t) __attribute__((always_inline)) {
        if (n1.law) return n1.law->Predict(n0.s, n0.gain, Gain(std::exp(t)));
        const double h = n1.t - n0.t, tau = (t - n0.t) / h;
        const double tau2 = tau * tau, tau3 = tau2 * tau;
        return (2 * tau3 - 3 * tau2 + 1) * n0.s + (tau3 - 2 * tau2 + tau) * h * n0.v +
               (-2 * tau3 + 3 * tau2) * n1.s + (tau3 - tau2) * h * n1.v;
      };
      const double want = std::min(0.7 * dmin, 0.5 * ell);
      // To 2^-24 of the step in t (the split's place needs no more: 50 halvings cost a law
      // step's 50 exp and pow calls each).
      double lo = n0.t, hi = n1.t;
      if (!n1.law) {
        // On a Hermite step it is evaluated only where HermiteGap does not decide.
        const HermiteGap gap(n0, n1, want);
        for (int it = 0; it < 24; ++it) {
          const double t = 0.5 * (lo + hi);
          const int decided = gap.Below(t, want);
          const bool below = decided >= 0 ? decided == 1 : Mod(predict(t) - n0.s) < want;
          (below ? lo : hi) = t;
        }
      } else {
        // On a law step only next to its crossing (LawCrossing), with the same halves taken.
        const std::optional<Crossing> cross = LawCrossing(n0, n1, want, loop_.sign);
        for (int it = 0; it < 24; ++it) {
          const double t = 0.5 * (lo + hi);
          bool below = false;
          if (cross && t < cross->t - cross->margin) {
            below = true;
          } else if (cross && t > cross->t + cross->margin) {
            below = false;
          } else {
            below = Mod(predict(t) - n0.s) < want;
          }
          (below ? lo : hi) = t;
        }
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
      b.dirty_from = std::min(b.dirty_from, k + 1);
      fresh.insert(fresh.begin() + static_cast<long>(k) + 1, 1);
      ++splits;
      split_any = true;
      no_candidates = false;  // the nodes moved
    }
    if (split_any) {
      // The index serves the primaries after i only.
      const bool later = i < last_primary;
      if (later) build_index(i, &fresh);
      if (b.mirrored_by >= 0) {
        const auto m = static_cast<std::size_t>(b.mirrored_by);
        SyncMirror(m);
        const Branch& bm = branches_[m];
        std::vector<char>& fresh_m = sc.fresh_m;
        fresh_m.assign(bm.nodes.size(), 0);
        for (std::size_t k = bm.mirror_base; k < bm.nodes.size(); ++k)
          fresh_m[k] = fresh[k - bm.mirror_base + bm.mirror_from];
        if (later) build_index(m, &fresh_m);
      }
    }
  }
}

}  // namespace locus::detail::trace
