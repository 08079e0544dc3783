# core: polynomials and their roots (Aberth, factors), transfer functions, errors, number
# formatting, Brent's method, vector math, the core tolerances. Needs Eigen only.
locus_add_module(core PUBLIC_LIBS Eigen3::Eigen)

# The Aberth iteration's sums and the root clustering's and factor merging's distance counts are
# `omp simd` loops (no OpenMP run time: only the loop's vectorisation, in any summation order).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/polynomial_aberth.cpp src/polynomial_roots.cpp
                              src/polynomial_factor_roots.cpp
                              PROPERTIES COMPILE_OPTIONS -fopenmp-simd)
endif()

# glibc's libmvec: the crossing search's per-term logarithms and arctangents two at a time
# (locus/core/detail/vector_math.hpp); without it they are computed one at a time.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES mvec)
check_cxx_source_compiles([=[
#include <emmintrin.h>
extern "C" __m128d _ZGVbN2v_log(__m128d);
extern "C" __m128d _ZGVbN2v_atan(__m128d);
int main() {
  const __m128d v = _ZGVbN2v_atan(_ZGVbN2v_log(_mm_set1_pd(2.0)));
  return _mm_cvtsd_f64(v) > 0.0 ? 0 : 1;
}
]=] LOCUS_HAVE_LIBMVEC)
unset(CMAKE_REQUIRED_LIBRARIES)
if(LOCUS_HAVE_LIBMVEC)
  target_compile_definitions(locus_core PRIVATE LOCUS_HAVE_LIBMVEC)
  target_link_libraries(locus_core PRIVATE mvec)
endif()
