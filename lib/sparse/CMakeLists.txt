# sparse: sparse state space (KLU, UMFPACK, Spectra), Matrix Market files, the mass chain, sparse
# loops. The only module that needs SuiteSparse.
locus_add_module(sparse DEPS core delay model frequency
                 PRIVATE_LIBS SuiteSparse::klu SuiteSparse::umfpack Threads::Threads)

# The FMA variant of the iterative refinement's lanes (sparse_refine_fma.cpp, used only where the
# processor has AVX2 and FMA): compiled for them, with no other contraction into FMA so that its
# values equal those of the baseline code bit for bit (sparse_refine_lanes.hpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND
   CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/sparse_refine_fma.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
endif()
