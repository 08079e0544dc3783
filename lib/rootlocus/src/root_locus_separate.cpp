// The tracer's separation test (the method is described in root_locus.hpp): consecutive points
// of a branch closer to each other than to any other branch, steps split where they are not.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "locus/core/format.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

bool Tracer::FarBetween(const Branch& b, std::size_t after, Complex s, double d) const {
  // The nodes n0, n1 around t that Interpolate would take (a law or exact node: not decided
  // here). The cubic Hermite interpolant is the chord point plus tau (1 - tau)^2 h v0 - tau^2
  // (1 - tau) h v1, within (4/27) |h| (|v0| + |v1|) of the segment; Separate's margin
  // 4 chord LocalScale at the interpolant is at most 4 chord (max LocalScale of n0, n1 + that
  // bound). A box padded by both and farther than d from s: the interpolant minus its margin is
  // farther than d, and so is the branch between n0 and n1 (Separate's local box).
  const auto& nodes = b.nodes;
  std::size_t i = after;
  while (i > 0 && nodes[i - 1].special) --i;
  if (i == 0 || i >= nodes.size()) return false;
  const Node& n0 = nodes[i - 1];
  const Node& n1 = nodes[i];
  if (n1.special || n1.jump || n1.law) return false;
  // Moduli bounded above by |re| + |im| (no square roots in this test).
  auto l1 = [](Complex z) { return std::abs(z.real()) + std::abs(z.imag()); };
  const double h = std::abs(n1.t - n0.t);
  const double bulge = (4.0 / 27.0) * h * (l1(n0.v) + l1(n1.v));
  const double local = std::max({l1(n0.s), l1(n1.s), loop_.scale_floor});
  const double pad = (bulge + 4.0 * set_.chord * (local + bulge)) * (1.0 + 1e-12);
  const double xlo = std::min(n0.s.real(), n1.s.real()) - pad;
  const double xhi = std::max(n0.s.real(), n1.s.real()) + pad;
  const double ylo = std::min(n0.s.imag(), n1.s.imag()) - pad;
  const double yhi = std::max(n0.s.imag(), n1.s.imag()) + pad;
  const double dx = std::max(std::max(xlo - s.real(), s.real() - xhi), 0.0);
  const double dy = std::max(std::max(ylo - s.imag(), s.imag() - yhi), 0.0);
  return dx * dx + dy * dy > d * d * (1.0 + 1e-12);
}

void Tracer::Separate(double t_from, double t_to) {
  // Consecutive points of a branch must be closer to each other than to any other branch at the
  // first point's gain: a step longer than kSeparation times that distance is split in two.
  constexpr double kSeparation = 0.8;
  constexpr int kMaxSplits = 40;
  constexpr double kNearSlack = 0.1;
  struct Box {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    // Whether s is farther than d from the box (squared distances: no hypot in this loop).
    bool Farther(Complex s, double d) const {
      const double dx = std::max({x0 - s.real(), 0.0, s.real() - x1});
      const double dy = std::max({y0 - s.imag(), 0.0, s.imag() - y1});
      return dx * dx + dy * dy > d * d;
    }
    // Whether every point of `box` is farther than d from this box (the same test as Farther's,
    // from the nearest corners: as large or smaller at every point).
    bool Farther(const Box& box, double d) const {
      const double dx = std::max({x0 - box.x1, 0.0, box.x0 - x1});
      const double dy = std::max({y0 - box.y1, 0.0, box.y0 - y1});
      return dx * dx + dy * dy > d * d;
    }
    bool Contains(Complex s) const {
      return s.real() >= x0 && s.real() <= x1 && s.imag() >= y0 && s.imag() <= y1;
    }
  };
  auto first_index = [&](const Branch& b) {
    std::size_t k = 0;
    while (k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_from) ++k;
    return k;
  };
  std::vector<Box> boxes(branches_.size());
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    const Branch& b = branches_[i];
    double pad = 0.0;
    for (std::size_t k = first_index(b); k < b.nodes.size() && b.nodes[k].t <= t_to; ++k) {
      const Complex s = b.nodes[k].s;
      boxes[i].x0 = std::min(boxes[i].x0, s.real());
      boxes[i].x1 = std::max(boxes[i].x1, s.real());
      boxes[i].y0 = std::min(boxes[i].y0, s.imag());
      boxes[i].y1 = std::max(boxes[i].y1, s.imag());
      pad = std::max(pad, 4.0 * set_.chord * loop_.LocalScale(s));
    }
    boxes[i].x0 -= pad;
    boxes[i].x1 += pad;
    boxes[i].y0 -= pad;
    boxes[i].y1 += pad;
  }
  auto covers = [&](const Branch& b, double t) {
    if (b.nodes.empty() || b.Last().t < t) return false;
    for (const Node& n : b.nodes)
      if (!n.special && n.t <= t) return true;
    return false;
  };
  std::vector<char> have_ip(branches_.size()), have_at(branches_.size());
  std::vector<std::optional<Interpolant>> ips(branches_.size());
  std::vector<std::optional<Complex>> ats(branches_.size());
  std::vector<std::pair<double, std::size_t>> near;  // (lower bound of the distance, branch)
  near.reserve(branches_.size());
  // Per other branch, the index of its first node after n0's t: n0's t does not decrease along
  // branch i (a split inserts a node after n0), so each cursor only moves forward.
  std::vector<std::size_t> after(branches_.size());
  // The other branches that can matter for branch i: a branch whose box is farther than i's
  // longest step / kSeparation from i's box is farther than that from every n0 in i's box, and
  // the loop below skips it at once (unless it had not started at i's first gain: it is then
  // on its start expansion there). Steps whose n0 is outside that box (a split's new node) or
  // longer go through every branch.
  std::vector<std::size_t> every(branches_.size()), nearby;
  for (std::size_t j = 0; j < every.size(); ++j) every[j] = j;
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    Branch& b = branches_[i];
    int splits = 0;
    std::fill(after.begin(), after.end(), 0);
    const std::size_t first = first_index(b);
    double ell_max = 0.0;
    for (std::size_t k = first; k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_to; ++k)
      ell_max = std::max(ell_max, Modulus(b.nodes[k + 1].s - b.nodes[k].s));
    nearby.clear();
    for (std::size_t j = 0; j < branches_.size(); ++j) {
      const Branch& other = branches_[j];
      if (j == i || other.nodes.size() < 2) continue;
      const bool unstarted =
          other.nodes[0].special && other.pole >= 0 && other.nodes[1].t > b.nodes[first].t;
      if (unstarted || !boxes[j].Farther(boxes[i], ell_max / kSeparation)) nearby.push_back(j);
    }
    // The other branches at n0's gain, interpolated and located, kept while n0 stays the same
    // node (a split shortens the step but moves neither n0 nor the other branches): the same
    // values a repeated Interpolate or Locate would give.
    std::size_t cached_k = std::numeric_limits<std::size_t>::max();
    for (std::size_t k = first_index(b); k + 1 < b.nodes.size() && b.nodes[k + 1].t <= t_to;) {
      if (Spend(1, b.nodes[k].gain)) return;
      if (k != cached_k) {
        std::fill(have_ip.begin(), have_ip.end(), 0);
        std::fill(have_at.begin(), have_at.end(), 0);
        cached_k = k;
      }
      const Node n0 = b.nodes[k], n1 = b.nodes[k + 1];
      const double ell = Modulus(n1.s - n0.s);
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
      const bool within = ell <= ell_max && boxes[i].Contains(n0.s);
      for (const std::size_t j : within ? nearby : every) {
        const Branch& other = branches_[j];
        if (j == i || other.nodes.size() < 2) continue;
        if (other.nodes[0].special && other.nodes[1].t > n0.t && other.pole >= 0) {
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
        if (boxes[j].Farther(n0.s, ell / kSeparation) || !covers(other, n0.t)) continue;
        std::size_t& next = after[j];
        while (next < other.nodes.size() && other.nodes[next].t <= n0.t) ++next;
        if (!have_ip[j] && FarBetween(other, next, n0.s, ell / kSeparation)) continue;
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
      std::sort(near.begin(), near.end());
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
      // step's 50 exp and pow calls each).
      double lo = n0.t, hi = n1.t;
      for (int it = 0; it < 24; ++it) {
        const double t = 0.5 * (lo + hi);
        (Modulus(predict(t) - n0.s) < want ? lo : hi) = t;
      }
      const double t_mid = lo > n0.t ? lo : 0.5 * (n0.t + n1.t);
      const double mag_mid = std::exp(t_mid);
      const Complex guess = predict(t_mid);
      std::optional<Node> mid = Correct(guess, t_mid, Gain(mag_mid), n0.real && n1.real, ell);
      if (!mid) {
        splits = kMaxSplits;
        continue;
      }
      mid->law = n1.law;
      b.nodes.insert(b.nodes.begin() + static_cast<long>(k) + 1, *mid);
      ++splits;
    }
  }
}

}  // namespace locus::detail::trace
