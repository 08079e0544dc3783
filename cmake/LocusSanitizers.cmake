# With LOCUS_SANITIZE=ON every target is built and linked with ASan and UBSan; UBSan findings abort.
#
# Sanitized executables are linked without PIE: a PIE executable of this size carries about 1.7
# million relative relocations (ASan's global metadata), which the loader applies at every start,
# about 0.1 s per process. The CLI tests start the command several hundred times.
if(LOCUS_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "LOCUS_SANITIZE needs GCC or Clang")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined
                   $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
