// Mixed-precision iterative refinement of the sparse frequency response (library-internal):
// the factorization of j w E - A stays in double; the residual r = b - (j w E - A) x is
// computed from the pencil's own entries in double-double (double_double.hpp) and the
// correction solved with the same factors, until the estimated relative error of G = c^T x
// (RefineControl) is at most tol::kSparseRefineTolerance. The lanes of the refactorization:
// PivotedLu::Refine (sparse_refactor.hpp); KLU's factorization (a fresh one, or a fallback):
// PencilRows here and the loop in sparse_response.cpp. Both use RefineControl for the decisions, so
// that they stop on the same rule.
//
// Why it converges, and to what: with the LU's backward error, every solve is accurate to
// about rho = cond(j w E - A) u (u = 2^-53); each step multiplies the error of x by about rho
// (it converges while rho < 1, stopped as soon as a step contracts by less than
// tol::kSparseRefineContraction), and the residual, exact to about n u^2 |j w E - A| |x|, lets
// the error go down to about u (plus n u^2 cond). On the README's stiff free chain rho is
// about 2.5e-4 at 0.01 rad/s (README.md, "Accuracy of sparse responses").
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus::detail {

/// What the refinement of one frequency gave.
struct RefineOutcome {
  /// The estimated relative error of the value returned: the last correction of G applied,
  /// |c^T d| / |c^T x|, times the contraction observed (RefineControl). +inf when the first
  /// residual or correction was not finite.
  double estimate = std::numeric_limits<double>::infinity();
  int steps = 0;           ///< residuals computed
  bool converged = false;  ///< estimate <= tol::kSparseRefineTolerance
};

/// The stopping rule, one frequency at a time. Step() after each correction d is solved, with
/// |c^T d|, |c^T x| (x before d) and ||d|| / ||x|| (max norms); it says whether to apply d
/// (x += d) and whether to go on. Each step multiplies the error by the contraction
/// rho = cond u; the error left after applying d is about rho |c^T d|. rho is estimated as the
/// larger of the two relative corrections (of G and of x, normwise) at the first step (the
/// first solve's error is that of the LU, about rho, in the direction that dominates x) and as
/// the larger of the two ratios of successive corrections after; the estimate is rho times the
/// relative correction of G, and refinement stops once it is at most
/// tol::kSparseRefineTolerance, or when a step contracts by less than
/// tol::kSparseRefineContraction (not converged), or after tol::kSparseRefineMaxSteps.
class RefineControl {
 public:
  enum class Next { kApplyAndStop, kApplyAndContinue, kStop };
  /// Defined in sparse_refine.cpp (compiled for the baseline processor; also called from the
  /// FMA-compiled sparse_refine_fma.cpp, which must not hold its own copy).
  Next Step(double correction, double value, double normwise, RefineOutcome* out);
  /// Before d is known: when the correction of G alone is within the tolerance relative to G,
  /// stop with it as the estimate (it bounds rho times itself for any rho <= 1), count the
  /// step and return true (the caller adds the correction to G; x stays); else false, and
  /// Step() follows once d is solved.
  bool Within(double correction, double value, RefineOutcome* out);

 private:
  double last_rel_ = 0.0, last_normwise_ = 0.0;
};

/// The pencil j w E - A row by row, for the residuals of KLU's solves (complex x, one frequency).
class PencilRows {
 public:
  /// From the column-compressed pencil pattern Z = -A + j E (sparse_klu.hpp).
  explicit PencilRows(const Eigen::SparseMatrix<Complex>& pattern);
  /// r = b - (j w E - A) x in double-double, rounded to double (n entries each).
  void Residual(double w, const Complex* x, const double* b, Complex* r) const;
  /// r = b - (s E - A) x likewise, at a complex s (the same values as Residual(Im s) when
  /// Re s = 0), b = b_re + j b_im (b_im null: real b).
  void Residual(Complex s, const Complex* x, const double* b_re, const double* b_im,
                Complex* r) const;

 private:
  int n_ = 0;
  std::vector<int> p_, col_;
  std::vector<double> re_, im_;
};

/// sum c_i x_i in double-double over the nonzero c_i (listed in nz), rounded.
Complex CompensatedDot(const std::vector<int>& nz, const double* c, const Complex* x);

class NumericFactor;

/// Refines x (a solve of (s E - A) x = b, b = b_re + j b_im (b_im null: real), with `factor`,
/// n entries) by double-double residuals
/// (`rows`) and corrections solved with `factor`, under RefineControl's rule for G = c^T x (c's
/// nonzeros listed in c_nz). `buffer` (2n doubles) and `r` (n) are scratch. Returns the outcome.
RefineOutcome RefineSolve(NumericFactor* factor, const PencilRows& rows, Complex s,
                          const double* b_re, const double* b_im, const std::vector<int>& c_nz,
                          const double* c, std::vector<Complex>* x, std::vector<double>* buffer,
                          std::vector<Complex>* r);

}  // namespace locus::detail
