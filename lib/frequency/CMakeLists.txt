# frequency: frequency response with exact delays, loop factors, the certified crossing search,
# margins (every crossover), Nyquist counts, response-function loops.
locus_add_module(frequency DEPS core delay)

# The crossing search's per-term loops and envelope sums are `omp simd` loops.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/crossing_nodes.cpp src/crossing_search.cpp
                              PROPERTIES COMPILE_OPTIONS -fopenmp-simd)
endif()
