// The continuation tracer's private types (root_locus_tracer.cpp steps, root_locus_trace_run.cpp
// orchestrates events, checkpoints and repairs). The method is described in root_locus.hpp.
#pragma once

#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "root_locus_detail.hpp"

namespace locus::detail::trace {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMaxStep = 2.302585092994046;  // one decade of |K|
inline constexpr double kMinStep = 1e-10;
inline constexpr int kNewtonIterations = 16;
inline constexpr int kRepairRounds = 3;
inline constexpr int kMaxExtensions = 8;
inline constexpr int kMaxStalls = 10;
inline constexpr int kLawAttempts = 4;
inline constexpr int kResolveEvery = 3;  // full re-solve at every third decade check (and syncs)
inline constexpr double kStallStep = 1e-3;
/// Check() at a gain that is not a power of ten.
inline constexpr int kNoDecade = std::numeric_limits<int>::min();
inline constexpr std::size_t kMaxNotes = 40;  // distinct notes of one trace kept
inline constexpr double kZoneReach = 0.3;  // law zones: within this fraction of the local distance
/// Nodes reserved per branch at its start: the row-6 and order-10 peer loops' branches have up
/// to about 60, and a vector grown from two is reallocated (its nodes copied) five times on the
/// way there.
inline constexpr std::size_t kNodesReserved = 64;

struct Law {
  Complex centre;
  double pivot = 0.0;
  double exponent = 0.0;
  Complex Predict(Complex s0, double k0, double k1) const {
    // pow(x, 1) = x exactly; a square root as sqrt (both correctly rounded).
    const double x = (k1 - pivot) / (k0 - pivot);
    const double f = exponent == 1.0 ? x : (exponent == 0.5 ? std::sqrt(x) : std::pow(x, exponent));
    return centre + (s0 - centre) * f;
  }
};

struct Node {
  double t = 0.0;
  double gain = 0.0;
  Complex s;
  Complex v;
  Complex a;
  double residual = 0.0;
  // |Im(conj(v) a)| / |v|^3, formed once by MakeNode (Curvature reads it; 0 where v = 0).
  double curvature = 0.0;
  bool real = false;
  bool special = false;  // exact special point (start pole, breakaway point): no tangent
  bool jump = false;     // placed by a repair that moved the branch
  // Residual above the tolerance, s a root to within its own rounding (the corrector's second
  // acceptance rule): RootLocusDiagnostics::rounding_limited.
  bool rounding = false;
  std::optional<Law> law;
};

struct Branch {
  std::vector<Node> nodes;
  double h = 1.0;
  bool active = true;
  int tighten = 0;
  int stalls = 0;
  bool rejected = false;   // the last Taylor step was rejected (the next one does not grow)
  bool abandoned = false;  // given up after kMaxStalls stalls: ends kStopped
  std::size_t law_failed_at = std::numeric_limits<std::size_t>::max();
  int pole = -1;  // start pole (index into fden.factors); -1: came back from infinity
  // The local law the branch leaves its start pole or last breakaway point with, valid while
  // |s - centre| <= leave_reach and |K| < leave_limit (0: no limit).
  std::optional<Law> leave;
  double leave_reach = 0.0;
  double leave_limit = 0.0;
  BranchEnd end;
  // Mirror tracing (root_locus_mirror.cpp): a branch with mirror >= 0 is not traced; its nodes
  // from mirror_base on are the conjugates of branch `mirror`'s from mirror_from on (the node at
  // each base is the special node both start from, a conjugate pole pair or one real breakaway
  // point), copied by SyncMirror. mirrored_by: the branch that mirrors this one (-1: none).
  int mirror = -1;
  int mirrored_by = -1;
  std::size_t mirror_base = 0;
  std::size_t mirror_from = 0;
  // SyncMirror copies only what changed: a primary's nodes before dirty_from are as its mirror
  // last copied them (Rollback's truncation and Separate's insertion lower it, appends leave
  // it); a mirror's `synced` nodes from mirror_base on were copied at its last SyncMirror.
  std::size_t dirty_from = 0;
  std::size_t synced = 0;
  const Node& Last() const { return nodes.back(); }
};

struct EventPoint {
  Complex s;
  int mu = 2;
  Complex c;           // expansion coefficient: (s - s_b)^mu = -(K - K_b) c
  double reach = 0.0;  // zone radius for the approach law
};

struct Event {
  bool escape = false;
  double gain = 0.0;   // signed K_b or K*
  double delta = 0.0;  // half-width of the crossing window in |K|
  std::vector<EventPoint> points;
  double PreMag() const { return std::abs(gain) - delta; }
  double PostMag() const { return std::abs(gain) + delta; }
};

struct Sync {
  double mag = 0.0;
  int event = -1;
  bool gmax = false;
};

/// n mirrored in the real axis: its point, tangent, curvature vector and law centre conjugated.
inline Node Conjugated(const Node& n) {
  Node m = n;
  m.s = std::conj(n.s);
  m.v = std::conj(n.v);
  m.a = std::conj(n.a);
  if (n.law) m.law->centre = std::conj(n.law->centre);
  return m;
}

/// The curvature |Im(conj(v) a)| / |v|^3 of the branch at n (0 at a special node or where v = 0).
inline double CurvatureOf(Complex v, Complex a) {
  const double m = Modulus(v);
  if (m == 0.0) return 0.0;
  return std::abs((std::conj(v) * a).imag()) / (m * m * m);
}
inline double Curvature(const Node& n) {
  return n.special ? 0.0 : n.curvature;
}

// The mu roots of w^(1/mu), exactly real where they are real and w is real.
inline std::vector<Complex> MuthRoots(Complex w, int mu, bool real_input) {
  std::vector<Complex> out;
  const double mag = std::pow(std::abs(w), 1.0 / mu);
  const double base = real_input ? (w.real() >= 0.0 ? 0.0 : kPi) : std::arg(w);
  for (int j = 0; j < mu; ++j) {
    if (real_input) {
      const bool positive = w.real() >= 0.0;
      if (positive && j == 0) {
        out.emplace_back(mag, 0.0);
        continue;
      }
      if ((positive && 2 * j == mu) || (!positive && 2 * j + 1 == mu)) {
        out.emplace_back(-mag, 0.0);
        continue;
      }
    }
    out.push_back(std::polar(mag, (base + 2.0 * kPi * j) / mu));
  }
  return out;
}

/// The deleter of a tracer's working storage: it keeps the last T freed on a thread for the next
/// Take() there (the storage keeps its capacity from one tracer to the next; nothing in it carries
/// over, each call forms what it reads), and deletes the others. Defined in
/// root_locus_thread_spare.hpp and instantiated where T is complete.
template <class T>
struct ThreadSpare {
  void operator()(T* p) const;
  /// The thread's spare, or a new T.
  static T* Take();
};

class Tracer {
 public:
  Tracer(const LoopData& loop, const LocusAsymptotes& asymptotes, const TraceSettings& settings,
         RootLocusDiagnostics* diag)
      : loop_(loop), asym_(asymptotes), set_(settings), diag_(diag) {}

  TraceOutput Run(const std::vector<BreakawayPoint>& breakaways);

 private:
  double Gain(double mag) const { return loop_.sign * mag; }
  /// Notes of the trace, each text once (repeats are counted and FinishNotes appends the count).
  void Note(std::string s) {
    if (++note_count_[s] == 1) diag_->notes.push_back(std::move(s));
  }
  void FinishNotes(std::size_t first);
  /// Adds `units` to the work count; true once the work bound is reached (noted once). Inline:
  /// called on every step; the bound's note is out of line (WorkBoundReached).
  bool Spend(long units, double gain) {
    diag_->work += units;
    if (diag_->complete && diag_->work > set_.max_work) [[unlikely]]
      WorkBoundReached(gain);
    return !diag_->complete;
  }
  void WorkBoundReached(double gain);

  std::optional<Node> Correct(Complex guess, double t, double gain, bool real,
                              double max_move) const;
  std::optional<Node> CorrectWith(bool halley, Complex guess, double t, double gain, bool real,
                                  double max_move) const;
  Node MakeNode(Complex s, double t, double gain, bool real, const CharValue& cv) const;
  /// MakeNode with cv.Residual() already formed (the corrector's acceptance test forms it).
  Node MakeNode(Complex s, double t, double gain, bool real, const CharValue& cv,
                double residual) const;
  bool Accept(const Node& n0, const Node& n1, Complex guess, double h, bool law, int tighten,
              double* factor) const;
  /// Whether Accept must reject a law leap from n0 predicted at `guess` whatever the corrector
  /// gives (its chord test fails for every point that passes the predictor-corrector test, from
  /// n0's curvature alone): the corrector is then not run. *factor: the step factor Accept's
  /// chord test would at most allow.
  bool LeapRejected(const Node& n0, Complex guess, int tighten, double* factor) const;
  void Advance(Branch& b, double t_target, double mag_target);
  void Stall(Branch& b, double t_target, double mag_target);
  std::optional<Law> ZoneLaw(const Branch& b, double mag_target, double* leap_mag) const;
  std::optional<double> OnAsymptote(Complex s, double mag) const;
  /// Where branch b is at t: a node's point (exact) or the Hermite/law interpolant between the
  /// two nodes around t (not corrected).
  struct Interpolant {
    Complex s;
    bool exact = false;
    const Node* n0 = nullptr;
    const Node* n1 = nullptr;
    // Along a law step: the law's factor u = ((K - Kp) / (K0 - Kp))^e at t that s was predicted
    // with (Refine takes it from here); NaN where not formed.
    double law_u = std::numeric_limits<double>::quiet_NaN();
  };
  std::optional<Interpolant> Interpolate(const Branch& b, double t, double mag) const;
  /// Interpolate with the index of b's first node after t given (`after`: nodes[after - 1].t
  /// <= t < nodes[after].t).
  std::optional<Interpolant> InterpolateFrom(const Branch& b, std::size_t after, double t,
                                             double mag) const;
  /// Whether Separate may skip branch b at t (first node after t: `after`) for a point s and
  /// split distance d: its interpolant, less Separate's margin, and the branch between the two
  /// nodes around t are both provably farther than d from s (false: not decided).
  bool FarBetween(const Branch& b, std::size_t after, Complex s, double d) const;
  /// The corrected point of branch b at t (the interpolant polished by Newton at that gain).
  /// D and K N at a located point, over a common power of two 2^exponent, when the corrector
  /// evaluated them there (known), for Certify.
  struct PointValue {
    Complex d;
    Complex kn;
    int exponent = 0;
    bool known = false;
  };
  std::optional<Complex> Locate(const Branch& b, double t, double mag,
                                PointValue* value = nullptr) const;
  /// A start for polishing the interpolant ip at t closer to the branch than ip.s: the quintic
  /// Hermite interpolant of the nodes' s, v and a, along a law step in the law's own variable
  /// (root_locus_interpolant.cpp); ip.s where that is not formed or strays from it.
  Complex Refine(const Interpolant& ip, double t, double mag) const;
  /// All roots of D + K N at |K| = mag (multiple: a multiple root is expected there).
  std::vector<Complex> Resolve(double mag, bool multiple = false);

  void ComputeConvergenceBounds();
  void BuildEvents(const std::vector<BreakawayPoint>& breakaways, double gain_min);
  /// The roots of c = D + K_b N at the common gain of breakaways[first, last), those points
  /// once each and the other roots (c with their multiple roots divided out, rooted); nullopt
  /// when the division is not clean (then the caller re-solves c).
  std::optional<std::vector<Complex>> OtherRoots(const Polynomial& c,
                                                 const std::vector<BreakawayPoint>& breakaways,
                                                 std::size_t first, std::size_t last);
  void Start(double first_sync_mag);
  /// The inclusion certificate of a checkpoint: the largest disc radius relative to the local
  /// scale when the n located points `at` lie in pairwise disjoint inclusion discs of D + K N.
  std::optional<double> Certify(double mag, const std::vector<Complex>& at,
                                const std::vector<PointValue>* values = nullptr) const;
  /// Locates every branch at |K| = mag and checks them distinct; returns the branches found on
  /// another's root. decade != kNoDecade: mag = 10^decade, the located points are kept as
  /// that gain's marks (TraceOutput::gain_marks).
  std::vector<std::size_t> Check(double mag, bool resolve, int decade);
  /// Every branch that reaches |K| = mag, located there: (branch index, point).
  std::vector<std::pair<std::size_t, Complex>> LocateAll(
      double mag, std::vector<PointValue>* values = nullptr) const;
  /// LocateAll into *out (cleared first; its storage kept).
  void LocateInto(double mag, std::vector<std::pair<std::size_t, Complex>>* out,
                  std::vector<PointValue>* values) const;
  /// The output points of branch b: every node, or (keep_all_points false) without the interior
  /// nodes of straight real-axis stretches.
  std::vector<LocusPoint> OutputPoints(const Branch& b);
  /// Points, gain marks and ends of every branch (root_locus_trace_output.cpp).
  TraceOutput Output(double gmax);
  /// Mirror tracing (root_locus_mirror.cpp). Pairs the branches of `fresh` ((branch, base):
  /// the branch's last two nodes are a special node at index base and the first node after it)
  /// that leave conjugate special nodes on conjugate roots: the one below the real axis becomes
  /// the mirror of the one above. A non-real branch left without a partner ends mirror tracing
  /// for the rest of the trace (DissolveMirrors).
  void PairMirrors(const std::vector<std::pair<std::size_t, std::size_t>>& fresh);
  /// Copies branch m's mirrored part and state from its primary (conjugated).
  void SyncMirror(std::size_t m);
  /// Every mirror becomes a branch traced on its own, and no more pairs are made.
  void DissolveMirrors();
  /// Advance for branch i and its mirror (if any, synced after; its steps counted as its own).
  void AdvancePair(std::size_t i, double t_target, double mag_target);
  /// The branch traced in place of branch i: its primary if i is a mirror, else i.
  std::size_t Traced(std::size_t i) const {
    const int m = branches_[i].mirror;
    return m >= 0 ? static_cast<std::size_t>(m) : i;
  }
  void VerifySegment(double t_from, double mag_to, double t_separate_from);
  void Separate(double t_from, double t_to);
  /// Separate's storage, kept from one call to the next (root_locus_separate.cpp).
  struct SeparateScratch;
  void HardRepair(const std::vector<std::size_t>& dups, double t_prev, double mag_cp, double t_to,
                  double mag_to);
  void Rollback(Branch& b, double t_keep);
  void ProcessEvent(const Event& e);
  /// The branches leaving the breakaway point p of event e (corrected) and their assignment
  /// col[i] to the arriving branches in[i] (ProcessEvent).
  void OutsAndAssignment(const Event& e, const EventPoint& p, const std::vector<std::size_t>& in,
                         std::vector<Node>* outs, std::vector<int>* col);
  BranchEnd Classify(const Branch& b) const;

  const LoopData& loop_;
  const LocusAsymptotes& asym_;
  const TraceSettings& set_;
  RootLocusDiagnostics* diag_;
  std::vector<Branch> branches_;
  std::vector<Event> events_;
  double conv_lo_ = std::numeric_limits<double>::infinity();
  double conv_hi_ = 0.0;
  double escape_radius_ = 0.0;
  double escape_gain_ = 0.0;  // signed K* (0: none)
  const Event* pending_ = nullptr;
  int decade_checks_ = 0;
  bool mirrors_off_ = false;  // set by DissolveMirrors: every branch traced on its own
  // Located points at |K| = 10^decade, by decade: (branch, s), the last check's.
  std::map<int, std::vector<std::pair<std::size_t, Complex>>> marks_;
  std::map<std::string, int> note_count_;
  mutable std::vector<Complex> asym_unit_;  // unit directions of the asymptotes (OnAsymptote)
  mutable PointValue corrected_;  // the last successful corrector's D and K N at its point
  // LocateAll's, Check's and Certify's working arrays, kept from call to call (no allocation
  // per checkpoint; none is re-entered) and from one tracer of a thread to the next
  // (root_locus_checkpoints.cpp).
  struct CheckScratch {
    std::vector<char> done;
    std::vector<std::optional<Complex>> located;
    std::vector<PointValue> found, values;
    std::vector<std::size_t> pending;
    std::vector<Complex> at;
    std::vector<std::pair<std::size_t, Complex>> located_at;  // Check's points off a decade
    std::vector<double> certify;                              // Certify's working array
  };
  mutable std::unique_ptr<CheckScratch, ThreadSpare<CheckScratch>> check_;
  CheckScratch& Scratch() const;  // check_, made (or taken from the thread's spare) at first use
  std::vector<const Node*> output_in_;  // OutputPoints' kept nodes, from branch to branch
  std::unique_ptr<SeparateScratch, ThreadSpare<SeparateScratch>> separate_;  // made at first use
};

// Instantiated in root_locus_checkpoints.cpp and root_locus_separate.cpp, where each T is
// complete (an implicit instantiation where SeparateScratch is not would delete an incomplete
// type).
extern template struct ThreadSpare<Tracer::CheckScratch>;
extern template struct ThreadSpare<Tracer::SeparateScratch>;

}  // namespace locus::detail::trace
