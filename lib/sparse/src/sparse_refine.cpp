// Iterative refinement (sparse_refine.hpp): PivotedLu::Refine on the lanes of the
// refactorization, and the residual of KLU's solves.
#include "sparse_refine.hpp"

// The vector helpers below (and double_double.hpp's with T = Double4) take and return vectors
// and are always inlined into RunRefine, each of whose clones (AVX2, baseline) thus has its own
// copy: no vector crosses a call, and GCC's note on the AVX calling convention does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "double_double.hpp"
#include "locus/core/detail/vector_math.hpp"
#include "locus/sparse/tolerances.hpp"
#include "sparse_klu.hpp"
#include "sparse_lanes.hpp"
#include "sparse_refactor.hpp"
#include "sparse_refine_lanes.hpp"

namespace locus::detail {

namespace {

using namespace lanes;  // NOLINT: the kernel's lane types

// The refinement of the lanes, compiled for AVX2 and for the baseline (the same values: no
// fused multiply-add in either; sparse_refine_fma.cpp has the variant with FMA products).
LOCUS_AVX2_CLONES void RunRefine(const RefinePattern& s, const double* w, const bool* want,
                                 double* g_re, double* g_im, RefineOutcome* out) {
  RefineLanes(s, w, want, g_re, g_im, out);
}

}  // namespace

void PivotedLu::Refine(const double* w, int count, const bool* want, Complex* g,
                       RefineOutcome* lane) {
  double lanes_w[kLanes], g_re[kLanes], g_im[kLanes];
  bool lanes_want[kLanes];
  RefineOutcome out[kLanes];
  // As in Transfer: lanes past `count` repeat w[0] (and are not refined).
  for (int l = 0; l < kLanes; ++l) {
    lanes_w[l] = w[l < count ? l : 0];
    lanes_want[l] = l < count && want[l];
  }
  const auto un = static_cast<std::size_t>(n_);
  r_.Reserve(BlocksFor<C>(un));
  xs_.Reserve(BlocksFor<XSplit>(un));
  const RefinePattern s{.n = n_,
                        .colp = colp_.data(),
                        .diag = diag_.data(),
                        .row = row_.data(),
                        .real_p = real_p_.data(),
                        .real_col = real_col_.data(),
                        .imag_p = imag_p_.data(),
                        .imag_col = imag_col_.data(),
                        .both_p = both_p_.data(),
                        .both_col = both_col_.data(),
                        .real_re = real_re_.data(),
                        .real_hi = real_hi_.data(),
                        .real_lo = real_lo_.data(),
                        .imag_im = imag_im_.data(),
                        .imag_hi = imag_hi_.data(),
                        .imag_lo = imag_lo_.data(),
                        .both_re = both_re_.data(),
                        .both_re_hi = both_re_hi_.data(),
                        .both_re_lo = both_re_lo_.data(),
                        .both_im = both_im_.data(),
                        .both_im_hi = both_im_hi_.data(),
                        .both_im_lo = both_im_lo_.data(),
                        .pb = pb_.data(),
                        .qc = qc_.data(),
                        .qc_nz = qc_nz_.data(),
                        .qc_nzs = static_cast<int>(qc_nz_.size()),
                        .v = As<C>(v_),
                        .z = As<C>(z_),
                        .scale = As<R>(scale_),
                        .x = As<C>(y_),
                        .r = As<C>(r_),
                        .xs = As<XSplit>(xs_)};
  // FMA where the processor has it (checked once): the same values, fewer operations.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool fma =
      RefineFmaCompiled() && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  const bool fma = false;
#endif
  if (fma) {
    RunRefineFma(s, lanes_w, lanes_want, g_re, g_im, out);
  } else {
    RunRefine(s, lanes_w, lanes_want, g_re, g_im, out);
  }
  for (int l = 0; l < count; ++l) {
    if (!want[l]) continue;
    g[l] = Complex(g_re[l], g_im[l]);
    lane[l] = out[l];
  }
}

namespace {

// now / before, for the contraction of successive corrections (1 when there is no before).
double Ratio(double now, double before) {
  if (now == 0.0) return 0.0;
  return before > 0.0 ? now / before : 1.0;
}

}  // namespace

RefineControl::Next RefineControl::Step(double correction, double value, double normwise,
                                        RefineOutcome* out) {
  ++out->steps;
  const double rel = correction == 0.0 ? 0.0 : correction / value;
  const bool first = out->steps == 1;
  if (!std::isfinite(rel) || !std::isfinite(normwise)) {
    // A residual or a correction that is not finite: x is kept; if it was already refined
    // its last estimate stands, else the value's accuracy is unknown (+inf).
    out->converged = out->estimate <= tol::kSparseRefineTolerance;
    return Next::kStop;
  }
  const double rho = first ? std::max(rel, normwise)
                           : std::max(Ratio(rel, last_rel_), Ratio(normwise, last_normwise_));
  if (rel > 1.0 || (!first && rho > tol::kSparseRefineContraction)) {
    // A correction larger than the value (no digit of it is right), or no contraction: the
    // corrections are rounding noise of the size of the error (rho not small against 1).
    // x is kept, with the larger of the last two corrections as its estimate (converged only
    // if that is within the tolerance: stagnation at the rounding level of x).
    out->estimate = first ? rel : std::max(last_rel_, rel);
    out->converged = out->estimate <= tol::kSparseRefineTolerance;
    return Next::kStop;
  }
  last_rel_ = rel;
  last_normwise_ = normwise;
  out->estimate = rel * std::min(rho, 1.0);
  out->converged = out->estimate <= tol::kSparseRefineTolerance;
  if (out->converged || out->steps >= tol::kSparseRefineMaxSteps) return Next::kApplyAndStop;
  return Next::kApplyAndContinue;
}

bool RefineControl::Within(double correction, double value, RefineOutcome* out) {
  const double rel = correction == 0.0 ? 0.0 : correction / value;
  if (!(rel <= tol::kSparseRefineTolerance)) return false;
  ++out->steps;
  out->estimate = rel;
  out->converged = true;
  return true;
}

PencilRows::PencilRows(const Eigen::SparseMatrix<Complex>& pattern)
    : n_(static_cast<int>(pattern.rows())) {
  const Eigen::SparseMatrix<Complex, Eigen::RowMajor> rows = pattern;
  p_.assign(rows.outerIndexPtr(), rows.outerIndexPtr() + n_ + 1);
  const auto nnz = static_cast<std::size_t>(rows.nonZeros());
  col_.assign(rows.innerIndexPtr(), rows.innerIndexPtr() + nnz);
  re_.resize(nnz);
  im_.resize(nnz);
  for (std::size_t k = 0; k < nnz; ++k) {
    re_[k] = rows.valuePtr()[k].real();
    im_[k] = rows.valuePtr()[k].imag();
  }
}

void PencilRows::Residual(double w, const Complex* x, const double* b, Complex* r) const {
  Residual(Complex(0.0, w), x, b, nullptr, r);
}

void PencilRows::Residual(Complex s, const Complex* x, const double* b_re, const double* b_im,
                          Complex* r) const {
  const double w = s.imag(), sigma = s.real();
  const Split<double> ws = SplitOf(w), ss = SplitOf(sigma);
  for (int i = 0; i < n_; ++i) {
    Accumulator<double> s1r{b_re[i], 0.0}, s1i{b_im != nullptr ? b_im[i] : 0.0, 0.0}, s2r{0.0, 0.0},
        s2i{0.0, 0.0};
    for (int k = p_[i]; k < p_[i + 1]; ++k) {
      const Complex xk = x[col_[k]];
      const Split<double> xr = SplitOf(xk.real()), xi = SplitOf(xk.imag());
      for (const auto& [a, s_r, s_i] :
           {std::tuple{re_[k], &s1r, &s1i}, std::tuple{im_[k], &s2r, &s2i}}) {
        if (a == 0.0) continue;
        const Split<double> sa = SplitOf(a);
        const double pr = a * xk.real(), pi = a * xk.imag();
        s_r->Add(-pr, -ProductError(pr, sa, xr));
        s_i->Add(-pi, -ProductError(pi, sa, xi));
      }
    }
    // s2 = -E x: r = s1 + s s2 = s1 + (sigma + j w)(s2r + j s2i).
    const double a = w * s2i.hi, bb = w * s2r.hi;
    s1r.Add(-a, -(ProductError(a, ws, SplitOf(s2i.hi)) + w * s2i.lo));
    s1i.Add(bb, ProductError(bb, ws, SplitOf(s2r.hi)) + w * s2r.lo);
    if (sigma != 0.0) {
      const double cr = sigma * s2r.hi, ci = sigma * s2i.hi;
      s1r.Add(cr, ProductError(cr, ss, SplitOf(s2r.hi)) + sigma * s2r.lo);
      s1i.Add(ci, ProductError(ci, ss, SplitOf(s2i.hi)) + sigma * s2i.lo);
    }
    r[i] = Complex(s1r.Value(), s1i.Value());
  }
}

RefineOutcome RefineSolve(NumericFactor* factor, const PencilRows& rows, Complex s,
                          const double* b_re, const double* b_im, const std::vector<int>& c_nz,
                          const double* c, std::vector<Complex>* xv, std::vector<double>* bufferv,
                          std::vector<Complex>* rv) {
  std::vector<Complex>& x = *xv;
  std::vector<double>& buffer = *bufferv;
  std::vector<Complex>& r = *rv;
  const std::size_t un = x.size();
  const int n = static_cast<int>(un);
  r.resize(un);
  RefineOutcome outcome;
  RefineControl control;
  double value = std::abs(CompensatedDot(c_nz, c, x.data()));
  for (;;) {
    rows.Residual(s, x.data(), b_re, b_im, r.data());
    for (std::size_t i = 0; i < un; ++i) {
      buffer[2 * i] = r[i].real();
      buffer[2 * i + 1] = r[i].imag();
    }
    factor->Solve(&buffer, n);
    Complex dg(0.0, 0.0), g(0.0, 0.0);
    for (const int i : c_nz) {
      const auto k = static_cast<std::size_t>(i);
      dg += c[i] * Complex(buffer[2 * k], buffer[2 * k + 1]);
      g += c[i] * x[k];
    }
    if (control.Within(std::abs(dg), value, &outcome)) {
      for (std::size_t i = 0; i < un; ++i) x[i] += Complex(buffer[2 * i], buffer[2 * i + 1]);
      break;
    }
    double dnorm = 0.0, xnorm = 0.0;
    for (std::size_t i = 0; i < un; ++i) {
      dnorm = std::max({dnorm, std::abs(buffer[2 * i]), std::abs(buffer[2 * i + 1])});
      xnorm = std::max({xnorm, std::abs(x[i].real()), std::abs(x[i].imag())});
    }
    const double normwise = dnorm == 0.0 ? 0.0 : dnorm / xnorm;
    const RefineControl::Next next = control.Step(std::abs(dg), value, normwise, &outcome);
    if (next == RefineControl::Next::kStop) break;
    for (std::size_t i = 0; i < un; ++i) x[i] += Complex(buffer[2 * i], buffer[2 * i + 1]);
    value = std::abs(g + dg);
    if (next == RefineControl::Next::kApplyAndStop) break;
  }
  return outcome;
}

Complex CompensatedDot(const std::vector<int>& nz, const double* c, const Complex* x) {
  Accumulator<double> ar{0.0, 0.0}, ai{0.0, 0.0};
  for (const int j : nz) {
    const Split<double> sc = SplitOf(c[j]);
    const double pr = c[j] * x[j].real(), pi = c[j] * x[j].imag();
    ar.Add(pr, ProductError(pr, sc, SplitOf(x[j].real())));
    ai.Add(pi, ProductError(pi, sc, SplitOf(x[j].imag())));
  }
  return {ar.Value(), ai.Value()};
}

}  // namespace locus::detail
