// The iterative refinement of the refactorization's lanes (library-internal): the code of
// PivotedLu::Refine (sparse_refactor.hpp, sparse_refine.hpp), included by sparse_refine.cpp
// (compiled for AVX2 and for the baseline, LOCUS_AVX2_CLONES) and by sparse_refine_fma.cpp
// (compiled with AVX2 and FMA, -ffp-contract=off; used where the processor has both). The only
// difference is how the exact error of a product is found: one fused multiply-subtract
// fma(a, b, -a b) with FMA, Dekker's product of the splits of a and b without (7 operations
// more, and the splits of x). Both are the exact error, so both give the same values bit for
// bit; no other operation is fused (-ffp-contract=off in the FMA file, no FMA in the other).
//
// The functions are in an unnamed namespace (each including file has its own, compiled with its
// own flags) and always inlined into that file's RunRefine.
#pragma once

#include <cmath>

#include "double_double.hpp"
#include "locus/sparse/tolerances.hpp"
#include "sparse_lanes.hpp"
#include "sparse_refactor.hpp"
#include "sparse_refine.hpp"

#if defined(__FMA__) && defined(__AVX2__)
#include <immintrin.h>
#define LOCUS_REFINE_FMA 1
#else
#define LOCUS_REFINE_FMA 0
#endif

namespace locus::detail {

namespace lanes {

static_assert(kGroups == 1, "Refine is written for one vector of lanes");

// The iterate's splits, per row (column of the permuted matrix).
struct XSplit {
  V re_hi, re_lo, im_hi, im_lo;
};

// What the lanes' refinement reads and writes (PivotedLu's arrays).
struct RefinePattern {
  int n;
  const int *colp, *diag, *row;
  const int *real_p, *real_col, *imag_p, *imag_col, *both_p, *both_col;
  const double *real_re, *real_hi, *real_lo, *imag_im, *imag_hi, *imag_lo;
  const double *both_re, *both_re_hi, *both_re_lo, *both_im, *both_im_hi, *both_im_lo;
  const double *pb, *qc;
  const int* qc_nz;
  int qc_nzs;
  const C *v, *z;
  const R* scale;
  C *x, *r;
  XSplit* xs;
};

}  // namespace lanes

/// RunRefine with FMA products (sparse_refine_fma.cpp); RefineFmaCompiled() false where that
/// file was compiled without FMA (another processor family), then it is never called.
void RunRefineFma(const lanes::RefinePattern& s, const double* w, const bool* want, double* g_re,
                  double* g_im, RefineOutcome* out);
bool RefineFmaCompiled();

namespace {

using namespace lanes;  // NOLINT: the kernel's lane types

#if LOCUS_REFINE_FMA
// a b - c with one rounding (exact when it is the error of the product c = a b).
[[gnu::always_inline]] inline V Fms(V a, V b, V c) {
  return reinterpret_cast<V>(_mm256_fmsub_pd(
      reinterpret_cast<__m256d>(a), reinterpret_cast<__m256d>(b), reinterpret_cast<__m256d>(c)));
}
#endif

// x := U^-1 x (columns of U from the last; Transfer leaves 1 / u_jj in the diagonal's slot), in
// place.
// *top = max_j max(|re x_j|, |im x_j|) of the result, per lane.
[[gnu::always_inline]] inline void BackSolve(const RefinePattern& s, C* x, V* top) {
  V big{};
  for (int j = s.n - 1; j >= 0; --j) {
    const C& inv = s.v[s.diag[j]];  // 1 / u_jj, left there by Transfer
    const V xr = x[j].re[0] * inv.re[0] - x[j].im[0] * inv.im[0];
    const V xi = x[j].re[0] * inv.im[0] + x[j].im[0] * inv.re[0];
    x[j].re[0] = xr;
    x[j].im[0] = xi;
    const V ar = xr < 0.0 ? -xr : xr, ai = xi < 0.0 ? -xi : xi;
    big = ar > big ? ar : big;
    big = ai > big ? ai : big;
    for (int t = s.colp[j]; t < s.diag[j]; ++t) {
      const C& u = s.v[t];
      C& d = x[s.row[t]];
      d.re[0] = d.re[0] - (u.re[0] * xr - u.im[0] * xi);
      d.im[0] = d.im[0] - (u.re[0] * xi + u.im[0] * xr);
    }
  }
  *top = big;
}

// acc -= a x (a real, x complex) with the exact error of each product: by FMA, or from the
// splits of a (hi, lo) and of x (Dekker). Both give the same exact error, so the same values.
[[gnu::always_inline]] inline void Subtract(double hi, double lo, double a, const XSplit& x, V xr,
                                            V xi, Accumulator<V>* re, Accumulator<V>* im) {
  const V pr = a * xr, pi = a * xi;
#if LOCUS_REFINE_FMA
  (void)hi;
  (void)lo;
  (void)x;
  const V va = V{} + a;
  re->Add(-pr, -Fms(va, xr, pr));
  im->Add(-pi, -Fms(va, xi, pi));
#else
  const Split<V> sa{V{} + hi, V{} + lo};
  re->Add(-pr, -ProductError(pr, sa, Split<V>{x.re_hi, x.re_lo}));
  im->Add(-pi, -ProductError(pi, sa, Split<V>{x.im_hi, x.im_lo}));
#endif
}

// The exact error of w * b (w, b vectors; ws the split of w).
[[gnu::always_inline]] inline V TimesError(V p, V w, const Split<V>& ws, V b) {
#if LOCUS_REFINE_FMA
  (void)ws;
  return Fms(w, b, p);
#else
  (void)w;
  return ProductError(p, ws, SplitOf(b));
#endif
}

// The residual and the forward solve in one pass over the rows (rows in the order P, x in the
// order Q): row j of r = R^-1 (P b - P (j w E - A) Q x) in double-double, rounded and divided
// by its lane's scale as in Transfer, then t_j = r_j - sum_k<j l_jk t_k (column-oriented: the
// earlier columns' updates are already in t[j]) and t_j's update of the rows below, so that
// t = L^-1 R r; and *zt = z^T t, the correction of G = c^T x (U^T z = Q^T c, from Transfer:
// c^T U^-1 t = z^T t). Lanes whose x is not finite or too large to split get a non-finite t.
[[gnu::always_inline]] inline void ResidualForward(const RefinePattern& s, V w, C* t, V* zt_re,
                                                   V* zt_im) {
  const V zero = {};
#if !LOCUS_REFINE_FMA
  for (int i = 0; i < s.n; ++i) {
    const C& x = s.x[i];
    const Split<V> re = SplitOf(x.re[0]), im = SplitOf(x.im[0]);
    s.xs[i] = XSplit{re.hi, re.lo, im.hi, im.lo};
  }
#endif
  for (int i = 0; i < s.n; ++i) t[i].re[0] = t[i].im[0] = zero;
  const Split<V> ws = SplitOf(w);
  V zr = zero, zi = zero;
  for (int i = 0; i < s.n; ++i) {
    // s1 = P b - (real parts) x, s2 = (imaginary parts) x: r = s1 - j w s2.
    Accumulator<V> s1r{zero + s.pb[i], zero}, s1i{zero, zero}, s2r{zero, zero}, s2i{zero, zero};
    for (int c = s.real_p[i]; c < s.real_p[i + 1]; ++c) {
      const int k = s.real_col[c];
      Subtract(s.real_hi[c], s.real_lo[c], s.real_re[c], s.xs[k], s.x[k].re[0], s.x[k].im[0], &s1r,
               &s1i);
    }
    for (int c = s.imag_p[i]; c < s.imag_p[i + 1]; ++c) {
      const int k = s.imag_col[c];
      Subtract(s.imag_hi[c], s.imag_lo[c], s.imag_im[c], s.xs[k], s.x[k].re[0], s.x[k].im[0], &s2r,
               &s2i);
    }
    for (int c = s.both_p[i]; c < s.both_p[i + 1]; ++c) {
      const int k = s.both_col[c];
      Subtract(s.both_re_hi[c], s.both_re_lo[c], s.both_re[c], s.xs[k], s.x[k].re[0], s.x[k].im[0],
               &s1r, &s1i);
      Subtract(s.both_im_hi[c], s.both_im_lo[c], s.both_im[c], s.xs[k], s.x[k].re[0], s.x[k].im[0],
               &s2r, &s2i);
    }
    // s2 holds -(imaginary parts) x: r = s1 + j w s2, i.e. re: s1r - w s2i, im: s1i + w s2r.
    const V a = w * s2i.hi, b = w * s2r.hi;
    s1r.Add(-a, -(TimesError(a, w, ws, s2i.hi) + w * s2i.lo));
    s1i.Add(b, TimesError(b, w, ws, s2r.hi) + w * s2r.lo);
    const V scale = s.scale[i].x[0];
    const V tr = s1r.Value() / scale + t[i].re[0];
    const V ti = s1i.Value() / scale + t[i].im[0];
    t[i].re[0] = tr;
    t[i].im[0] = ti;
    const C& z = s.z[i];
    zr += z.re[0] * tr - z.im[0] * ti;
    zi += z.re[0] * ti + z.im[0] * tr;
    for (int q = s.diag[i] + 1; q < s.colp[i + 1]; ++q) {
      const C& l = s.v[q];
      C& d = t[s.row[q]];
      d.re[0] = d.re[0] - (l.re[0] * tr - l.im[0] * ti);
      d.im[0] = d.im[0] - (l.re[0] * ti + l.im[0] * tr);
    }
  }
  *zt_re = zr;
  *zt_im = zi;
}

// sum qc_j x_j over the nonzero qc, per lane: in double (hi) for the corrections, and in
// double-double for the value.
[[gnu::always_inline]] inline void Dot(const RefinePattern& s, const C* x, V* re, V* im) {
  *re = *im = V{};
  for (int k = 0; k < s.qc_nzs; ++k) {
    const int j = s.qc_nz[k];
    *re += s.qc[j] * x[j].re[0];
    *im += s.qc[j] * x[j].im[0];
  }
}
[[gnu::always_inline]] inline void CompensatedDotLanes(const RefinePattern& s, V* re, V* im) {
  const V zero = {};
  Accumulator<V> ar{zero, zero}, ai{zero, zero};
  for (int k = 0; k < s.qc_nzs; ++k) {
    const int j = s.qc_nz[k];
    const Split<double> c = SplitOf(s.qc[j]);
    const Split<V> sc{zero + c.hi, zero + c.lo};
    const V pr = s.qc[j] * s.x[j].re[0], pi = s.qc[j] * s.x[j].im[0];
    ar.Add(pr, TimesError(pr, sc.hi + sc.lo, sc, s.x[j].re[0]));
    ai.Add(pi, TimesError(pi, sc.hi + sc.lo, sc, s.x[j].im[0]));
  }
  *re = ar.Value();
  *im = ai.Value();
}

// The refinement of the lanes (sparse_refactor.hpp); results per lane in plain arrays (no
// vector crosses a call).
[[gnu::always_inline]] inline void RefineLanes(const RefinePattern& s, const double* w_in,
                                               const bool* want, double* g_re, double* g_im,
                                               RefineOutcome* out) {
  V w;
  for (int l = 0; l < kLanes; ++l) w[l] = w_in[l];
  // x = U^-1 y (y = L^-1 R P b from Transfer), in place of y (s.x is Transfer's y; the next
  // Transfer computes it again).
  V xnorm;
  BackSolve(s, s.x, &xnorm);
  V gr, gi;
  Dot(s, s.x, &gr, &gi);
  double value[kLanes];
  bool active[kLanes];
  RefineControl control[kLanes];
  // Lanes that stopped on a correction of G within the tolerance, taken as z^T t before the
  // back substitution: that correction is added to c^T x at the end.
  Mask early{};
  V early_r{}, early_i{};
  for (int l = 0; l < kLanes; ++l) {
    value[l] = std::hypot(gr[l], gi[l]);
    active[l] = want[l];
    out[l] = RefineOutcome{};
  }
  for (int step = 0; step < tol::kSparseRefineMaxSteps; ++step) {
    // t = L^-1 R r with the correction of G, z^T t. A lane whose correction of G is already
    // within the tolerance stops here, with it as its estimate (RefineControl::Within), whatever
    // its neighbours do; only the others need d = U^-1 t.
    V tr, ti;
    ResidualForward(s, w, s.r, &tr, &ti);
    bool back = false;
    for (int l = 0; l < kLanes; ++l) {
      if (!active[l]) continue;
      if (control[l].Within(std::hypot(tr[l], ti[l]), value[l], &out[l])) {
        early[l] = -1;
        early_r[l] = tr[l];
        early_i[l] = ti[l];
        active[l] = false;
      } else {
        back = true;
      }
    }
    if (!back) break;
    V dnorm;
    BackSolve(s, s.r, &dnorm);
    V dr, di;
    Dot(s, s.r, &dr, &di);
    Mask apply{};
    bool any = false;
    for (int l = 0; l < kLanes; ++l) {
      if (!active[l]) continue;
      const double normwise = dnorm[l] == 0.0 ? 0.0 : dnorm[l] / xnorm[l];
      const RefineControl::Next next =
          control[l].Step(std::hypot(dr[l], di[l]), value[l], normwise, &out[l]);
      if (next != RefineControl::Next::kStop) {
        apply[l] = -1;
        value[l] = std::hypot(gr[l] + dr[l], gi[l] + di[l]);
      }
      active[l] = next == RefineControl::Next::kApplyAndContinue;
      any = any || active[l];
    }
    // x += d in the lanes that apply it; after the last step only where c is nonzero (the value
    // c^T x is all that is left to compute).
    const auto add = [&](int i) {
      C& x = s.x[i];
      x.re[0] = apply ? x.re[0] + s.r[i].re[0] : x.re[0];
      x.im[0] = apply ? x.im[0] + s.r[i].im[0] : x.im[0];
    };
    if (any) {
      V big{};
      for (int i = 0; i < s.n; ++i) {
        add(i);
        const V ar = s.x[i].re[0] < 0.0 ? -s.x[i].re[0] : s.x[i].re[0];
        const V ai = s.x[i].im[0] < 0.0 ? -s.x[i].im[0] : s.x[i].im[0];
        big = ar > big ? ar : big;
        big = ai > big ? ai : big;
      }
      xnorm = big;
    } else {
      for (int k = 0; k < s.qc_nzs; ++k) add(s.qc_nz[k]);
    }
    gr = apply ? gr + dr : gr;
    gi = apply ? gi + di : gi;
    if (!any) break;
  }
  CompensatedDotLanes(s, &gr, &gi);
  gr = early ? gr + early_r : gr;
  gi = early ? gi + early_i : gi;
  for (int l = 0; l < kLanes; ++l) {
    g_re[l] = gr[l];
    g_im[l] = gi[l];
  }
}

}  // namespace

}  // namespace locus::detail
