// The transfer function c^T (jwE - A)^-1 b of a sparse pencil at several frequencies at once,
// through an LU with fixed pattern and fixed pivots (library-internal, for the frequency
// response, sparse_response.cpp; the kernel is in sparse_refactor.cpp).
//
// KLU (klu_z_factor, analysed without block triangular form: one block) chooses the pivots at
// some frequency: row permutation P (partial pivoting on the row-scaled matrix, KLU's tol = 1),
// column permutation Q (AMD) and with them the patterns of L and U. Capture() takes those and
// lays the factor out as one array of slots, column after column (U's rows ascending, the
// diagonal, L's rows ascending), with every entry of jwE - A mapped to its slot and every update
// of the left-looking LU mapped to the slot it changes. Transfer() then, in one pass over the
// columns of M = R P (jwE - A) Q (R = diag(1 / r_i): KLU's row scaling, see below):
//
//   column j:  v = M(:, j) on its slots; for the rows k of U(:, j), ascending:
//              v -= L(:, k) u_kj (u_kj final when reached); U(:, j) = v above the diagonal,
//              L(:, j) = v / u_jj below;
//              z_j = (c^_j - sum_k u_kj z_k) / u_jj     (U^T z = c^ = Q^T c, forward),
//              y(rows of L(:, j)) -= L(:, j) y_j        (L y = R P b, forward; y_j is final),
//              G += z_j y_j,
//
// so that G = z^T y = c^T Q U^-1 L^-1 R P b = c^T (jwE - A)^-1 b: both triangular solves ride
// on the factorization while its column is in cache, and no solve or output pass follows. No
// pivot search, no symbolic work, no allocation.
//
// Lanes: one Transfer computes kLanes frequencies of a bucket together, lane by lane in the GCC
// and clang vector extension (every +, -, *, / and comparison acts on each lane in that lane's
// own IEEE rounding, no fused multiply-add): a lane's value is what a scalar evaluation of the
// same expressions gives, whatever the other lanes hold, so the value at w depends on w only.
// The LU of one frequency is a chain of dependent operations (each pivot's reciprocal waits for
// the previous column's multipliers); the lanes run kLanes such chains side by side.
//
// Row scaling as KLU's (scale = 2): r_i = max_j |m_ij|, the entries divided by it (dividing,
// not multiplying by 1 / r_i: an entry equal to r_i stays exactly 1 and the exact relations
// between a row's entries stay, such as the free chain's stiffness rows summing to zero;
// multiplying by the reciprocal instead cost the stiff chain of the README 2 to 3 digits at
// 0.1 .. 0.4 rad/s, and factoring unscaled agreed with a fresh factorization to 6.8e-5 instead of
// 3.6e-6 at 0.065 rad/s). |m| is |re| or |w im| where the other part is zero, else
// sqrt(re^2 + (w im)^2) (the largest square of a row first, then one root: the same r_i, with
// the squares of the complex entries only). The scaled entries are written straight into the
// factor's slots (keeping the real entries' quotients from the last frequency, divided again
// only where r_i changed, was slower: one more array of 64 bytes per slot to copy).
//
// Acceptance: the kept pivots are used at w only while they are a threshold partial pivoting
// of the row-scaled matrix at w: every multiplier |l_ij| <= 1 / tol::kRefactorPivotThreshold.
// The element growth is then bounded as for KLU's own threshold pivoting and the solve is
// backward stable; else the lane is refused and the caller factors w afresh; so it is for a zero
// or non-finite pivot or an empty row. (Requiring KLU's exact partial-pivoting choice instead
// fails at nearly every frequency of the mass chain: its candidates tie to 1e-6 and swap as w
// moves, and inside the band of its modes the Schur complements pass through zero.)
#pragma once

#include <klu.h>

#include <memory>
#include <vector>

#include "locus/sparse/sparse_state_space.hpp"
#include "sparse_refine.hpp"

namespace locus::detail {

class PivotedLu {
 public:
  /// Frequencies per Transfer.
  static constexpr int kLanes = 4;

  /// Takes P, Q and the patterns of L and U from `numeric` (of the matrix with the pattern
  /// `ap`/`ai`; `re`/`im` are the pencil's real and imaginary parts per entry: the entry k is
  /// re[k] + j w im[k]), and the input vector b and output vector c (n real entries each). False
  /// when KLU's factor has more than one block or cannot be extracted, or its pattern does not
  /// hold the matrix's.
  bool Capture(const int* ap, const int* ai, const double* re, const double* im, const double* b,
               const double* c, klu_symbolic* symbolic, klu_numeric* numeric, klu_common* common);
  bool Valid() const { return valid_; }
  void Invalidate() { valid_ = false; }
  /// Nonzeros of L + U as KLU counts them (lnz + unz: both diagonals, L's unit one included).
  long Nonzeros() const { return valid_ ? nonzeros_ : 0; }
  /// Real floating-point operations per frequency of Transfer (counted in Capture, for rows
  /// whose scale r_i did not change; comparisons not counted, a division counted as one).
  long Flops() const { return flops_; }

  /// g[l] = c^T (j w[l] E - A)^-1 b with the captured pivots for l < count (1 <= count <=
  /// kLanes), ok[l] false (g[l] undefined) where the lane is refused (see the header comment).
  void Transfer(const double* w, int count, Complex* g, bool* ok);

  /// Mixed-precision iterative refinement of the lanes of the last Transfer (the same w and
  /// count; sparse_refine_lanes.hpp): for the lanes l with want[l], x = U^-1 y from the factors,
  /// the row scales and y that Transfer leaves (1 / u_jj in the diagonal's slots), then up to
  /// tol::kSparseRefineMaxSteps times the residual r = b - (j w E - A) x in double-double (the
  /// pencil's own entries), fused with the forward solve t = L^-1 R r and z^T t, and where
  /// needed d = U^-1 t and x += d, until RefineControl (sparse_refine.hpp) says the estimated
  /// error of c^T x is within tol::kSparseRefineTolerance. g[l] := c^T x (double-double dot,
  /// plus a last z^T t) and the lane's outcome in lane[l]. Overwrites y.
  void Refine(const double* w, int count, const bool* want, Complex* g, RefineOutcome* lane);

  /// The arrays of the kernel (sparse_refactor.cpp): 64-byte blocks, and an array of them
  /// whose contents are undefined until written (no initialization pass).
  struct alignas(64) Block {
    double d[8];
  };
  class Scratch {
   public:
    void Reserve(std::size_t count) {
      if (count > size_) {
        data_ = std::make_unique_for_overwrite<Block[]>(count);
        size_ = count;
      }
    }
    Block* Data() { return data_.get(); }

   private:
    std::unique_ptr<Block[]> data_;
    std::size_t size_ = 0;
  };

 private:
  bool valid_ = false;
  int n_ = 0;
  long nonzeros_ = 0, flops_ = 0;
  // Slots of the factor, column by column: colp_[j] .. diag_[j] - 1 U's rows, diag_[j] the
  // diagonal, .. colp_[j + 1] - 1 L's rows (rows in the order P); tgt_ the target slot of every
  // update, in the order of the factorization.
  std::vector<int> colp_, diag_, row_, tgt_;
  std::vector<int> fill_;  // the slots that hold no entry of jwE - A
  // The pencil's entries by row (rows in the order P): real (im = 0; with real_max_ the largest
  // |re| of a row), imaginary (re = 0) and complex ones, their slots and values.
  std::vector<int> real_p_, real_slot_, imag_p_, imag_slot_, both_p_, both_slot_;
  std::vector<double> real_re_, real_max_, imag_im_, both_re_, both_im_;
  std::vector<double> pb_, qc_;  // b in the order P, c in the order Q
  // For the residuals of Refine: each entry's column (in the order Q) and the splits of its
  // values (double_double.hpp), in the order of the lists above; c's nonzeros (order Q).
  std::vector<int> real_col_, imag_col_, both_col_, qc_nz_;
  std::vector<double> real_hi_, real_lo_, imag_hi_, imag_lo_;
  std::vector<double> both_re_hi_, both_re_lo_, both_im_hi_, both_im_lo_;
  // kLanes complex values per slot (the row-scaled matrix, then the factor, with 1 / u_jj in
  // the diagonal's slot) and per row (y, z); per row the lanes' scales r_i (kept by Transfer
  // for Refine); the splits of the iterate x (which Refine keeps in y) and its residual /
  // correction.
  Scratch v_, y_, z_, scale_, xs_, r_;
};

}  // namespace locus::detail
