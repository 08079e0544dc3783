// Output of the tracer: the points of each branch (with the collinear real-axis points left
// out), the gain marks at |K| = 10^n, the end of each branch, and the notes.
#include <algorithm>
#include <cmath>
#include <string>

#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

BranchEnd Tracer::Classify(const Branch& b) const {
  if (b.end.kind == BranchEnd::Kind::kInfinity) return b.end;
  BranchEnd end;
  const Node& n = b.Last();
  for (const Factor& z : loop_.fnum.factors) {
    if (std::abs(n.s - z.root) <= set_.end * loop_.scale) {
      end.kind = BranchEnd::Kind::kZero;
      end.target = z.root;
      return end;
    }
  }
  if (const std::optional<double> angle = OnAsymptote(n.s, std::abs(n.gain))) {
    end.kind = BranchEnd::Kind::kAsymptote;
    end.angle_deg = *angle;
  }
  return end;
}

void Tracer::FinishNotes(std::size_t first) {
  std::vector<std::string>& notes = diag_->notes;
  for (std::size_t i = first; i < notes.size(); ++i) {
    const auto it = note_count_.find(notes[i]);
    if (it != note_count_.end() && it->second > 1)
      notes[i] += " (" + std::to_string(it->second) + " times)";
  }
  if (notes.size() > first + kMaxNotes) {
    const std::size_t more = notes.size() - first - kMaxNotes;
    notes.resize(first + kMaxNotes);
    notes.push_back(std::to_string(more) + " further notes of the trace are not shown");
  }
}

std::vector<LocusPoint> Tracer::OutputPoints(const Branch& b) {
  // Kept nodes: in the gain range (the start pole at K = 0 when gain_min is 0). Between two
  // kept real nodes of one real-axis stretch the branch is the segment itself (s(K) is real
  // and monotone there: dK/ds = 0 only at a breakaway point, which is a special node), so
  // an interior real node is dropped unless it is special or a repair placed it.
  std::vector<const Node*>& in = output_in_;  // kept from branch to branch
  in.clear();
  for (const Node& n : b.nodes) {
    if (n.special && !std::isfinite(n.t)) {
      if (set_.gain_min <= 0.0) in.push_back(&n);
      continue;
    }
    if (std::abs(n.gain) < set_.gain_min * (1.0 - 1e-12)) continue;
    in.push_back(&n);
    if (n.special) continue;
    if (n.rounding) {
      ++diag_->rounding_limited;  // its residual says nothing (see rounding_limited)
    } else {
      diag_->max_residual = std::max(diag_->max_residual, n.residual);
    }
  }
  std::vector<LocusPoint> pts;
  pts.reserve(in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    const Node& n = *in[k];
    // A branch within rounding of its start pole for decades of gain (its move below the double
    // spacing of s) gives equal points: the interior ones say nothing (keep_all_points keeps
    // them).
    if (!set_.keep_all_points && k > 0 && k + 1 < in.size() && !n.special && !n.jump &&
        n.s == pts.back().s && n.s == in[k + 1]->s) {
      ++diag_->collinear_dropped;
      continue;
    }
    if (!set_.keep_all_points && k > 0 && k + 1 < in.size() && !n.special && !n.jump &&
        n.s.imag() == 0.0 && in[k + 1]->s.imag() == 0.0 && pts.back().s.imag() == 0.0) {
      const double lo = std::min(pts.back().s.real(), in[k + 1]->s.real());
      const double hi = std::max(pts.back().s.real(), in[k + 1]->s.real());
      if (n.s.real() > lo && n.s.real() < hi) {
        ++diag_->collinear_dropped;
        continue;
      }
    }
    pts.push_back({std::isfinite(n.t) ? n.gain : 0.0, n.s});
  }
  return pts;
}

TraceOutput Tracer::Output(double gmax) {
  TraceOutput out;
  out.gain_max = gmax;
  // The marks by branch, in ascending |K| (marks_ is ordered by decade).
  out.gain_marks.resize(branches_.size());
  for (auto& marks : out.gain_marks) marks.reserve(marks_.size());  // at most one per decade
  for (const auto& [decade, located] : marks_) {
    const double mag = std::pow(10.0, decade);
    if (mag < set_.gain_min * (1.0 - 1e-12) || mag > gmax * (1.0 + 1e-12)) continue;
    for (const auto& [j, s] : located) out.gain_marks[j].push_back({Gain(mag), s});
  }
  int abandoned = 0;
  out.branches.reserve(branches_.size());
  out.ends.reserve(branches_.size());
  for (const Branch& b : branches_) {
    std::vector<LocusPoint> pts = OutputPoints(b);
    diag_->points += static_cast<int>(pts.size());
    out.branches.push_back(std::move(pts));
    BranchEnd end = Classify(b);
    if ((!diag_->complete || b.abandoned) && end.kind == BranchEnd::Kind::kOpen)
      end.kind = BranchEnd::Kind::kStopped;
    if (b.abandoned && end.kind == BranchEnd::Kind::kStopped) ++abandoned;
    out.ends.push_back(end);
  }
  if (abandoned > 0 && diag_->complete) {
    diag_->complete = false;
    diag_->why_incomplete = "the tracer gave up on " + std::to_string(abandoned) +
                            " branch(es) after " + std::to_string(kMaxStalls) +
                            " stalls each (the notes say where)";
  }
  return out;
}

}  // namespace locus::detail::trace
