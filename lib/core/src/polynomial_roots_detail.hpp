// Details shared by Polynomial::Roots (polynomial_roots.cpp) and Polynomial::RootsFromFactors
// (polynomial_factor_roots.cpp): the closed-form roots of degree 1 and 2, and the closeness count
// of the root clustering and of the factor merging.
#pragma once

#include <array>
#include <complex>
#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/tolerances.hpp"

namespace locus::detail {

/// The two roots of a0 + a1 s + a2 s^2 (a0 != 0): the larger from the cancellation-free formula,
/// the smaller from the product of the roots. False when the scaled coefficients overflow.
bool QuadraticRoots(double a0, double a1, double a2, std::complex<double> z[2]);
/// Closed-form starting values of the roots of the monic cubic q[0] + q[1] x + q[2] x^2 + x^3
/// (ascending), to be polished and clustered as eigenvalues; false when their backward error
/// exceeds tol::kCubicStartBackward (the companion matrix then gives them).
bool CubicRoots(const double q[3], std::complex<double> z[3]);
/// Roots of a (ascending coefficients, degree 1 or 2, no zero root) when they are simple, well
/// separated and plainly within range, with Polynomial::Roots' acceptance figures, into *out
/// (whose roots vector is reused: cleared, not reallocated). False leaves the case to the
/// general path.
bool SmallRoots(std::span<const double> a, const RootsOptions& o, RootsResult* out);

/// Scratch storage for n values: in place for n <= N, else on the heap. The root finder's
/// per-call work arrays are small (a few per root), and a malloc/free pair costs more than a
/// Newton step of a low-degree polynomial. The n values start value-initialized (zero); the
/// in-place storage beyond them is left uninitialized, so a large N costs stack space only.
template <class T, std::size_t N>
class SmallBuffer {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  explicit SmallBuffer(std::size_t n) : n_(n) {
    if (n > N) {
      heap_.resize(n);
    } else {
      std::uninitialized_value_construct_n(reinterpret_cast<T*>(storage_), n);
    }
  }
  SmallBuffer(const SmallBuffer&) = delete;
  SmallBuffer& operator=(const SmallBuffer&) = delete;
  T* data() { return n_ > N ? heap_.data() : std::launder(reinterpret_cast<T*>(storage_)); }
  const T* data() const {
    return n_ > N ? heap_.data() : std::launder(reinterpret_cast<const T*>(storage_));
  }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  std::size_t size() const { return n_; }
  std::span<T> Span() { return {data(), n_}; }

 private:
  std::size_t n_;
  alignas(T) unsigned char storage_[N * sizeof(T)];
  std::vector<T> heap_;
};

/// How many k < n have |x_k - v|^2 <= c2 max(|x_k|^2, |v|^2), the x_k given as their real parts,
/// imaginary parts and squared moduli, v as vr, vi and va = |v|^2: the test of Clusters
/// (relative tolerance RootsOptions::cluster) and of RootsFromFactors' merging
/// (tol::kFactorRootMerge), branch-free so that it vectorises; a caller scans the candidates
/// only when the count is not 0. Each calling file wraps it in a LOCUS_AVX2_CLONES function of
/// its own, with a name of its own, into whose clones it inlines: a target_clones function
/// shared between files does not link with GCC (it resolves the clones per file), and clang
/// emits each file's resolver under the function's name, so two files' local functions of one
/// name clash.
inline int CountCloseBody(const double* re, const double* im, const double* abs2, std::size_t n,
                          double vr, double vi, double va, double c2) {
  int count = 0;
#pragma omp simd reduction(+ : count)
  for (std::size_t k = 0; k < n; ++k) {
    const double dr = re[k] - vr;
    const double di = im[k] - vi;
    const double big = abs2[k] < va ? va : abs2[k];
    count += dr * dr + di * di <= c2 * big ? 1 : 0;
  }
  return count;
}

}  // namespace locus::detail
