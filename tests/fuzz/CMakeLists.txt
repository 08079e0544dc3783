# libFuzzer targets (clang only): LOCUS_BUILD_FUZZ=ON builds every target of the project with
# -fsanitize=fuzzer-no-link,address,undefined and one fuzzer per tests/fuzz/*_fuzz.cpp.
# tests/fuzz/run.sh builds them in their own tree and runs each for a while; the `fuzz.smoke`
# CTest test (LOCUS_FUZZ_SMOKE=ON, the ci preset) calls it, and the README says how to run long.
file(GLOB _fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(_src ${_fuzz_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  # Each fuzzer links only the modules it exercises, so the fuzz tree builds no more than those.
  if(_name STREQUAL "expression_fuzz")
    target_link_libraries(${_name} PRIVATE locus::model)
  elseif(_name STREQUAL "analysis_fuzz")
    target_link_libraries(${_name} PRIVATE locus::frequency locus::rootlocus locus::model)
  else()
    target_link_libraries(${_name} PRIVATE locus::scenario)
  endif()
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
