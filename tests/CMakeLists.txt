find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 COMPONENTS Interpreter)

# Unit tests: every tests/unit/*_test.cpp, one executable, one CTest test per case.
file(GLOB _unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(locus_unit_tests ${_unit_sources})
target_link_libraries(locus_unit_tests PRIVATE locus::locus GTest::gtest GTest::gtest_main)
target_compile_definitions(locus_unit_tests PRIVATE
  LOCUS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
locus_set_warnings(locus_unit_tests)
gtest_discover_tests(locus_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Command-line tests: shell/python scripts that run the built `locus` and check exit codes,
# messages and outputs. Each tests/cli/*.sh is one CTest test.
if(TARGET locus_cli)
  file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(_t ${_cli_tests})
    get_filename_component(_name ${_t} NAME_WE)
    add_test(NAME cli.${_name} COMMAND bash ${_t} $<TARGET_FILE:locus_cli>
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(cli.${_name} PROPERTIES TIMEOUT 900
                         ENVIRONMENT "LOCUS_TEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data")
  endforeach()
endif()

# Fuzzing smoke test (the ci preset): builds tests/fuzz with clang in build/<preset>-fuzz and runs
# every fuzzer on its regression inputs and for a short while on its seed corpus: 20 s each of
# the expression parser, the scenario loader and the Matrix Market reader (60 s in all).
if(LOCUS_FUZZ_SMOKE)
  add_test(NAME fuzz.smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 20 ${CMAKE_BINARY_DIR}-fuzz
                   expression scenario mtx)
  set_tests_properties(fuzz.smoke PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE)
endif()
