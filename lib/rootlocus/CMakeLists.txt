# rootlocus: the continuation tracer of the root locus and its exact special points, and the
# exact-delay locus in a window (on the quasi-polynomial of delay).
locus_add_module(rootlocus DEPS core delay)

# The root-locus units' complex arithmetic: division with Smith's range reduction but without the
# C99 Annex G recovery of infinite and NaN results (no __divdc3/__muldc3 calls in the tracer's
# inner loops); every result they use is checked finite.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  file(GLOB _rl_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/root_locus*.cpp)
  set_source_files_properties(${_rl_sources} PROPERTIES COMPILE_OPTIONS -fcx-fortran-rules)
endif()
