// Mirror tracing. D + K N is a real polynomial, so at every gain its roots are symmetric about
// the real axis, and so are the branches: a branch that leaves a pole (or a real breakaway point)
// below the real axis is the mirror image of one that leaves its conjugate above it. Only the
// upper one is traced; the lower one's nodes are the upper one's conjugated, which are roots of
// D + K N at the same gains to the same residual (D(conj s) + K N(conj s) is the conjugate of
// D(s) + K N(s) for real K), with the same chord and step tests passed (each is a function of
// moduli and of real parts, or of imaginary parts up to sign). The checkpoints still locate and
// certify every branch (the mirror's located point is the conjugate of the primary's only when
// its own Locate gives exactly that, root_locus_checkpoints.cpp). Separate skips a mirror's
// steps while the branches are symmetric: they are the primary's steps mirrored, and every other
// branch is mirrored by a branch too (its mirror, or itself on the real axis), so the distances a
// mirror's step is tested against are those of its primary's step. A repair that moves a branch
// to a root of a re-solve (HardRepair), or a complex branch without a partner, ends mirror
// tracing for the rest of the trace: every branch is then traced on its own.
#include <algorithm>
#include <complex>
#include <limits>
#include <utility>
#include <vector>

#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

void Tracer::SyncMirror(std::size_t m) {
  Branch& y = branches_[m];
  Branch& x = branches_[static_cast<std::size_t>(y.mirror)];
  // The copies still valid: those of the primary's nodes before its dirty_from.
  const std::size_t have = x.nodes.size() > y.mirror_from ? x.nodes.size() - y.mirror_from : 0;
  const std::size_t clean = x.dirty_from > y.mirror_from ? x.dirty_from - y.mirror_from : 0;
  const std::size_t own = y.nodes.size() > y.mirror_base ? y.nodes.size() - y.mirror_base : 0;
  const std::size_t keep = std::min({y.synced, clean, have, own});
  y.nodes.resize(y.mirror_base + keep);
  for (std::size_t k = y.mirror_from + keep; k < x.nodes.size(); ++k)
    y.nodes.push_back(Conjugated(x.nodes[k]));
  y.synced = have;
  x.dirty_from = x.nodes.size();
  y.h = x.h;
  y.active = x.active;
  y.tighten = x.tighten;
  y.stalls = x.stalls;
  y.rejected = x.rejected;
  y.abandoned = x.abandoned;
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  y.law_failed_at = x.law_failed_at == kNone || x.law_failed_at < y.mirror_from
                        ? kNone
                        : x.law_failed_at - y.mirror_from + y.mirror_base;
  y.leave = x.leave;
  if (y.leave) y.leave->centre = std::conj(x.leave->centre);
  y.leave_reach = x.leave_reach;
  y.leave_limit = x.leave_limit;
}

void Tracer::DissolveMirrors() {
  mirrors_off_ = true;
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    if (branches_[i].mirror < 0) continue;
    SyncMirror(i);
    branches_[static_cast<std::size_t>(branches_[i].mirror)].mirrored_by = -1;
    branches_[i].mirror = -1;
  }
}

void Tracer::PairMirrors(const std::vector<std::pair<std::size_t, std::size_t>>& fresh) {
  if (mirrors_off_) return;
  // The first node after the base: the branch's own start there.
  auto first = [&](std::size_t i, std::size_t base) -> const Node* {
    const Branch& b = branches_[i];
    return b.nodes.size() == base + 2 ? &b.nodes[base + 1] : nullptr;
  };
  for (const auto& [y, yb] : fresh) {
    const Node* ny = first(y, yb);
    if (!ny || ny->s.imag() >= 0.0) continue;
    const Complex want = std::conj(ny->s);
    const Complex base = std::conj(branches_[y].nodes[yb].s);
    const double tol = tol::kLocusDistinct * loop_.LocalScale(want);
    std::size_t best = branches_.size(), best_base = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (const auto& [x, xb] : fresh) {
      const Branch& bx = branches_[x];
      const Node* nx = first(x, xb);
      if (x == y || !nx || nx->s.imag() <= 0.0 || bx.mirrored_by >= 0 || bx.mirror >= 0) continue;
      const Complex bs = bx.nodes[xb].s;
      if (!(bs.real() == base.real() && bs.imag() == base.imag())) continue;
      const double d = Modulus(nx->s - want);
      if (d <= tol && d < best_d) {
        best = x;
        best_base = xb;
        best_d = d;
      }
    }
    if (best == branches_.size()) continue;
    Branch& by = branches_[y];
    by.mirror = static_cast<int>(best);
    by.mirror_base = yb;
    by.mirror_from = best_base;
    by.synced = 0;  // a new pair: copied in full
    branches_[best].mirrored_by = static_cast<int>(y);
    SyncMirror(y);
  }
  // A branch off the real axis without a partner: the branches are no longer symmetric.
  for (const auto& [i, base] : fresh) {
    const Node* n = first(i, base);
    const Branch& b = branches_[i];
    if (n && n->s.imag() != 0.0 && b.mirror < 0 && b.mirrored_by < 0) {
      DissolveMirrors();
      return;
    }
  }
}

void Tracer::AdvancePair(std::size_t i, double t_target, double mag_target) {
  Branch& b = branches_[i];
  const int accepted = diag_->steps_accepted, rejected = diag_->steps_rejected;
  Advance(b, t_target, mag_target);
  if (b.mirrored_by < 0) return;
  // The mirror's steps are the primary's, mirrored: counted as its own.
  diag_->steps_accepted += diag_->steps_accepted - accepted;
  diag_->steps_rejected += diag_->steps_rejected - rejected;
  SyncMirror(static_cast<std::size_t>(b.mirrored_by));
}

}  // namespace locus::detail::trace
