#include "crossing_nodes.hpp"

#include <algorithm>
#include <limits>
#include <span>

#include "locus/core/detail/vector_math.hpp"
#include "locus/frequency/tolerances.hpp"
#include "log_response.hpp"

namespace locus::detail::crossing {

namespace {

// The inner loops below are LOCUS_AVX2_CLONES (vector_math.hpp): the sums come out in another
// order with AVX2 than without (a few ulp apart), which the bounds' slack covers.

// The per-term part of an Envelope from the signed rows of two nodes (values va, vb, derivatives
// da, db; see NodeStore::Add), every term: sums[0..3] = up, down, dmin, dmax. Summed in any order
// (a few ulp apart).
LOCUS_AVX2_CLONES void SumAllTerms(int n, const double* va, const double* vb, const double* da,
                                   const double* db, double* sums) {
  double up = 0.0;
  double down = 0.0;
  double dmin = 0.0;
  double dmax = 0.0;
#pragma omp simd reduction(+ : up, down, dmin, dmax)
  for (int i = 0; i < n; ++i) {
    const double d = vb[i] - va[i];
    up += std::max(d, 0.0);
    down += std::max(-d, 0.0);
    dmin += std::min(da[i], db[i]);
    dmax += std::max(da[i], db[i]);
  }
  sums[0] = up;
  sums[1] = down;
  sums[2] = dmin;
  sums[3] = dmax;
}

// For NodeStore::TermPhaseBracket: d[i] = |vb[i] - va[i]|, and the sums of min(va[i], vb[i]) and
// max(va[i], vb[i]) (in any order: a few ulp apart).
LOCUS_AVX2_CLONES void SpreadSums(int n, const double* va, const double* vb, double* d,
                                  double* sum_min, double* sum_max) {
  double lo = 0.0;
  double hi = 0.0;
#pragma omp simd reduction(+ : lo, hi)
  for (int i = 0; i < n; ++i) {
    const double x = va[i];
    const double y = vb[i];
    d[i] = std::abs(y - x);
    lo += y < x ? y : x;  // std::min(x, y)
    hi += x < y ? y : x;  // std::max(x, y)
  }
  *sum_min = lo;
  *sum_max = hi;
}

// The per-term values of NodeStore::RegularTerms before the logarithms and arctangents: lm =
// |jw - r|^2, ph = (w - Im r) / |Re r|, and the derivatives; nonzero when some |jw - r|^2 is below
// the smallest normal double.
LOCUS_AVX2_CLONES int TermsBeforeLogs(int n, double w, const double* re, const double* im,
                                      const double* inv_abs_re, double* lm, double* ph, double* dlm,
                                      double* dph) {
  // The flag as a double (a max reduction): with an int the loop runs eight terms at a time
  // (the flags' width) and leaves up to seven to a scalar remainder; with doubles, four, and the
  // padded rows (NodeStore) leave none.
  double tiny = 0.0;
#pragma omp simd reduction(max : tiny)
  for (int i = 0; i < n; ++i) {
    const double x = w - im[i];
    const double d = re[i] * re[i] + x * x;
    lm[i] = d;                  // ln next
    ph[i] = x * inv_abs_re[i];  // atan next
    const double inv_d = 1.0 / d;
    dlm[i] = x * inv_d;
    dph[i] = -re[i] * inv_d;
    const double flag = d >= std::numeric_limits<double>::min() ? 0.0 : 1.0;
    tiny = tiny < flag ? flag : tiny;  // std::max(tiny, flag)
  }
  return tiny > 0.0 ? 1 : 0;
}

// After the logarithms and arctangents: the term values, their signed sums (sums[0..1] = ln|L|
// and arg L parts), and the rows signed as NodeStore::Add stores them.
LOCUS_AVX2_CLONES void TermsAfterLogs(int n, const double* offset, const double* flip,
                                      const double* sign, const double* gain_sign, double* lm,
                                      double* ph, double* dlm, double* dph, double* sums) {
  double slm = 0.0;
  double sph = 0.0;
#pragma omp simd reduction(+ : slm, sph)
  for (int i = 0; i < n; ++i) {
    const double l = 0.5 * lm[i];
    const double p = offset[i] + flip[i] * ph[i];
    slm += sign[i] * l;
    sph += sign[i] * p;
    lm[i] = gain_sign[i] * l;
    ph[i] = sign[i] * p;
    dlm[i] *= gain_sign[i];
    dph[i] *= sign[i];
  }
  sums[0] = slm;
  sums[1] = sph;
}

// SumAllTerms for the gain rows, with each term's derivative extremes inside the interval: the
// grid has no points at Im r +- |Re r| (only at Im r), and d ln|jw - r| / dw = x / (a^2 + x^2),
// x = w - Im r, a = |Re r|, is monotone on each side of x = 0 except for its extremes +-1/(2 a)
// at x = +-a: an interval (wa, wb) holding above = Im r + a (or below = Im r - a) has the extreme
// gain_sign / (2 a) (or its negative) among the term's derivative values (one of the two at most:
// no interval holds Im r itself). half_inv_a = 1/(2 a), 0 for a term on the j omega axis (its
// derivative 1/x is monotone on each side; including 0 would only widen the bound).
LOCUS_AVX2_CLONES void SumGainTerms(int n, const double* va, const double* vb, const double* da,
                                    const double* db, const double* above, const double* below,
                                    const double* gain_sign, const double* half_inv_a, double wa,
                                    double wb, double* sums) {
  double up = 0.0;
  double down = 0.0;
  double dmin = 0.0;
  double dmax = 0.0;
  // Branch-free (every operand loaded, selections by ?: on values, & on the comparisons), so
  // that the loop vectorises; each selection is std::max's or std::min's, NaN included.
#pragma omp simd reduction(+ : up, down, dmin, dmax)
  for (int i = 0; i < n; ++i) {
    const double d = vb[i] - va[i];
    up += d < 0.0 ? 0.0 : d;                           // std::max(d, 0)
    down += -d < 0.0 ? 0.0 : -d;                       // std::max(-d, 0)
    const double peak = gain_sign[i] * half_inv_a[i];  // the value at x = +a; -peak at x = -a
    const double a = da[i], b = db[i], up_x = above[i], down_x = below[i];
    const bool plus_inside = (wa < up_x) & (up_x < wb);
    const bool minus_inside = (wa < down_x) & (down_x < wb);
    const double other = minus_inside ? -peak : a;
    const double extreme = plus_inside ? peak : other;
    const double lo = b < a ? b : a;  // std::min(a, b)
    const double hi = a < b ? b : a;  // std::max(a, b)
    dmin += extreme < lo ? extreme : lo;
    dmax += hi < extreme ? extreme : hi;
  }
  sums[0] = up;
  sums[1] = down;
  sums[2] = dmin;
  sums[3] = dmax;
}

// sum gain_sign x / d and sum sign (-re) / d over the terms, x = w - im, d = re^2 + x^2 (no
// term on the j omega axis, so d > 0 unless it underflows: the caller checks): slopes[0..1].
LOCUS_AVX2_CLONES void TermSlopeSums(int n, double w, const double* re, const double* im,
                                     const double* sign, const double* gain_sign, double* slopes) {
  double dg = 0.0;
  double dp = 0.0;
#pragma omp simd reduction(+ : dg, dp)
  for (int i = 0; i < n; ++i) {
    const double x = w - im[i];
    const double inv_d = 1.0 / (re[i] * re[i] + x * x);
    dg += gain_sign[i] * x * inv_d;
    dp -= sign[i] * re[i] * inv_d;
  }
  slopes[0] = dg;
  slopes[1] = dp;
}

// TermSlopeSums with the second derivatives in w of the same terms, in one pass:
// slopes[0..1] as TermSlopeSums', curvatures[0] = sum gain_sign (re^2 - x^2) / d^2 (of
// ln|jw - r|) and curvatures[1] = sum sign 2 re x / d^2 (of theta).
LOCUS_AVX2_CLONES void TermSlopeAndCurvatureSums(int n, double w, const double* re,
                                                 const double* im, const double* sign,
                                                 const double* gain_sign, double* slopes,
                                                 double* curvatures) {
  double dg = 0.0;
  double dp = 0.0;
  double cg = 0.0;
  double cp = 0.0;
#pragma omp simd reduction(+ : dg, dp, cg, cp)
  for (int i = 0; i < n; ++i) {
    const double x = w - im[i];
    const double inv_d = 1.0 / (re[i] * re[i] + x * x);
    const double inv_d2 = inv_d * inv_d;
    dg += gain_sign[i] * x * inv_d;
    dp -= sign[i] * re[i] * inv_d;
    cg += gain_sign[i] * (re[i] - x) * (re[i] + x) * inv_d2;
    cp += sign[i] * 2.0 * re[i] * x * inv_d2;
  }
  slopes[0] = dg;
  slopes[1] = dp;
  curvatures[0] = cg;
  curvatures[1] = cp;
}

// The curvature sums of TermSlopeAndCurvatureSums alone.
LOCUS_AVX2_CLONES void TermCurvatureSums(int n, double w, const double* re, const double* im,
                                         const double* sign, const double* gain_sign,
                                         double* curvatures) {
  double cg = 0.0;
  double cp = 0.0;
#pragma omp simd reduction(+ : cg, cp)
  for (int i = 0; i < n; ++i) {
    const double x = w - im[i];
    const double inv_d = 1.0 / (re[i] * re[i] + x * x);
    const double inv_d2 = inv_d * inv_d;
    cg += gain_sign[i] * (re[i] - x) * (re[i] + x) * inv_d2;
    cp += sign[i] * 2.0 * re[i] * x * inv_d2;
  }
  curvatures[0] = cg;
  curvatures[1] = cp;
}

}  // namespace

SearchStorageLease::SearchStorageLease() {
  thread_local SearchStorage shared;
  storage_ = shared.busy ? &own_ : &shared;
  storage_->busy = true;
}

SearchStorageLease::~SearchStorageLease() {
  SearchStorage& s = *storage_;
  s.busy = false;
  if (&s == &own_) return;
  // Keep the thread's buffers unless a large search grew them.
  const std::size_t held = s.data.capacity() + s.soa.capacity() + s.scratch.capacity() +
                           5 * s.node.capacity() + s.grid.capacity() + s.breakpoints.capacity() +
                           s.stack.capacity() + s.chain.capacity();
  if (held > kKeepDoubles) {
    s = SearchStorage();
  }
}

NodeStore::NodeStore(const TransferFunction& g, const LoopFactors& f, SearchStorage* storage)
    : loop_(g),
      f_(f),
      soa_(storage ? storage->soa : own_.soa),
      data_(storage ? storage->data : own_.data),
      scratch_(storage ? storage->scratch : own_.scratch),
      node_(storage ? storage->node : own_.node),
      n_(static_cast<int>(f_.terms.size())),
      np_((n_ + kLanes - 1) / kLanes * kLanes),
      log_gain_(f_.log_abs_gain) {
  // The terms as arrays (RegularTerms uses them when no term is on the j omega axis).
  regular_ =
      std::none_of(f_.terms.begin(), f_.terms.end(), [](const RootTerm& t) { return t.re == 0.0; });
  phase_decreasing_ = regular_ && !f_.terms.empty() && f_.root_sum_error <= tol::kRootSumTrust &&
                      std::all_of(f_.terms.begin(), f_.terms.end(), [](const RootTerm& t) {
                        return t.sign * t.re > 0.0;  // a zero right, a pole left of the axis
                      });
  const std::size_t n = f_.terms.size();
  const std::size_t np = static_cast<std::size_t>(np_);
  data_.clear();
  node_.clear();
  soa_.resize(kColumns * np);
  for (std::size_t i = 0; i < np; ++i) {
    auto set = [&](Column c, double v) { soa_[static_cast<std::size_t>(c) * np + i] = v; };
    if (i >= n) {
      // Padding: the term s - (-1) with sign 0. Every sum below multiplies its values by sign or
      // gain_sign (0), or takes its differences (vb - va of rows holding 0 * value = +-0): it
      // adds exactly 0, except where a value is not finite (|jw + 1|^2 overflows, w > 1e154),
      // and then the sums are not finite and RegularTerms and TermSums fail as they would for
      // the terms themselves (their |jw - r|^2 overflows there too, the fallbacks take over).
      // Its derivative extreme half_inv_a is 0, and 1 / |jw + 1|^2 <= 1 is never tiny.
      set(kRe, -1.0);
      set(kIm, 0.0);
      set(kInvAbsRe, 1.0);
      set(kOffset, 0.0);
      set(kFlip, 1.0);
      set(kSign, 0.0);
      set(kGainSign, 0.0);
      set(kAbove, 1.0);
      set(kBelow, -1.0);
      set(kHalfInvA, 0.0);
      continue;
    }
    const RootTerm& t = f_.terms[i];
    const double a = std::abs(t.re);
    set(kRe, t.re);
    set(kIm, t.im);
    set(kInvAbsRe, a > 0.0 ? 1.0 / a : 0.0);
    set(kOffset, t.re > 0.0 ? t.branch : 0.0);
    set(kFlip, t.re > 0.0 ? -1.0 : 1.0);
    set(kSign, t.sign);
    set(kGainSign, t.magnitude_mirrored ? 0.0 : t.sign);
    set(kAbove, t.im + a);
    set(kBelow, t.im - a);
    set(kHalfInvA, a > 0.0 ? 0.5 / a : 0.0);
  }
}

int NodeStore::Add(double w, int side) {
  const int id = static_cast<int>(node_.size());
  const double log_w = std::log(w);
  data_.resize(static_cast<std::size_t>(id + 1) * 4 * static_cast<std::size_t>(np_));
  double* lm = Lm(id);
  double* ph = Ph(id);
  double* dlm = Dlm(id);
  double* dph = Dph(id);
  double root_lm = log_gain_ + f_.OriginOrder() * log_w;
  double root_ph = (f_.gain < 0.0 ? kPi : 0.0) + 0.5 * kPi * f_.OriginOrder() - w * f_.delay_s;
  double sum_lm = 0.0;
  double sum_ph = 0.0;
  if (!(regular_ && RegularTerms(w, lm, ph, dlm, dph, &sum_lm, &sum_ph))) {
    EvaluateTerms(f_, w, side, lm, ph, dlm, dph);
    // Stored with the term's sign, and 0 in the magnitude rows for a mirrored term (it cancels
    // in |L|): Bounds then sums plain arrays.
    sum_lm = 0.0;
    sum_ph = 0.0;
    for (int i = 0; i < n_; ++i) {
      const RootTerm& t = f_.terms[static_cast<std::size_t>(i)];
      sum_lm += t.sign * lm[i];
      sum_ph += t.sign * ph[i];
      const double gain_sign = t.magnitude_mirrored ? 0.0 : t.sign;
      lm[i] *= gain_sign;
      dlm[i] *= gain_sign;
      ph[i] *= t.sign;
      dph[i] *= t.sign;
    }
    for (int i = n_; i < np_; ++i) lm[i] = ph[i] = dlm[i] = dph[i] = 0.0;  // the padding's
  }
  root_lm += sum_lm;
  root_ph += sum_ph;
  // The coefficient-based response as a second opinion, unless the root sums are proven
  // accurate (tol::kRootSumTrust).
  if (side == 0 && !(f_.root_sum_error <= tol::kRootSumTrust)) {
    const Complex le = LogResponseAtJw(loop_, w);
    const double corr = Remainder2Pi(le.imag() - root_ph);
    max_correction_ = std::max(max_correction_, std::abs(corr));
    node_.push_back({w, log_w, le.real(), root_ph + corr, side});
  } else {
    node_.push_back({w, log_w, root_lm, root_ph, side});
  }
  return id;
}

bool NodeStore::RegularTerms(double w, double* lm, double* ph, double* dlm, double* dph,
                             double* sum_lm, double* sum_ph) const {
  const int n = np_;
  if (TermsBeforeLogs(n, w, Col(kRe), Col(kIm), Col(kInvAbsRe), lm, ph, dlm, dph) != 0) {
    return false;
  }
  LogInPlace(std::span<double>(lm, static_cast<std::size_t>(n)));
  AtanInPlace(std::span<double>(ph, static_cast<std::size_t>(n)));
  double sums[2];
  TermsAfterLogs(n, Col(kOffset), Col(kFlip), Col(kSign), Col(kGainSign), lm, ph, dlm, dph, sums);
  const double slm = sums[0];
  const double sph = sums[1];
  if (!std::isfinite(slm)) return false;
  *sum_lm = slm;
  *sum_ph = sph;
  return true;
}

Envelope NodeStore::DecreasingPhaseBounds(int a, int b) const {
  // Each term's signed phase is strictly decreasing in w: s theta with theta = atan((w - Im r) /
  // |Re r|) increasing for a pole (s = -1) left of the axis, theta = branch - atan((w - Im r) /
  // Re r) decreasing for a zero (s = +1) right of it; the delay's -w T decreases too, the rest of
  // the phase is constant. So is the phase, and the nodes' values are its root sums (trusted): on
  // [W(a), W(b)] it lies in [Phase(b), Phase(a)] and its derivative is negative. This is the
  // envelope TermBounds and AddOriginAndDelay give (up = 0, down = the sum of the terms'
  // decreases and the delay's, which is Phase(a) - Phase(b), to rounding: some ulps, far below
  // tol::kEnvelopeSlack) without the pass over the terms. dmin is not known (-inf, a valid
  // bound); dmax is any negative number (the derivative is below 0; the search asks no more of
  // it than its sign). down is kept above 0 (a strictly decreasing phase is never constant on
  // an interval, even when its ends round to one value).
  Envelope e;
  e.up = 0.0;
  e.down = std::max(Phase(a) - Phase(b), std::numeric_limits<double>::denorm_min());
  e.dmin = -std::numeric_limits<double>::infinity();
  e.dmax = -std::numeric_limits<double>::denorm_min();
  return e;
}

Envelope NodeStore::TermBounds(Kind kind, int a, int b) const {
  double sums[4];
  if (kind == Kind::kGain) {
    SumGainTerms(np_, Lm(a), Lm(b), Dlm(a), Dlm(b), Col(kAbove), Col(kBelow), Col(kGainSign),
                 Col(kHalfInvA), W(a), W(b), sums);
  } else {
    if (a == phase_terms_a_ && b == phase_terms_b_) return phase_terms_;
    SumAllTerms(np_, Ph(a), Ph(b), Dph(a), Dph(b), sums);
    phase_terms_a_ = a;
    phase_terms_b_ = b;
    phase_terms_ = Envelope{sums[0], sums[1], sums[2], sums[3]};
    return phase_terms_;
  }
  return Envelope{sums[0], sums[1], sums[2], sums[3]};
}

bool NodeStore::TermPhaseBracket(int a, int b, double w, double* lo, double* hi) const {
  // Each term's phase theta_i is monotone in w wherever Re r_i != 0 and constant between the
  // axis roots where Re r_i = 0 (no interval between nodes holds one inside: the chains are cut
  // there, and a node at one holds the one-sided limit towards the interval). So for w in
  // [W(a), W(b)] the signed term lies between its values in the rows of a and b, computed within
  // a few ulp (vector_math.hpp); the terms whose rows differ most are evaluated at w instead
  // (std::atan, within an ulp), until the other terms' spread is at most 3 pi/4. The sum then
  // lies in [*lo, *hi] up to rounding (some 1e-15 per term, far below tol::kEnvelopeSlack, which
  // widens the bracket). The choice of terms and the others' bounds depend on a and b only:
  // kept for the next call with the same nodes (a crossing's refinement asks several times).
  constexpr double kSpread = 0.75 * kPi;  // the others' spread, at most
  PhaseBracketPlan& plan = plan_;
  if (plan.a != a || plan.b != b) {
    plan.a = a;
    plan.b = b;
    plan.ok = false;
    plan.count = 0;
    const double* pa = Ph(a);
    const double* pb = Ph(b);
    scratch_.resize(static_cast<std::size_t>(np_));
    double* spreads = scratch_.data();  // |row b - row a| per term, -1 once chosen
    double sum_min = 0.0;
    double sum_max = 0.0;
    SpreadSums(np_, pa, pb, spreads, &sum_min, &sum_max);
    double spread = sum_max - sum_min;
    while (!(spread <= kSpread) && plan.count < PhaseBracketPlan::kMost) {
      // The term not yet chosen whose rows differ most.
      int best = -1;
      double best_d = 0.0;
      for (int i = 0; i < n_; ++i) {
        if (spreads[i] > best_d) {
          best = i;
          best_d = spreads[i];
        }
      }
      if (best < 0 || f_.terms[static_cast<std::size_t>(best)].re == 0.0) return false;
      spreads[best] = -1.0;
      plan.chosen[plan.count++] = best;
      sum_min -= std::min(pa[best], pb[best]);
      sum_max -= std::max(pa[best], pb[best]);
      spread = sum_max - sum_min;
    }
    if (!(spread <= kSpread) || !std::isfinite(spread)) return false;
    plan.rest_min = sum_min;
    plan.rest_max = sum_max;
    plan.ok = true;
  }
  if (!plan.ok || !(W(a) <= w && w <= W(b))) return false;
  double exact = 0.0;
  const double* im = Col(kIm);
  const double* inv_abs_re = Col(kInvAbsRe);
  const double* offset = Col(kOffset);
  const double* flip = Col(kFlip);
  const double* sign = Col(kSign);
  for (int j = 0; j < plan.count; ++j) {
    const int i = plan.chosen[j];
    exact += sign[i] * (offset[i] + flip[i] * std::atan((w - im[i]) * inv_abs_re[i]));
  }
  const double slack = tol::kEnvelopeSlack;
  *lo = exact + plan.rest_min - slack;
  *hi = exact + plan.rest_max + slack;
  return *hi - *lo < kPi && std::isfinite(*lo) && std::isfinite(*hi);
}

bool NodeStore::TermSums(double w, double* sums) const {
  if (!regular_) return false;
  const std::size_t n = static_cast<std::size_t>(np_);
  scratch_.resize(4 * n);
  double* lm = scratch_.data();
  double* ph = lm + n;
  double* dlm = ph + n;
  double* dph = dlm + n;
  // RegularTerms without its logarithms (the magnitude rows are not summed here): it fails
  // exactly where these steps do, as its sum of logarithms is not finite exactly when some
  // |jw - r|^2 is not (the logarithm of a finite normal double is at most 710 in size).
  const int count = np_;
  if (TermsBeforeLogs(count, w, Col(kRe), Col(kIm), Col(kInvAbsRe), lm, ph, dlm, dph) != 0) {
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(lm[i])) return false;
  }
  AtanInPlace(std::span<double>(ph, n));
  double term_sums[2];  // [1]: RegularTerms' sum_ph ([0] sums the squares: not used)
  TermsAfterLogs(count, Col(kOffset), Col(kFlip), Col(kSign), Col(kGainSign), lm, ph, dlm, dph,
                 term_sums);
  const double sum_ph = term_sums[1];
  double dg = 0.0;
  double dp = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    dg += dlm[i];  // signed rows (0 for a mirrored term's magnitude)
    dp += dph[i];
  }
  sums[0] = sum_ph;
  sums[1] = dg;
  sums[2] = dp;
  return std::isfinite(sum_ph) && std::isfinite(dg) && std::isfinite(dp);
}

bool NodeStore::TermSlopes(double w, double* slopes, double* curvatures) const {
  if (!regular_) return false;
  if (curvatures) {
    TermSlopeAndCurvatureSums(np_, w, Col(kRe), Col(kIm), Col(kSign), Col(kGainSign), slopes,
                              curvatures);
  } else {
    TermSlopeSums(np_, w, Col(kRe), Col(kIm), Col(kSign), Col(kGainSign), slopes);
  }
  return true;
}

bool NodeStore::TermCurvatures(double w, double* curvatures) const {
  if (!regular_) return false;
  TermCurvatureSums(np_, w, Col(kRe), Col(kIm), Col(kSign), Col(kGainSign), curvatures);
  return true;
}

}  // namespace locus::detail::crossing
