#include "locus/core/detail/vector_math.hpp"

#include <cmath>
#include <cstddef>

#if defined(LOCUS_HAVE_LIBMVEC)
#include <immintrin.h>
extern "C" __m128d _ZGVbN2v_log(__m128d);   // NOLINT: libmvec's vector-ABI name
extern "C" __m128d _ZGVbN2v_atan(__m128d);  // NOLINT
// The AVX2 variants (four at a time), called only where the processor has AVX2 (checked once).
extern "C" __attribute__((target("avx2"))) __m256d _ZGVdN4v_log(__m256d);   // NOLINT
extern "C" __attribute__((target("avx2"))) __m256d _ZGVdN4v_atan(__m256d);  // NOLINT
#endif

namespace locus::detail {

namespace {

enum class Fn { kLog, kAtan };

#if defined(LOCUS_HAVE_LIBMVEC)
const bool kAvx2 = __builtin_cpu_supports("avx2");

// Four at a time while four are left; returns how many were done.
__attribute__((target("avx2"))) std::size_t ApplyAvx2(double* x, std::size_t n, Fn fn) {
  std::size_t i = 0;
  if (fn == Fn::kLog) {
    for (; i + 4 <= n; i += 4) _mm256_storeu_pd(x + i, _ZGVdN4v_log(_mm256_loadu_pd(x + i)));
  } else {
    for (; i + 4 <= n; i += 4) _mm256_storeu_pd(x + i, _ZGVdN4v_atan(_mm256_loadu_pd(x + i)));
  }
  return i;
}
#endif

template <class Scalar>
void Apply(std::span<double> x, [[maybe_unused]] Fn fn, Scalar scalar) {
  std::size_t i = 0;
#if defined(LOCUS_HAVE_LIBMVEC)
  if (kAvx2) i = ApplyAvx2(x.data(), x.size(), fn);
  const auto pair = fn == Fn::kLog ? _ZGVbN2v_log : _ZGVbN2v_atan;
  for (; i + 2 <= x.size(); i += 2) _mm_storeu_pd(x.data() + i, pair(_mm_loadu_pd(x.data() + i)));
#endif
  for (; i < x.size(); ++i) x[i] = scalar(x[i]);
}

}  // namespace

void LogInPlace(std::span<double> x) {
  Apply(x, Fn::kLog, [](double v) { return std::log(v); });
}

void AtanInPlace(std::span<double> x) {
  Apply(x, Fn::kAtan, [](double v) { return std::atan(v); });
}

bool VectorMathFromLibmvec() {
#if defined(LOCUS_HAVE_LIBMVEC)
  return true;
#else
  return false;
#endif
}

int VectorMathWidth() {
#if defined(LOCUS_HAVE_LIBMVEC)
  return kAvx2 ? 4 : 2;
#else
  return 1;
#endif
}

}  // namespace locus::detail
