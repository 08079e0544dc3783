// Elementary functions for the frequency-response inner loops (detail of the library): logarithms
// and arctangents of many doubles at once, and the reduction of a phase to (-pi, pi].
//
// With glibc's libmvec (x86-64, glibc >= 2.35; CMake defines LOCUS_HAVE_LIBMVEC when it links),
// four values at a time by its AVX2 variants _ZGVdN4v_log and _ZGVdN4v_atan where the processor
// has AVX2 (__builtin_cpu_supports, checked once), then two at a time by the SSE2 variants
// _ZGVbN2v_log and _ZGVbN2v_atan (the x86-64 vector function ABI; glibc documents at most 4 ulp
// error for all of them). Otherwise one at a time by std::log and std::atan. Callers must not need
// more than a few ulp: the certified crossing search, whose bounds carry tol::kEnvelopeSlack
// (1e-11) against rounding, uses them for its per-term values.
#pragma once

#include <cmath>
#include <complex>
#include <numbers>
#include <span>
#include "locus/core/tolerances.hpp"

// A function marked LOCUS_AVX2_CLONES is compiled twice where the compiler and the C library
// support it (GCC and clang on x86-64 with glibc's ifunc): for AVX2 (four doubles at a time) and
// for the x86-64 baseline (two); the loader picks the one the processor runs. For `omp simd`
// loops (files compiled with -fopenmp-simd) whose result may differ by a few ulp between the two.
#if defined(__x86_64__) && defined(__GLIBC__) && (defined(__GNUC__) || defined(__clang__))
#define LOCUS_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define LOCUS_AVX2_CLONES
#endif

namespace locus::detail {

/// Four doubles as one value (the GCC and clang vector extension): +, -, * and comparisons act
/// lane by lane, in the lane's own rounding, so four lanes give the same values as four scalar
/// evaluations of the same expression. AVX2 code (LOCUS_AVX2_CLONES) holds one in a register;
/// the baseline clone uses two SSE2 halves. Use it inside a function body only: a Double4
/// parameter or return value of a function compiled without AVX is a -Wpsabi warning (its ABI
/// differs between the clones).
using Double4 = double __attribute__((vector_size(4 * sizeof(double))));

/// x[i] = ln x[i] (in place; special values as std::log).
void LogInPlace(std::span<double> x);
/// x[i] = atan x[i] (in place; special values as std::atan).
void AtanInPlace(std::span<double> x);
/// x reduced by the nearest multiple of 2 pi, to within a few ulp of pi (result in [-pi, pi]),
/// by Cody-Waite reduction with 2 pi in three parts (the first two with 30-bit mantissas, so k
/// times them is exact for |k| < 2^23). It reduces by 2 pi itself, where std::remainder(x, 2 pi)
/// reduces by the double nearest 2 pi (2.4e-16 short: k turns lose k times that). For |x| >=
/// 1e6 and non-finite x it is std::remainder. About ten instructions against glibc's hundred.
inline double Remainder2Pi(double x) {
  constexpr double kC1 = 6.283185303211212;  // 2 pi = kC1 + kC2 + kC3 + O(1e-34)
  constexpr double kC2 = 3.9683743166540886e-09;
  constexpr double kC3 = 2.068073192717642e-18;
  if (!(std::abs(x) < 1e6)) return std::remainder(x, 2.0 * std::numbers::pi);
  // Round to nearest (even) by adding and removing 1.5 * 2^52: no call to nearbyint.
  constexpr double kShifter = 6755399441055744.0;
  const double k = (x * (0.5 * std::numbers::inv_pi) + kShifter) - kShifter;
  return ((x - k * kC1) - k * kC2) - k * kC3;
}
/// |z| as sqrt(Re^2 + Im^2) where the squares neither overflow nor underflow (|z| within about
/// [1e-150, 1e150]: within an ulp of std::abs), else std::abs (glibc's hypot, ten times dearer).
inline double Abs(std::complex<double> z) {
  const double n = z.real() * z.real() + z.imag() * z.imag();
  if (n > 1e-300 && n < 1e300) return std::sqrt(n);
  return std::abs(z);
}
/// True when the libmvec variants are in use (for the benchmark's report).
bool VectorMathFromLibmvec();
/// Values per call of the widest variant in use: 4 (AVX2), 2 (SSE2) or 1 (libm).
int VectorMathWidth();

}  // namespace locus::detail
