// Error-free transformations for the residuals of iterative refinement (library-internal;
// sparse_refine.cpp): a product or a sum of two doubles as an unevaluated sum hi + lo that is
// exact (Dekker's product by splitting, Knuth's two-sum), for T = double or a vector of
// doubles (Double4, lane by lane). No fused multiply-add is needed or assumed: the splitting
// product is exact with plain IEEE products and sums, and where a compiler contracts
// a * b - p into an FMA the result is the same exact value. Exact as long as nothing
// overflows (|a|, |b| below about 1e290) or underflows (products above about 1e-290): callers
// check their inputs. Every function is always inlined: with T a vector, a call between code
// compiled for AVX2 and for the baseline (LOCUS_AVX2_CLONES) would pass T differently.
#pragma once

namespace locus::detail {

/// a = hi + lo with hi holding the top 26 bits of the mantissa (Veltkamp's splitting).
template <typename T>
struct Split {
  T hi, lo;
};
template <typename T>
[[gnu::always_inline]] inline Split<T> SplitOf(T a) {
  const T t = a * 134217729.0;  // 2^27 + 1
  const T hi = t - (t - a);
  return {hi, a - hi};
}

/// The exact error of the product a * b = p (p = a * b rounded), from their splits.
template <typename T>
[[gnu::always_inline]] inline T ProductError(T p, const Split<T>& a, const Split<T>& b) {
  return ((a.hi * b.hi - p) + a.hi * b.lo + a.lo * b.hi) + a.lo * b.lo;
}

/// A double-double accumulator hi + lo: Add(p, e) adds p + e (e small against p: a product's
/// error) with the rounding error of hi + p kept in lo (two-sum), so that a sum of n terms is
/// accurate to about n u^2 of the sum of their magnitudes, u = 2^-53.
template <typename T>
struct Accumulator {
  T hi, lo;
  [[gnu::always_inline]] void Add(T p, T e) {
    const T s = hi + p;
    const T b = s - hi;
    const T err = (hi - (s - b)) + (p - b);
    hi = s;
    lo = lo + (err + e);
  }
  /// hi + lo rounded to one double.
  [[gnu::always_inline]] T Value() const { return hi + lo; }
};

}  // namespace locus::detail
