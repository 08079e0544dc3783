# With LOCUS_SANITIZE=ON every target is built and linked with ASan and UBSan; UBSan findings abort.
#
# UBSan's `null` and `alignment` checks are left out: they double the compile time of the
# Eigen-heavy files (GCC 12, -O1: lib/core/src/eigenvalues.cpp 79 s of CPU with them, 38 s
# without; ASan alone 43 s), and what they would find ASan reports too: a null dereference is a
# SEGV with its stack, and a misaligned access on x86-64 either works or faults (SSE's aligned
# loads), which ASan reports the same way.
#
# Sanitized executables are linked without PIE: a PIE executable of this size carries about 1.7
# million relative relocations (ASan's global metadata), which the loader applies at every start,
# about 0.1 s per process. The CLI tests start the command several hundred times.
if(LOCUS_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "LOCUS_SANITIZE needs GCC or Clang")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined
                   $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
