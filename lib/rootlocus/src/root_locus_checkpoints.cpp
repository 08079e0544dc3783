// The tracer's checkpoints: every branch located at a common gain, the count of roots certified
// (Weierstrass/Gershgorin inclusion discs, root_locus_certify.cpp), rollback and repair when two
// branches meet, and the verification of a traced segment against the branches around it. A
// branch that mirrors an earlier one in the real axis takes that one's located point conjugated.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_thread_spare.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

namespace {

std::string BranchList(const std::vector<std::size_t>& idx) {
  std::string out;
  for (std::size_t i : idx) out += (out.empty() ? "" : ", ") + std::to_string(i);
  return out;
}

// y = conj(x): the same real part, the imaginary part negated (a zero of either sign).
bool Conjugates(Complex x, Complex y) {
  return x.real() == y.real() && -x.imag() == y.imag();
}

// Node y is node x mirrored in the real axis: the same gain, flags and law, its point, tangent,
// curvature vector and law centre the conjugates of x's.
bool MirrorNode(const Node& x, const Node& y) {
  if (!(x.t == y.t) || !(x.gain == y.gain) || x.real != y.real || x.special != y.special ||
      x.jump != y.jump || !Conjugates(x.s, y.s) || !Conjugates(x.v, y.v) || !Conjugates(x.a, y.a) ||
      x.law.has_value() != y.law.has_value())
    return false;
  return !x.law || (x.law->pivot == y.law->pivot && x.law->exponent == y.law->exponent &&
                    Conjugates(x.law->centre, y.law->centre));
}

// The nodes of b that Locate(b, t) reads: from the first node Interpolate may take (back over
// special nodes from the first node after t) to that node, [lo, hi]; `after`: the first node
// after t. `guess`: where that node may be (taken if nodes[guess - 1].t <= t < nodes[guess].t,
// the one index the binary search can find in ascending nodes; else searched).
struct Window {
  std::size_t lo = 0, hi = 0, after = 0;
};
Window LocateWindow(const std::vector<Node>& n, double t, std::size_t guess) {
  const bool hit = guess <= n.size() && (guess == 0 || n[guess - 1].t <= t) &&
                   (guess == n.size() || t < n[guess].t);
  const std::size_t after =
      hit ? guess
          : static_cast<std::size_t>(
                std::upper_bound(n.begin(), n.end(), t,
                                 [](double x, const Node& m) { return x < m.t; }) -
                n.begin());
  std::size_t lo = after;
  while (lo > 0 && n[lo - 1].special) --lo;
  lo = lo > 0 ? lo - 1 : 0;
  return {lo, std::min(after, n.size() - 1), after};
}

// Whether Locate(b, t) reads of b exactly the mirror images of what it reads of a: windows
// (LocateWindow) of one length, node for node mirrored. Locate's arithmetic (Interpolate,
// Refine, the corrector, the factored evaluation of the real polynomials D and N, its conjugate
// pairs of roots as one factor) is symmetric under conjugation, each operation of
// round-to-nearest arithmetic on mirrored operands giving the mirrored result (up to the sign of
// a zero imaginary part): b's located point is then the conjugate of a's, and D, K N there the
// conjugates of a's. (Checked bit for bit against Locate on every branch of a corpus of 258
// loci.) The windows are found in each branch (a mirror's nodes before its base are its own).
bool MirrorAt(const Branch& a, const Branch& b, double t) {
  if (a.nodes.empty() || b.nodes.empty()) return false;
  // a's first node after t: none at a sync checkpoint (every branch ends there), else searched;
  // b's where a's is if b's last nodes mirror a's (as a mirror's do).
  const Window wa = LocateWindow(a.nodes, t, a.nodes.size());
  const Window wb = LocateWindow(b.nodes, t, wa.after + b.nodes.size() - a.nodes.size());
  if (wa.hi - wa.lo != wb.hi - wb.lo) return false;
  for (std::size_t k = 0; wa.lo + k <= wa.hi; ++k)
    if (!MirrorNode(a.nodes[wa.lo + k], b.nodes[wb.lo + k])) return false;
  return true;
}

// A vector whose first N elements live in the object (VerifySegment's checkpoints: a segment
// spans a few decades; no allocation unless it spans more than N).
template <class T, std::size_t N>
class SmallVector {
 public:
  std::size_t size() const { return size_; }
  void push_back(T x) {
    if (size_ < N) {
      inline_[size_++] = x;
      return;
    }
    if (heap_.empty()) heap_.assign(inline_, inline_ + N);
    heap_.push_back(x);
    ++size_;
  }
  T& operator[](std::size_t i) { return size_ <= N ? inline_[i] : heap_[i]; }

 private:
  T inline_[N];
  std::vector<T> heap_;
  std::size_t size_ = 0;
};

}  // namespace

template struct ThreadSpare<Tracer::CheckScratch>;

Tracer::CheckScratch& Tracer::Scratch() const {
  if (!check_) check_.reset(ThreadSpare<CheckScratch>::Take());
  return *check_;
}

std::vector<std::pair<std::size_t, Complex>> Tracer::LocateAll(
    double mag, std::vector<PointValue>* values) const {
  std::vector<std::pair<std::size_t, Complex>> out;
  LocateInto(mag, &out, values);
  return out;
}

void Tracer::LocateInto(double mag, std::vector<std::pair<std::size_t, Complex>>* out,
                        std::vector<PointValue>* values) const {
  const double t = std::log(mag);
  const std::size_t nb = branches_.size();
  out->clear();
  out->reserve(nb);
  if (values) {
    values->clear();
    values->reserve(nb);
  }
  CheckScratch& sc = Scratch();
  std::vector<char>& done = sc.done;  // located or mirrored: every branch that reaches t
  std::vector<std::optional<Complex>>& located = sc.located;
  std::vector<PointValue>& found = sc.found;
  done.assign(nb, 0);
  // Entry i of located and found is read only once done[i] is set (and written before that).
  if (located.size() < nb) located.resize(nb);
  if (found.size() < nb) found.resize(nb);
  // A branch that mirrors another (a mirror of mirror tracing, or a conjugate pair of branches
  // traced alike) takes that branch's located point and values conjugated: what its own Locate
  // gives (MirrorAt), for half the work. The primaries of mirror tracing first (a mirror can
  // come before its primary).
  auto take_mirror = [&](std::size_t p, std::size_t i) {
    located[i] = located[p] ? std::optional<Complex>(std::conj(*located[p])) : std::nullopt;
    const PointValue& w = found[p];
    found[i] = {std::conj(w.d), std::conj(w.kn), w.exponent, w.known};
    done[i] = 1;
  };
  std::vector<std::size_t>& pending = sc.pending;  // located branches no later branch has
  pending.clear();                                 // mirrored yet
  pending.reserve(nb);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < nb; ++i) {
      const Branch& b = branches_[i];
      if ((b.mirror >= 0) != (pass == 1)) continue;
      if (b.nodes.empty() || b.Last().t < t) continue;
      if (pass == 1) {
        const auto p = static_cast<std::size_t>(b.mirror);
        if (done[p] && MirrorAt(branches_[p], b, t)) take_mirror(p, i);
      } else {
        for (std::size_t q = 0; q < pending.size(); ++q) {
          const std::size_t p = pending[q];
          if (!MirrorAt(branches_[p], b, t)) continue;
          take_mirror(p, i);
          pending.erase(pending.begin() + static_cast<long>(q));
          break;
        }
      }
      if (done[i]) continue;
      found[i] = PointValue{};  // (what Locate does not set: not known)
      located[i] = Locate(b, t, mag, &found[i]);
      done[i] = 1;
      if (pass == 0 && b.mirrored_by < 0 && b.nodes.size() >= 2 && b.nodes[1].s.imag() != 0.0)
        pending.push_back(i);
    }
  }
  for (std::size_t i = 0; i < nb; ++i) {
    if (!done[i] || !located[i]) continue;
    out->emplace_back(i, *located[i]);
    if (values) values->push_back(found[i]);
  }
}

std::vector<std::size_t> Tracer::Check(double mag, bool resolve, int decade) {
  CheckScratch& sc = Scratch();
  std::vector<PointValue>& values = sc.values;
  // A decade's points are located straight into its marks (replacing the last check's there).
  std::vector<std::pair<std::size_t, Complex>>& located =
      decade != kNoDecade ? marks_[decade] : sc.located_at;
  LocateInto(mag, &located, &values);
  // The located points (of the branches located[k].first).
  std::vector<Complex>& at = sc.at;
  at.resize(located.size());
  for (std::size_t k = 0; k < located.size(); ++k) at[k] = located[k].second;
  ++diag_->checkpoints;
  // The inclusion certificate: each located point in its own disc that provably holds exactly
  // one root of D + K N, so the branches sit on n distinct roots; the radii bound the distance
  // to those roots. Otherwise the distinctness test and the full re-solve below decide.
  if (const std::optional<double> bound = Certify(mag, at, &values)) {
    ++diag_->certified;
    diag_->max_match_distance = std::max(diag_->max_match_distance, *bound);
    return {};
  }
  std::vector<char> dup(at.size(), 0);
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
  for (std::size_t i = 0; i < at.size(); ++i)
    if (dup[i]) out.push_back(located[i].first);
  if (out.empty()) diag_->max_match_distance = std::max(diag_->max_match_distance, match);
  return out;
}

void Tracer::Rollback(Branch& b, double t_keep) {
  if (!diag_->complete) return;
  while (b.nodes.size() > 1 && b.Last().t > t_keep && !b.Last().special) b.nodes.pop_back();
  b.dirty_from = std::min(b.dirty_from, b.nodes.size());
  b.law_failed_at = std::numeric_limits<std::size_t>::max();
  b.h = std::min(b.h, 0.5);
  if (b.end.kind != BranchEnd::Kind::kInfinity) b.active = true;
}

void Tracer::HardRepair(const std::vector<std::size_t>& dups, double t_prev, double mag_cp,
                        double t_to, double mag_to) {
  // Moving a branch to a root of the re-solve can make the branches asymmetric.
  DissolveMirrors();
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
  // The checkpoints: every decade mark in (t_from, t_to), then mag_to.
  SmallVector<double, 32> cps;
  SmallVector<int, 32> decades;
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
  SmallVector<int, 32> rounds;
  for (std::size_t c = 0; c < cps.size(); ++c) rounds.push_back(0);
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
      // A mirror is traced again through its primary (and synced from it).
      std::vector<std::size_t> traced;
      for (std::size_t i : dups)
        if (std::find(traced.begin(), traced.end(), Traced(i)) == traced.end())
          traced.push_back(Traced(i));
      for (std::size_t i : traced) {
        Branch& b = branches_[i];
        b.tighten = rounds[c];
        Rollback(b, t_prev);
        AdvancePair(i, t_to, mag_to);
      }
      if (c > 0) {
        rounds[c - 1] = 0;
        --c;
      }
      continue;
    }
    HardRepair(dups, t_prev, cps[c], t_to, mag_to);
    // The repaired branches moved: their marks are located again.
    if (decades[c] != kNoDecade) LocateInto(cps[c], &marks_[decades[c]], nullptr);
    rounds[c] = 0;
    ++c;
  }
  for (Branch& b : branches_) b.tighten = 0;
  Separate(std::min(t_from, t_separate_from), t_to);
}

}  // namespace locus::detail::trace
