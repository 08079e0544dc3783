#include "vector_math.hpp"

#include <cmath>
#include <cstddef>

#if defined(LOCUS_HAVE_LIBMVEC)
#include <emmintrin.h>
extern "C" __m128d _ZGVbN2v_log(__m128d);   // NOLINT: libmvec's vector-ABI name
extern "C" __m128d _ZGVbN2v_atan(__m128d);  // NOLINT
#endif

namespace locus::detail {

namespace {

#if defined(LOCUS_HAVE_LIBMVEC)
using Pair = __m128d (*)(__m128d);  // two values at a time
const Pair kLogPair = _ZGVbN2v_log;
const Pair kAtanPair = _ZGVbN2v_atan;
#else
using Pair = std::nullptr_t;
constexpr Pair kLogPair = nullptr;
constexpr Pair kAtanPair = nullptr;
#endif

template <class Scalar>
void Apply(std::span<double> x, [[maybe_unused]] Pair pair, Scalar scalar) {
  std::size_t i = 0;
#if defined(LOCUS_HAVE_LIBMVEC)
  for (; i + 2 <= x.size(); i += 2) _mm_storeu_pd(x.data() + i, pair(_mm_loadu_pd(x.data() + i)));
#endif
  for (; i < x.size(); ++i) x[i] = scalar(x[i]);
}

}  // namespace

void LogInPlace(std::span<double> x) {
  Apply(x, kLogPair, [](double v) { return std::log(v); });
}

void AtanInPlace(std::span<double> x) {
  Apply(x, kAtanPair, [](double v) { return std::atan(v); });
}

bool VectorMathFromLibmvec() {
#if defined(LOCUS_HAVE_LIBMVEC)
  return true;
#else
  return false;
#endif
}

}  // namespace locus::detail
