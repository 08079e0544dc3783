# The locus library: every .cpp in src/ (one unit a file), public headers in include/locus/.
file(GLOB _locus_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(locus ${_locus_sources})
add_library(locus::locus ALIAS locus)
target_include_directories(locus
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(locus PUBLIC cxx_std_20)
target_link_libraries(locus
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE SuiteSparse::klu SuiteSparse::umfpack tomlplusplus::tomlplusplus Threads::Threads)
target_compile_definitions(locus PRIVATE LOCUS_VERSION="${PROJECT_VERSION}")
locus_set_warnings(locus)

# The crossing search's per-term loops and envelope sums, the Aberth iteration's sums and the
# root clustering's and factor merging's distance counts are `omp simd` loops (no OpenMP run time: only the loop's vectorisation, in any summation order).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/crossing_nodes.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/crossing_search.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/polynomial_aberth.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/polynomial_roots.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/polynomial_factor_roots.cpp
                              PROPERTIES COMPILE_OPTIONS -fopenmp-simd)
endif()

# glibc's libmvec: the crossing search's per-term logarithms and arctangents two at a time
# (lib/src/vector_math.hpp); without it they are computed one at a time.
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
  target_compile_definitions(locus PRIVATE LOCUS_HAVE_LIBMVEC)
  target_link_libraries(locus PRIVATE mvec)
endif()

# The root-locus units' complex arithmetic: division with Smith's range reduction but without the
# C99 Annex G recovery of infinite and NaN results (no __divdc3/__muldc3 calls in the tracer's
# inner loops); every result they use is checked finite.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  file(GLOB _locus_root_locus_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/root_locus*.cpp)
  set_source_files_properties(${_locus_root_locus_sources} PROPERTIES COMPILE_OPTIONS
                              -fcx-fortran-rules)
endif()
