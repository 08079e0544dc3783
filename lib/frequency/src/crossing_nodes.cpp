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

// The per-term values of NodeStore::RegularTerms before the logarithms and arctangents: lm =
// |jw - r|^2, ph = (w - Im r) / |Re r|, and the derivatives; nonzero when some |jw - r|^2 is below
// the smallest normal double.
LOCUS_AVX2_CLONES int TermsBeforeLogs(int n, double w, const double* re, const double* im,
                                      const double* inv_abs_re, double* lm, double* ph, double* dlm,
                                      double* dph) {
  int tiny = 0;
#pragma omp simd reduction(| : tiny)
  for (int i = 0; i < n; ++i) {
    const double x = w - im[i];
    const double d = re[i] * re[i] + x * x;
    lm[i] = d;                  // ln next
    ph[i] = x * inv_abs_re[i];  // atan next
    const double inv_d = 1.0 / d;
    dlm[i] = x * inv_d;
    dph[i] = -re[i] * inv_d;
    tiny |= d >= std::numeric_limits<double>::min() ? 0 : 1;
  }
  return tiny;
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

NodeStore::NodeStore(const FrequencyEvaluator& ev)
    : ev_(ev),
      f_(detail::FactorsAccess::Of(ev)),
      n_(static_cast<int>(f_.terms.size())),
      log_gain_(std::log(std::abs(f_.gain))) {
  // The terms as arrays (RegularTerms uses them when no term is on the j omega axis).
  regular_ =
      std::none_of(f_.terms.begin(), f_.terms.end(), [](const RootTerm& t) { return t.re == 0.0; });
  const std::size_t n = f_.terms.size();
  soa_.resize(kColumns * n);
  for (std::size_t i = 0; i < n; ++i) {
    const RootTerm& t = f_.terms[i];
    const double a = std::abs(t.re);
    auto set = [&](Column c, double v) { soa_[static_cast<std::size_t>(c) * n + i] = v; };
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
  data_.resize(static_cast<std::size_t>(id + 1) * 4 * static_cast<std::size_t>(n_));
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
  }
  root_lm += sum_lm;
  root_ph += sum_ph;
  // The coefficient-based response as a second opinion, unless the root sums are proven
  // accurate (tol::kRootSumTrust).
  if (side == 0 && !(f_.root_sum_error <= tol::kRootSumTrust)) {
    const Complex le = LogResponseAtJw(ev_.Loop(), w);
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
  const int n = n_;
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

Envelope NodeStore::TermBounds(Kind kind, int a, int b) const {
  double sums[4];
  if (kind == Kind::kGain) {
    SumGainTerms(n_, Lm(a), Lm(b), Dlm(a), Dlm(b), Col(kAbove), Col(kBelow), Col(kGainSign),
                 Col(kHalfInvA), W(a), W(b), sums);
  } else {
    SumAllTerms(n_, Ph(a), Ph(b), Dph(a), Dph(b), sums);
  }
  return Envelope{sums[0], sums[1], sums[2], sums[3]};
}

bool NodeStore::TermSums(double w, double* sums) const {
  if (!regular_) return false;
  const std::size_t n = static_cast<std::size_t>(n_);
  scratch_.resize(4 * n);
  double* lm = scratch_.data();
  double* ph = lm + n;
  double* dlm = ph + n;
  double* dph = dlm + n;
  // RegularTerms without its logarithms (the magnitude rows are not summed here): it fails
  // exactly where these steps do, as its sum of logarithms is not finite exactly when some
  // |jw - r|^2 is not (the logarithm of a finite normal double is at most 710 in size).
  const int count = n_;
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
    TermSlopeAndCurvatureSums(n_, w, Col(kRe), Col(kIm), Col(kSign), Col(kGainSign), slopes,
                              curvatures);
  } else {
    TermSlopeSums(n_, w, Col(kRe), Col(kIm), Col(kSign), Col(kGainSign), slopes);
  }
  return true;
}

bool NodeStore::TermCurvatures(double w, double* curvatures) const {
  if (!regular_) return false;
  TermCurvatureSums(n_, w, Col(kRe), Col(kIm), Col(kSign), Col(kGainSign), curvatures);
  return true;
}

}  // namespace locus::detail::crossing
