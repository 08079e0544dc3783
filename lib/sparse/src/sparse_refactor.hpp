// The numeric LU of the pencil jwE - A with a fixed pattern and fixed pivots (library-internal,
// for the frequency response, sparse_response.cpp).
//
// KLU (klu_z_factor, analysed without block triangular form: one block) chooses the pivots at
// some frequency: row permutation P (partial pivoting on the row-scaled matrix, KLU's tol = 1),
// column permutation Q (AMD) and with them the patterns of L and U. Capture() takes those;
// Factor(w) then computes P M Q = L U for M = jwE - A by a left-looking sparse LU on that
// pattern: per column j, x = (P M Q)(:, j) scattered into a dense work vector, x -= L(:, k) x_k
// for the rows k of U(:, j) in ascending order, U(:, j) = x at those rows, L(:, j) = x / u_jj.
// No pivot search, no symbolic work, no allocation; KLU's row scaling; complex arithmetic is
// spelled out in real parts (std::complex's product checks its result for NaN).
//
// Factor(w, check) accepts the kept pivots only while they are a threshold partial pivoting of
// the row-scaled matrix at w: every multiplier |l_ij| <= 1 / tol::kRefactorPivotThreshold (row
// scaling r_i = max_j |m_ij|, KLU's scale = 2, divided into the entries as KLU does). The element
// growth is then bounded as for KLU's own threshold pivoting and the solve is backward stable;
// else it returns kPivotsChanged and the caller factors afresh. (Requiring KLU's exact
// partial-pivoting choice instead fails at nearly every frequency of the mass chain: its
// candidates tie to 1e-6 and swap as w moves, and inside the band of its modes the Schur
// complements pass through zero.)
#pragma once

#include <klu.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus::detail {

class PivotedLu {
 public:
  enum class Status { kFactored, kPivotsChanged, kSingular };

  /// Takes P, Q and the patterns of L and U from `numeric` (of the matrix with the pattern
  /// `ap`/`ai`, `nnz` slots; `re`/`im` are the pencil's real and imaginary parts per slot: the
  /// entry at slot k is re[k] + j w im[k]). False when KLU's factor has more than one block or
  /// cannot be extracted.
  bool Capture(const int* ap, const int* ai, const double* re, const double* im,
               klu_symbolic* symbolic, klu_numeric* numeric, klu_common* common) {
    valid_ = false;
    if (symbolic->nblocks != 1 || numeric->nzoff != 0) return false;
    const int n = symbolic->n;
    n_ = n;
    std::vector<int> lp(static_cast<std::size_t>(n) + 1), up(static_cast<std::size_t>(n) + 1);
    std::vector<int> li(static_cast<std::size_t>(numeric->lnz));
    std::vector<int> ui(static_cast<std::size_t>(numeric->unz));
    p_.resize(static_cast<std::size_t>(n));
    q_.resize(static_cast<std::size_t>(n));
    // klu_z_extract fills the patterns of L and U only when their values are asked for too.
    std::vector<double> lx(li.size()), lz(li.size()), ux(ui.size()), uz(ui.size());
    if (klu_z_extract(numeric, symbolic, lp.data(), li.data(), lx.data(), lz.data(), up.data(),
                      ui.data(), ux.data(), uz.data(), nullptr, nullptr, nullptr, nullptr,
                      p_.data(), q_.data(), nullptr, nullptr, common) != 1) {
      return false;
    }
    // L without its unit diagonal; U's rows ascending, without the diagonal.
    lp_.assign(static_cast<std::size_t>(n) + 1, 0);
    up_.assign(static_cast<std::size_t>(n) + 1, 0);
    li_.clear();
    ui_.clear();
    li_.reserve(li.size());
    ui_.reserve(ui.size());
    for (int j = 0; j < n; ++j) {
      for (int k = lp[j]; k < lp[j + 1]; ++k) {
        if (li[k] != j) li_.push_back(li[k]);
      }
      lp_[j + 1] = static_cast<int>(li_.size());
      const std::size_t first = ui_.size();
      for (int k = up[j]; k < up[j + 1]; ++k) {
        if (ui[k] != j) ui_.push_back(ui[k]);
      }
      std::sort(ui_.begin() + static_cast<std::ptrdiff_t>(first), ui_.end());
      up_[j + 1] = static_cast<int>(ui_.size());
    }
    lx_.resize(li_.size());
    ux_.resize(ui_.size());
    inv_u_.resize(static_cast<std::size_t>(n));
    x_.assign(static_cast<std::size_t>(n), Complex(0.0, 0.0));
    // The matrix's columns in the order Q, rows in the order P, with their values.
    std::vector<int> pinv(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) pinv[p_[i]] = i;
    ap_.assign(static_cast<std::size_t>(n) + 1, 0);
    rows_.clear();
    re_.clear();
    im_.clear();
    for (int j = 0; j < n; ++j) {
      const int c = q_[j];
      for (int k = ap[c]; k < ap[c + 1]; ++k) {
        rows_.push_back(pinv[ai[k]]);
        re_.push_back(re[k]);
        im_.push_back(im[k]);
      }
      ap_[j + 1] = static_cast<int>(rows_.size());
    }
    scale_.assign(static_cast<std::size_t>(n), 0.0);
    long updates = 0;
    for (int j = 0; j < n; ++j) {
      for (int t = up_[j]; t < up_[j + 1]; ++t) updates += lp_[ui_[t] + 1] - lp_[ui_[t]];
    }
    const long lnz = static_cast<long>(li_.size()), unz = static_cast<long>(ui_.size());
    const long anz = static_cast<long>(rows_.size());
    // factor: updates, L and its test, M, 1 / u_jj; solve
    flops_ = 8 * updates + (6 + 3) * lnz + 5 * anz + 4 * n + 8 * (lnz + unz) + 7 * n;
    valid_ = true;
    return true;
  }
  bool Valid() const { return valid_; }
  void Invalidate() { valid_ = false; }
  /// Nonzeros of L + U as KLU counts them (lnz + unz: both diagonals, L's unit one included).
  long Nonzeros() const {
    return valid_ ? static_cast<long>(li_.size() + ui_.size()) + 2L * n_ : 0;
  }
  /// Real floating-point operations of one checked Factor and one Solve: 8 per complex
  /// multiply-add (the updates x -= l u of the factorization, both triangular solves), 6 per
  /// complex product (l = x / u_jj by the reciprocal, the diagonal of the solve), 5 per
  /// multiplier tested (|l|^2), 5 per entry of M (w Im m, its modulus, the division by r_i; a
  /// square root or division counted as one) and 4 per reciprocal of a pivot.
  long Flops() const { return flops_; }

  /// Pivot threshold of Factor's check (tol::kRefactorPivotThreshold unless set).
  void SetThreshold(double threshold) { threshold_ = threshold; }

  /// P R (jwE - A) Q = L U with the captured pivots, R = diag(1 / r_i), r_i = max_j |m_ij|. With
  /// `check`, kPivotsChanged when a multiplier exceeds |l_ij| > 1 / threshold; kSingular at a
  /// zero or non-finite pivot or an empty row (kPivotsChanged with `check`). The work vector is
  /// left zero either way.
  Status Factor(double w, bool check) {
    const int n = n_;
    Complex* x = x_.data();
    // Row scale factors r_i = max_j |m_ij| (KLU's scale = 2), divided into the entries as KLU
    // does: dividing (not multiplying by 1 / r_i) keeps an entry equal to r_i exactly 1 and the
    // exact relations between a row's entries (the free chain's stiffness rows sum to zero);
    // multiplying by the reciprocal instead cost the stiff chain of the README 2 to 3 digits at
    // 0.1 .. 0.4 rad/s.
    std::fill(scale_.begin(), scale_.end(), 0.0);
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const double a = re_[k], b = w * im_[k];
      const double m = b == 0.0 ? std::abs(a) : std::sqrt(a * a + b * b);
      double& s = scale_[static_cast<std::size_t>(rows_[k])];
      s = std::max(s, m);
    }
    for (const double s : scale_) {
      if (!(s > 0.0) || !std::isfinite(s)) {
        return check ? Status::kPivotsChanged : Status::kSingular;
      }
    }
    // Squared magnitudes are compared: |l_ij|^2 <= 1 / threshold^2.
    const double keep = 1.0 / (threshold_ * threshold_);
    for (int j = 0; j < n; ++j) {
      for (int k = ap_[j]; k < ap_[j + 1]; ++k) {
        const double r = scale_[static_cast<std::size_t>(rows_[k])];
        x[rows_[k]] = Complex(re_[k] / r, w * im_[k] / r);
      }
      for (int t = up_[j]; t < up_[j + 1]; ++t) {
        const int k = ui_[t];
        const double ur = x[k].real(), uim = x[k].imag();
        ux_[t] = x[k];
        x[k] = 0.0;
        if (ur == 0.0 && uim == 0.0) continue;
        for (int r = lp_[k]; r < lp_[k + 1]; ++r) {
          const double lr = lx_[r].real(), lim = lx_[r].imag();
          Complex& d = x[li_[r]];
          d = Complex(d.real() - (lr * ur - lim * uim), d.imag() - (lr * uim + lim * ur));
        }
      }
      const Complex pivot = x[j];
      x[j] = 0.0;
      const double pr = pivot.real(), pim = pivot.imag();
      // 1 / pivot = conj(pivot) / |pivot|^2, one division; scaled first where |pivot|^2 would
      // underflow or overflow.
      double ir = 0.0, ii = 0.0;
      const double norm2 = pr * pr + pim * pim;
      if (norm2 > 1e-280 && norm2 < 1e280) {
        const double d = 1.0 / norm2;
        ir = pr * d;
        ii = -pim * d;
      } else {
        const double big = std::max(std::abs(pr), std::abs(pim));
        if (!(big > 0.0) || !std::isfinite(big)) {
          for (int r = lp_[j]; r < lp_[j + 1]; ++r) x[li_[r]] = 0.0;
          return check ? Status::kPivotsChanged : Status::kSingular;
        }
        const double sr = pr / big, si = pim / big;
        const double norm = big * (sr * sr + si * si);
        ir = sr / norm;
        ii = -si / norm;
      }
      inv_u_[static_cast<std::size_t>(j)] = Complex(ir, ii);
      // L(:, j) = x / pivot; with `check`, the scaled bound above.
      bool poor = false;
      for (int r = lp_[j]; r < lp_[j + 1]; ++r) {
        const int i = li_[r];
        const Complex v = x[i];
        const double lr = v.real() * ir - v.imag() * ii, lim = v.real() * ii + v.imag() * ir;
        lx_[r] = Complex(lr, lim);
        x[i] = 0.0;
        poor = poor || lr * lr + lim * lim > keep;
      }
      if (check && poor) return Status::kPivotsChanged;
    }
    return Status::kFactored;
  }

  /// out := M^-1 b = Q U^-1 L^-1 P R b for the last kFactored (b real, out complex, size n).
  void Solve(const double* b, Complex* out) {
    const int n = n_;
    Complex* y = x_.data();
    for (int i = 0; i < n; ++i) y[i] = Complex(b[p_[i]] / scale_[static_cast<std::size_t>(i)], 0.0);
    for (int j = 0; j < n; ++j) {
      const double vr = y[j].real(), vi = y[j].imag();
      if (vr == 0.0 && vi == 0.0) continue;
      for (int r = lp_[j]; r < lp_[j + 1]; ++r) {
        const double lr = lx_[r].real(), li = lx_[r].imag();
        Complex& d = y[li_[r]];
        d = Complex(d.real() - (lr * vr - li * vi), d.imag() - (lr * vi + li * vr));
      }
    }
    // U is stored by columns: column-oriented back substitution.
    for (int j = n - 1; j >= 0; --j) {
      const double ir = inv_u_[static_cast<std::size_t>(j)].real();
      const double ii = inv_u_[static_cast<std::size_t>(j)].imag();
      const double vr = y[j].real() * ir - y[j].imag() * ii;
      const double vi = y[j].real() * ii + y[j].imag() * ir;
      y[j] = Complex(vr, vi);
      if (vr == 0.0 && vi == 0.0) continue;
      for (int t = up_[j]; t < up_[j + 1]; ++t) {
        const double ur = ux_[t].real(), ui = ux_[t].imag();
        Complex& d = y[ui_[t]];
        d = Complex(d.real() - (ur * vr - ui * vi), d.imag() - (ur * vi + ui * vr));
      }
    }
    for (int j = 0; j < n; ++j) {
      out[q_[j]] = y[j];
      y[j] = 0.0;  // the work vector stays zero between calls
    }
  }

 private:
  bool valid_ = false;
  int n_ = 0;
  long flops_ = 0;
  std::vector<int> p_, q_, lp_, li_, up_, ui_, ap_, rows_;
  double threshold_ = tol::kRefactorPivotThreshold;
  std::vector<double> re_, im_;
  std::vector<double> scale_;  // r_i of the last Factor, rows in the order P
  std::vector<Complex> lx_, ux_, inv_u_, x_;
};

}  // namespace locus::detail
