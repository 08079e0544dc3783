// The nodes of the certified crossing search (detail of crossing_search.cpp): the frequencies
// with the per-root term values, signed, that the interval bounds are made of, the bounds
// themselves (crossing_search.hpp gives the method), and the vectorised loops over the terms.
#pragma once

#include <cmath>
#include <memory>
#include <new>
#include <numbers>
#include <type_traits>
#include <utility>
#include <vector>

#include "locus/frequency/frequency.hpp"
#include "loop_factors.hpp"

namespace locus::detail::crossing {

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
// da, db; see NodeStore::Add) with the terms for which skip(i) is true left out (near a j omega
// axis root), added to *e.
template <class Skip>
void SumTerms(int n, const double* va, const double* vb, const double* da, const double* db,
              Skip skip, Envelope* e) {
  double up = 0.0;
  double down = 0.0;
  double dmin = 0.0;
  double dmax = 0.0;
  // Tests that include this header are built without -fopenmp-simd (an unknown pragma there).
#if !defined(LOCUS_NO_OMP_SIMD_PRAGMAS)
#pragma omp simd reduction(+ : up, down, dmin, dmax)
#endif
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

// An allocator whose value-less construct() default-initializes: resize() of a vector of doubles
// leaves the new elements unset instead of zeroing them (NodeStore writes every element of a row
// before reading it: the zeroing was a memset per node).
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  explicit DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
using UninitDoubles = std::vector<double, DefaultInitAllocator<double>>;

// A node's frequency, ln of it, side (NodeStore::Add) and values of ln|L| and arg L.
struct NodeRecord {
  double w;
  double t;
  double logmag;
  double phase;
  int side;
};

// The buffers of one crossing search: a NodeStore's and the search's own (crossing_search.cpp).
// Their contents do not outlive the search; their capacity is reused by the next search on the
// same thread (SearchStorageLease), which then allocates nothing once they have grown.
struct SearchStorage {
  UninitDoubles soa;      // NodeStore's term columns
  UninitDoubles data;     // NodeStore's rows
  UninitDoubles scratch;  // NodeStore's TermSums / TermPhaseBracket rows
  std::vector<NodeRecord> node;
  std::vector<double> grid;
  std::vector<double> breakpoints;
  struct Interval {  // an interval between two nodes (ids)
    int a;
    int b;
  };
  std::vector<Interval> stack;  // the search's intervals to examine
  std::vector<int> chain;       // the search's chain of nodes for one segment
  bool busy = false;            // leased (SearchStorageLease)
};

// The calling thread's SearchStorage for the duration of one search, or, when that one is in use
// (a search within a search), a fresh one of its own. The thread's buffers are released at the
// end when they hold more than kKeepDoubles values in all: a thread keeps a few megabytes at most.
class SearchStorageLease {
 public:
  SearchStorageLease();
  ~SearchStorageLease();
  SearchStorageLease(const SearchStorageLease&) = delete;
  SearchStorageLease& operator=(const SearchStorageLease&) = delete;
  SearchStorage& Get() { return *storage_; }

 private:
  static constexpr std::size_t kKeepDoubles = std::size_t{1} << 18;  // 2 MB of rows
  SearchStorage own_;
  SearchStorage* storage_;
};

// Frequencies with the per-term values the bounds are made of.
class NodeStore {
 public:
  // The arrays' lengths are multiples of this (AVX2's four doubles).
  static constexpr int kLanes = 4;

  // In buffers of its own, or in storage's (cleared first; they must outlive the store).
  // (The loop g with its factors f = Factorize(g), or a FrequencyEvaluator's.)
  explicit NodeStore(const FrequencyEvaluator& ev)
      : NodeStore(ev.Loop(), FactorsAccess::Of(ev), nullptr) {}
  NodeStore(const TransferFunction& g, const LoopFactors& f, SearchStorage* storage);
  NodeStore(const NodeStore&) = delete;
  NodeStore& operator=(const NodeStore&) = delete;

  void Reserve(std::size_t nodes) {
    node_.reserve(nodes);
    data_.reserve(nodes * 4 * static_cast<std::size_t>(np_));
  }

  int Add(double w, int side);

  // EvaluateTerms and the signing of Add in two vectorisable passes over the term arrays, for
  // loops without j omega axis terms: the same values (the sums in another order). False, with
  // the rows to be redone, when a term needs EvaluateTerms' special cases (|jw - r|^2 below the
  // smallest normal double, a non-finite logarithm).
  bool RegularTerms(double w, double* lm, double* ph, double* dlm, double* dph, double* sum_lm,
                    double* sum_ph) const;

  // The per-term sums of d ln|L| / dw (slopes[0]) and d arg L / dw (slopes[1]) at w from the term
  // arrays, as EvaluateAt's loop gives them (in another order), and, unless curvatures is null,
  // TermCurvatures' sums in the same pass; false without the arrays.
  bool TermSlopes(double w, double* slopes, double* curvatures = nullptr) const;

  // The per-term sums of d^2 ln|L| / dw^2 (curvatures[0]) and d^2 arg L / dw^2 (curvatures[1]) at
  // w from the term arrays (the terms' parts only: not the origin's); false without the arrays.
  bool TermCurvatures(double w, double* curvatures) const;

  // RegularTerms at w without storing a node (nor its logarithms): the per-term sums of arg L
  // (sums[0], the rational part without the gain's sign, the origin and the delay), d ln|L| / dw
  // (sums[1]) and d arg L / dw (sums[2]), as EvaluateAt's loop over TermPhase, TermDLogMag and
  // TermDPhase gives them (within a few ulp per term: the vectorised arctangent). False where
  // RegularTerms is.
  bool TermSums(double w, double* sums) const;

  // A bracket [*lo, *hi] of the per-term sum of arg L (the rational part without the gain's
  // sign and the origin's quarter turns, as TermSums' sums[0]) at w in [W(a), W(b)], narrower
  // than pi, from the rows of a and b and a few terms evaluated at w; false when none is found
  // that way (then TermSums). See the definition for the argument.
  bool TermPhaseBracket(int a, int b, double w, double* lo, double* hi) const;

  double W(int i) const { return node_[static_cast<std::size_t>(i)].w; }
  double T(int i) const { return node_[static_cast<std::size_t>(i)].t; }  ///< ln W(i)
  int Side(int i) const { return node_[static_cast<std::size_t>(i)].side; }
  double LogMag(int i) const { return node_[static_cast<std::size_t>(i)].logmag; }
  double Phase(int i) const { return node_[static_cast<std::size_t>(i)].phase; }
  double Value(Kind k, int i) const { return k == Kind::kGain ? LogMag(i) : Phase(i); }
  int Count() const { return static_cast<int>(node_.size()); }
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
    AddOriginAndDelay(kind, a, b, &e);
    return e;
  }
  Envelope Bounds(Kind kind, int a, int b) const {
    if (kind == Kind::kPhase && phase_decreasing_) return DecreasingPhaseBounds(a, b);
    Envelope e = TermBounds(kind, a, b);
    AddOriginAndDelay(kind, a, b, &e);
    return e;
  }
  // The per-root terms' part of Bounds (for the phase: the rational part's, without the delay).
  // The phase's is kept for the next call with the same nodes (Bounds(kPhase) over an interval,
  // then a crossing's refinement there asks for it again).
  Envelope TermBounds(Kind kind, int a, int b) const;
  // The origin's (gain) or the delay's (phase) part of an Envelope over [W(a), W(b)].
  void AddOriginAndDelay(Kind kind, int a, int b, Envelope* env) const {
    Envelope& e = *env;
    const double wa = W(a);
    const double wb = W(b);
    if (kind == Kind::kGain) {
      const int q = f_.OriginOrder();
      if (q != 0) {
        const double d = q * (T(b) - T(a));
        (d > 0.0 ? e.up : e.down) += std::abs(d);
        e.dmin += std::min(q / wa, q / wb);
        e.dmax += std::max(q / wa, q / wb);
      }
    } else if (f_.delay_s > 0.0) {
      e.down += f_.delay_s * std::abs(wb - wa);
      e.dmin -= f_.delay_s;
      e.dmax -= f_.delay_s;
    }
  }

  // d f / d ln w at node i (the sum of the signed derivative rows, with the origin's and the
  // delay's parts).
  double Slope(Kind kind, int i) const {
    const double* d = kind == Kind::kGain ? Dlm(i) : Dph(i);
    double s = 0.0;
    for (int k = 0; k < n_; ++k) s += d[k];
    const double w = W(i);
    return kind == Kind::kGain ? f_.OriginOrder() + w * s : w * (s - f_.delay_s);
  }

  const RootTerm& Term(int i) const { return f_.terms[static_cast<std::size_t>(i)]; }
  int TermCount() const { return n_; }

 private:
  // Bounds(kPhase) when every term's phase decreases (phase_decreasing_): see the definition.
  Envelope DecreasingPhaseBounds(int a, int b) const;

  // A node's rows: np_ values each, the terms' first, then the padding's zeros (kLanes).
  double* Lm(int i) { return data_.data() + static_cast<std::size_t>(i) * 4 * np_; }
  double* Ph(int i) { return Lm(i) + np_; }
  double* Dlm(int i) { return Lm(i) + 2 * np_; }
  double* Dph(int i) { return Lm(i) + 3 * np_; }
  const double* Lm(int i) const { return data_.data() + static_cast<std::size_t>(i) * 4 * np_; }
  const double* Ph(int i) const { return Lm(i) + np_; }
  const double* Dlm(int i) const { return Lm(i) + 2 * np_; }
  const double* Dph(int i) const { return Lm(i) + 3 * np_; }

  const TransferFunction& loop_;
  const LoopFactors& f_;
  SearchStorage own_;  // the buffers when no SearchStorage is given (else empty)
  UninitDoubles& soa_;
  UninitDoubles& data_;
  UninitDoubles& scratch_;  // TermSums' rows (4 np_), TermPhaseBracket's spreads
  std::vector<NodeRecord>& node_;
  int n_;   // the terms
  int np_;  // n_ rounded up to a multiple of kLanes: the length of the arrays and rows
  double log_gain_;
  bool regular_ = false;  // no j omega axis term: RegularTerms applies
  // Every term's signed phase decreases in w (poles in the left half-plane, zeros in the right
  // one; none on the j omega axis) and the nodes take the root sums (tol::kRootSumTrust).
  bool phase_decreasing_ = false;
  // The terms as arrays, one column of np_ values per Column (see the constructor): the n_
  // terms, then padding terms whose every contribution to a sum is exactly 0 (sign 0), so that
  // the vectorised loops run over whole vectors without a scalar remainder.
  enum Column {
    kRe,
    kIm,
    kInvAbsRe,  // 1/|re| (0 for re = 0)
    kOffset,    // theta = offset + flip atan((w - im) / |re|)
    kFlip,
    kSign,
    kGainSign,  // sign, 0 for a magnitude-mirrored term
    kAbove,     // im + |re| and im - |re|: where d ln|jw - r| / dw has its extremes
    kBelow,
    kHalfInvA,  // 1/(2 |re|), that extreme's size (0 for re = 0)
    kColumns
  };
  const double* Col(Column c) const { return soa_.data() + static_cast<std::size_t>(c) * np_; }
  // TermPhaseBracket's choice for the nodes a, b: the terms evaluated at w and the others' bounds.
  struct PhaseBracketPlan {
    static constexpr int kMost = 6;  // terms evaluated at w, at most
    int a = -1;
    int b = -1;
    bool ok = false;
    int count = 0;
    int chosen[kMost] = {};
    double rest_min = 0.0;
    double rest_max = 0.0;
  };
  mutable PhaseBracketPlan plan_;
  // TermBounds(kPhase)'s last nodes and value (nodes never change once added).
  mutable int phase_terms_a_ = -1;
  mutable int phase_terms_b_ = -1;
  mutable Envelope phase_terms_;
  double max_correction_ = 0.0;
};

}  // namespace locus::detail::crossing
