// PivotedLu (sparse_refactor.hpp): the capture of KLU's pivots and patterns, and the kernel that
// factors and solves kLanes frequencies at once.
#include "sparse_refactor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "double_double.hpp"
#include "locus/core/detail/vector_math.hpp"
#include "locus/sparse/tolerances.hpp"
#include "sparse_lanes.hpp"

namespace locus::detail {

namespace {

using namespace lanes;  // NOLINT: the kernel's lane types

// The captured pattern and arrays, for the kernel.
struct Pattern {
  int n;
  const int *colp, *diag, *row, *tgt;
  const int *real_p, *real_slot, *imag_p, *imag_slot, *both_p, *both_slot;
  const double *real_re, *real_max, *imag_im, *both_re, *both_im, *pb, *qc;
  const int* fill;
  int fills;
  C *v, *y, *z;
  R* scale;  // per row, the lanes' r_i (for Refine)
};

// Lane loops: for every group h (unrolled by the compiler).
#define LOCUS_LANES for (int h = 0; h < kGroups; ++h)

// The row-scaled matrix M on the factor's slots (v; fill slots zero), and y = R P b. Lanes with an
// empty row or a scale outside the doubles are set in *bad.
[[gnu::always_inline]] inline void Scale(const Pattern& s, const R& w, B* bad) {
  const V zero = {};
  const double huge = std::numeric_limits<double>::max();
  for (int f = 0; f < s.fills; ++f) {
    LOCUS_LANES s.v[s.fill[f]].re[h] = s.v[s.fill[f]].im[h] = zero;
  }
  for (int i = 0; i < s.n; ++i) {
    R r, big;
    B root;
    LOCUS_LANES {
      r.x[h] = zero + s.real_max[i];
      big.x[h] = zero;
    }
    for (int c = s.imag_p[i]; c < s.imag_p[i + 1]; ++c) {
      LOCUS_LANES {
        const V b = w.x[h] * s.imag_im[c];
        const V a = b < 0.0 ? -b : b;
        r.x[h] = a > r.x[h] ? a : r.x[h];
      }
    }
    for (int c = s.both_p[i]; c < s.both_p[i + 1]; ++c) {
      LOCUS_LANES {
        const V a = zero + s.both_re[c], b = w.x[h] * s.both_im[c];
        const V m2 = a * a + b * b;
        big.x[h] = m2 > big.x[h] ? m2 : big.x[h];
      }
    }
    LOCUS_LANES root.x[h] = big.x[h] > r.x[h] * r.x[h];
    if (Any(root)) {
      LOCUS_LANES {
        for (int l = 0; l < kWidth; ++l) {
          if (root.x[h][l] != 0) r.x[h][l] = std::sqrt(big.x[h][l]);
        }
      }
    }
    LOCUS_LANES bad->x[h] |= ~(r.x[h] > 0.0) | ~(r.x[h] <= huge);
    s.scale[i] = r;
    for (int c = s.real_p[i]; c < s.real_p[i + 1]; ++c) {
      C& m = s.v[s.real_slot[c]];
      LOCUS_LANES {
        m.re[h] = s.real_re[c] / r.x[h];
        m.im[h] = zero;
      }
    }
    for (int c = s.imag_p[i]; c < s.imag_p[i + 1]; ++c) {
      C& m = s.v[s.imag_slot[c]];
      LOCUS_LANES {
        m.re[h] = zero;
        m.im[h] = w.x[h] * s.imag_im[c] / r.x[h];
      }
    }
    for (int c = s.both_p[i]; c < s.both_p[i + 1]; ++c) {
      C& m = s.v[s.both_slot[c]];
      LOCUS_LANES {
        m.re[h] = s.both_re[c] / r.x[h];
        m.im[h] = w.x[h] * s.both_im[c] / r.x[h];
      }
    }
    LOCUS_LANES {
      s.y[i].re[h] = s.pb[i] / r.x[h];
      s.y[i].im[h] = zero;
    }
  }
}

// The factorization with both solves (sparse_refactor.hpp), G in *g; lanes whose multipliers
// exceed the threshold or whose pivot is zero or not finite are set in *bad. Stops once every
// lane is bad.
[[gnu::always_inline]] inline void Factor(const Pattern& s, C* g, B* bad) {
  const V zero = {};
  // |l_ij|^2 <= 1 / threshold^2.
  const double keep = 1.0 / (tol::kRefactorPivotThreshold * tol::kRefactorPivotThreshold);
  const int* row = s.row;
  const int* colp = s.colp;
  const int* diag = s.diag;
  const int* tgt = s.tgt;
  C* v = s.v;
  C* y = s.y;
  C* z = s.z;
  LOCUS_LANES g->re[h] = g->im[h] = zero;
  for (int j = 0; j < s.n; ++j) {
    C acc;  // c^_j - sum_k u_kj z_k
    LOCUS_LANES {
      acc.re[h] = zero + s.qc[j];
      acc.im[h] = zero;
    }
    for (int t = colp[j]; t < diag[j]; ++t) {
      const int k = row[t];
      const C& u = v[t];
      LOCUS_LANES {
        acc.re[h] -= u.re[h] * z[k].re[h] - u.im[h] * z[k].im[h];
        acc.im[h] -= u.re[h] * z[k].im[h] + u.im[h] * z[k].re[h];
      }
      for (int r = diag[k] + 1; r < colp[k + 1]; ++r) {
        const C& l = v[r];
        C& d = v[*tgt++];
        LOCUS_LANES {
          d.re[h] = d.re[h] - (l.re[h] * u.re[h] - l.im[h] * u.im[h]);
          d.im[h] = d.im[h] - (l.re[h] * u.im[h] + l.im[h] * u.re[h]);
        }
      }
    }
    // 1 / pivot = conj(pivot) / |pivot|^2, one division; lane by lane scaled first where
    // |pivot|^2 would underflow or overflow.
    const C& p = v[diag[j]];
    C inv;
    B slow;
    LOCUS_LANES {
      const V norm2 = p.re[h] * p.re[h] + p.im[h] * p.im[h];
      const V d = 1.0 / norm2;
      inv.re[h] = p.re[h] * d;
      inv.im[h] = -p.im[h] * d;
      slow.x[h] = ~(norm2 > 1e-280) | ~(norm2 < 1e280);
    }
    if (Any(slow)) {
      LOCUS_LANES {
        for (int l = 0; l < kWidth; ++l) {
          if (slow.x[h][l] == 0) continue;
          const double pr = p.re[h][l], pim = p.im[h][l];
          const double top = std::max(std::abs(pr), std::abs(pim));
          if (!(top > 0.0) || !std::isfinite(top)) {
            bad->x[h][l] = -1;
            inv.re[h][l] = inv.im[h][l] = 0.0;
            continue;
          }
          const double sr = pr / top, si = pim / top;
          const double norm = top * (sr * sr + si * si);
          inv.re[h][l] = sr / norm;
          inv.im[h][l] = -si / norm;
        }
      }
    }
    // 1 / u_jj into the diagonal's slot (the pivot is not read again), for Refine's back
    // substitution.
    v[diag[j]] = inv;
    const C& yj = y[j];
    LOCUS_LANES {
      const V vr = acc.re[h] * inv.re[h] - acc.im[h] * inv.im[h];
      const V vi = acc.re[h] * inv.im[h] + acc.im[h] * inv.re[h];
      z[j].re[h] = vr;
      z[j].im[h] = vi;
      g->re[h] += vr * yj.re[h] - vi * yj.im[h];
      g->im[h] += vr * yj.im[h] + vi * yj.re[h];
    }
    // L(:, j) = v / pivot, its bound, and the forward solve's update of y.
    B poor;
    LOCUS_LANES poor.x[h] = Mask{};
    for (int r = diag[j] + 1; r < colp[j + 1]; ++r) {
      C& l = v[r];
      C& d = y[row[r]];
      LOCUS_LANES {
        const V xr = l.re[h], xi = l.im[h];
        const V lr = xr * inv.re[h] - xi * inv.im[h], li = xr * inv.im[h] + xi * inv.re[h];
        l.re[h] = lr;
        l.im[h] = li;
        poor.x[h] |= ~(lr * lr + li * li <= keep);
        d.re[h] = d.re[h] - (lr * yj.re[h] - li * yj.im[h]);
        d.im[h] = d.im[h] - (lr * yj.im[h] + li * yj.re[h]);
      }
    }
    LOCUS_LANES bad->x[h] |= poor.x[h];
    // Every 64 columns: stop once every lane is refused.
    if ((j & 63) == 63 && All(*bad)) break;
  }
}

#undef LOCUS_LANES

// Both passes; g and ok per lane. Compiled for AVX2 and for the baseline (the same values: no
// fused multiply-add in either).
LOCUS_AVX2_CLONES void Run(const Pattern& s, const double* w, double* g_re, double* g_im,
                           bool* ok) {
  R wl;
  for (int l = 0; l < kLanes; ++l) wl.x[l / kWidth][l % kWidth] = w[l];
  B bad;
  for (int h = 0; h < kGroups; ++h) bad.x[h] = Mask{};
  Scale(s, wl, &bad);
  C g;
  Factor(s, &g, &bad);
  for (int l = 0; l < kLanes; ++l) {
    g_re[l] = g.re[l / kWidth][l % kWidth];
    g_im[l] = g.im[l / kWidth][l % kWidth];
    ok[l] = bad.x[l / kWidth][l % kWidth] == 0;
  }
}

}  // namespace

bool PivotedLu::Capture(const int* ap, const int* ai, const double* re, const double* im,
                        const double* b, const double* c, klu_symbolic* symbolic,
                        klu_numeric* numeric, klu_common* common) {
  valid_ = false;
  if (symbolic->nblocks != 1 || numeric->nzoff != 0) return false;
  const int n = symbolic->n;
  const auto un = static_cast<std::size_t>(n);
  n_ = n;
  std::vector<int> lp(un + 1), up(un + 1), p(un), q(un);
  std::vector<int> li(static_cast<std::size_t>(numeric->lnz));
  std::vector<int> ui(static_cast<std::size_t>(numeric->unz));
  // klu_z_extract fills the patterns of L and U only when their values are asked for too.
  std::vector<double> lx(li.size()), lz(li.size()), ux(ui.size()), uz(ui.size());
  if (klu_z_extract(numeric, symbolic, lp.data(), li.data(), lx.data(), lz.data(), up.data(),
                    ui.data(), ux.data(), uz.data(), nullptr, nullptr, nullptr, nullptr, p.data(),
                    q.data(), nullptr, nullptr, common) != 1) {
    return false;
  }
  nonzeros_ = static_cast<long>(li.size() + ui.size());
  // Slots, column by column: U's rows ascending (without the diagonal), the diagonal, L's rows
  // ascending (without L's unit diagonal).
  colp_.assign(un + 1, 0);
  diag_.assign(un, 0);
  row_.clear();
  row_.reserve(li.size() + ui.size() - un);
  for (int j = 0; j < n; ++j) {
    const std::size_t first = row_.size();
    for (int k = up[j]; k < up[j + 1]; ++k) {
      if (ui[k] != j) row_.push_back(ui[k]);
    }
    std::sort(row_.begin() + static_cast<std::ptrdiff_t>(first), row_.end());
    diag_[j] = static_cast<int>(row_.size());
    row_.push_back(j);
    const std::size_t lower = row_.size();
    for (int k = lp[j]; k < lp[j + 1]; ++k) {
      if (li[k] != j) row_.push_back(li[k]);
    }
    std::sort(row_.begin() + static_cast<std::ptrdiff_t>(lower), row_.end());
    colp_[j + 1] = static_cast<int>(row_.size());
  }
  const std::size_t slots = row_.size();
  std::vector<double> slot_re(slots, 0.0), slot_im(slots, 0.0);
  tgt_.clear();
  // pos[i]: the slot of row i in the current column (-1: none).
  std::vector<int> pinv(un), pos(un, -1);
  for (int i = 0; i < n; ++i) pinv[p[i]] = i;
  long lnz_off = 0, unz_off = 0;
  for (int j = 0; j < n; ++j) {
    for (int t = colp_[j]; t < colp_[j + 1]; ++t) pos[row_[t]] = t;
    const int col = q[j];
    for (int k = ap[col]; k < ap[col + 1]; ++k) {
      const int t = pos[pinv[ai[k]]];
      if (t < 0) return false;
      slot_re[t] = re[k];
      slot_im[t] = im[k];
    }
    for (int t = colp_[j]; t < diag_[j]; ++t) {
      const int k = row_[t];
      for (int r = diag_[k] + 1; r < colp_[k + 1]; ++r) {
        const int target = pos[row_[r]];
        if (target < 0) return false;
        tgt_.push_back(target);
      }
    }
    for (int t = colp_[j]; t < colp_[j + 1]; ++t) pos[row_[t]] = -1;
    unz_off += diag_[j] - colp_[j];
    lnz_off += colp_[j + 1] - diag_[j] - 1;
  }
  // Row by row (rows in the order P): the largest |re| of the entries without an imaginary part
  // (fixed for all w), the slots of those entries, of the imaginary ones and of the complex ones
  // with their values.
  real_max_.assign(un, 0.0);
  std::vector<int> row_count(un + 1, 0), by_row(slots);
  for (std::size_t t = 0; t < slots; ++t) ++row_count[static_cast<std::size_t>(row_[t]) + 1];
  for (std::size_t i = 0; i < un; ++i) row_count[i + 1] += row_count[i];
  for (std::size_t t = 0; t < slots; ++t) by_row[row_count[row_[t]]++] = static_cast<int>(t);
  real_p_.assign(un + 1, 0);
  imag_p_.assign(un + 1, 0);
  both_p_.assign(un + 1, 0);
  for (auto* list : {&real_slot_, &imag_slot_, &both_slot_}) list->clear();
  for (auto* list : {&real_re_, &imag_im_, &both_re_, &both_im_}) list->clear();
  fill_.clear();
  std::size_t t0 = 0;
  for (int i = 0; i < n; ++i) {
    // by_row[t0 .. row_count[i]) are row i's slots (row_count now holds each row's end).
    for (; t0 < static_cast<std::size_t>(row_count[i]); ++t0) {
      const int t = by_row[t0];
      const double a = slot_re[t], bi = slot_im[t];
      if (bi == 0.0 && a != 0.0) {
        real_slot_.push_back(t);
        real_re_.push_back(a);
        real_max_[i] = std::max(real_max_[i], std::abs(a));
      } else if (a == 0.0 && bi != 0.0) {
        imag_slot_.push_back(t);
        imag_im_.push_back(bi);
      } else if (a == 0.0 && bi == 0.0) {
        fill_.push_back(t);
      } else {
        both_slot_.push_back(t);
        both_re_.push_back(a);
        both_im_.push_back(bi);
      }
    }
    real_p_[i + 1] = static_cast<int>(real_slot_.size());
    imag_p_[i + 1] = static_cast<int>(imag_slot_.size());
    both_p_[i + 1] = static_cast<int>(both_slot_.size());
  }
  pb_.resize(un);
  qc_.resize(un);
  for (int i = 0; i < n; ++i) {
    pb_[i] = b[p[i]];
    qc_[i] = c[q[i]];
  }
  // Written before they are read: kept from the last Capture when large enough.
  v_.Reserve(BlocksFor<C>(slots));
  y_.Reserve(BlocksFor<C>(un));
  z_.Reserve(BlocksFor<C>(un));
  scale_.Reserve(BlocksFor<R>(un));
  // For Refine: each entry's column and the splits of its values; c's nonzeros.
  std::vector<int> col_of(slots);
  for (int j = 0; j < n; ++j) {
    for (int t = colp_[j]; t < colp_[j + 1]; ++t) col_of[static_cast<std::size_t>(t)] = j;
  }
  const auto columns = [&](const std::vector<int>& slot, std::vector<int>* col) {
    col->resize(slot.size());
    for (std::size_t k = 0; k < slot.size(); ++k) (*col)[k] = col_of[slot[k]];
  };
  columns(real_slot_, &real_col_);
  columns(imag_slot_, &imag_col_);
  columns(both_slot_, &both_col_);
  const auto splits = [](const std::vector<double>& x, std::vector<double>* hi,
                         std::vector<double>* lo) {
    hi->resize(x.size());
    lo->resize(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const Split<double> sp = SplitOf(x[k]);
      (*hi)[k] = sp.hi;
      (*lo)[k] = sp.lo;
    }
  };
  splits(real_re_, &real_hi_, &real_lo_);
  splits(imag_im_, &imag_hi_, &imag_lo_);
  splits(both_re_, &both_re_hi_, &both_re_lo_);
  splits(both_im_, &both_im_hi_, &both_im_lo_);
  qc_nz_.clear();
  for (int i = 0; i < n; ++i) {
    if (qc_[i] != 0.0) qc_nz_.push_back(i);
  }
  const auto updates = static_cast<long>(tgt_.size());
  // Per real entry its division by r_i (1); per imaginary entry w im (twice) and its division
  // (3); per complex entry w im (twice), |m|^2 and two divisions (7); per row b_i / r_i (1). Per
  // update and per entry of U above the diagonal (z): a complex multiply-add (8). Per column:
  // 1 / u_jj (|u|^2, its reciprocal, two products: 6), z_j (a complex product: 6), z_j y_j (8).
  // Per entry of L: l = v / u_jj (6), |l|^2 (3), the update of y (8).
  flops_ = static_cast<long>(real_slot_.size()) + 3 * static_cast<long>(imag_slot_.size()) +
           7 * static_cast<long>(both_slot_.size()) + n + 8 * (updates + unz_off) + 20L * n +
           17 * lnz_off;
  valid_ = true;
  return true;
}

void PivotedLu::Transfer(const double* w, int count, Complex* g, bool* ok) {
  double lanes_w[kLanes], g_re[kLanes], g_im[kLanes];
  bool lanes_ok[kLanes];
  // Lanes past `count` repeat w[0] (their values are dropped).
  for (int l = 0; l < kLanes; ++l) lanes_w[l] = w[l < count ? l : 0];
  const Pattern s{.n = n_,
                  .colp = colp_.data(),
                  .diag = diag_.data(),
                  .row = row_.data(),
                  .tgt = tgt_.data(),
                  .real_p = real_p_.data(),
                  .real_slot = real_slot_.data(),
                  .imag_p = imag_p_.data(),
                  .imag_slot = imag_slot_.data(),
                  .both_p = both_p_.data(),
                  .both_slot = both_slot_.data(),
                  .real_re = real_re_.data(),
                  .real_max = real_max_.data(),
                  .imag_im = imag_im_.data(),
                  .both_re = both_re_.data(),
                  .both_im = both_im_.data(),
                  .pb = pb_.data(),
                  .qc = qc_.data(),
                  .fill = fill_.data(),
                  .fills = static_cast<int>(fill_.size()),
                  .v = As<C>(v_),
                  .y = As<C>(y_),
                  .z = As<C>(z_),
                  .scale = As<R>(scale_)};
  Run(s, lanes_w, g_re, g_im, lanes_ok);
  for (int l = 0; l < count; ++l) {
    g[l] = Complex(g_re[l], g_im[l]);
    ok[l] = lanes_ok[l];
  }
}

}  // namespace locus::detail
