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

template <class Vector, class Scalar>
void Apply(std::span<double> x, Vector vector, Scalar scalar) {
  std::size_t i = 0;
#if defined(LOCUS_HAVE_LIBMVEC)
  for (; i + 2 <= x.size(); i += 2) {
    _mm_storeu_pd(x.data() + i, vector(_mm_loadu_pd(x.data() + i)));
  }
#else
  (void)vector;
#endif
  for (; i < x.size(); ++i) x[i] = scalar(x[i]);
}

}  // namespace

void LogInPlace(std::span<double> x) {
#if defined(LOCUS_HAVE_LIBMVEC)
  Apply(x, _ZGVbN2v_log, [](double v) { return std::log(v); });
#else
  Apply(x, nullptr, [](double v) { return std::log(v); });
#endif
}

void AtanInPlace(std::span<double> x) {
#if defined(LOCUS_HAVE_LIBMVEC)
  Apply(x, _ZGVbN2v_atan, [](double v) { return std::atan(v); });
#else
  Apply(x, nullptr, [](double v) { return std::atan(v); });
#endif
}

bool VectorMathFromLibmvec() {
#if defined(LOCUS_HAVE_LIBMVEC)
  return true;
#else
  return false;
#endif
}

}  // namespace locus::detail
