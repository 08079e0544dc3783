find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 COMPONENTS Interpreter)

# Unit tests beside their modules: tests/<module>/*_test.cpp is one executable,
# locus_<module>_tests, linking locus::<module> (and with it the modules below) and seeing the
# module's private headers; one CTest test per case. EXTRA names further modules a module's
# tests use (tests/tools/check_includes.py allows exactly these). tests/locus/ tests the umbrella.
function(locus_add_module_tests module)
  cmake_parse_arguments(T "" "" "EXTRA" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  add_executable(locus_${module}_tests ${_sources})
  target_link_libraries(locus_${module}_tests PRIVATE locus::${module} GTest::gtest GTest::gtest_main)
  foreach(_extra IN LISTS T_EXTRA)
    target_link_libraries(locus_${module}_tests PRIVATE locus::${_extra})
  endforeach()
  if(EXISTS ${PROJECT_SOURCE_DIR}/lib/${module}/src)
    target_include_directories(locus_${module}_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/${module}/src)
  endif()
  target_include_directories(locus_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(locus_${module}_tests PRIVATE
    LOCUS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  locus_set_warnings(locus_${module}_tests)
  # GoogleTest's headers are parsed once per executable, not once per test file.
  target_precompile_headers(locus_${module}_tests PRIVATE <gtest/gtest.h> <cmath> <complex>
                            <string> <vector>)
  gtest_discover_tests(locus_${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

locus_add_module_tests(core)
locus_add_module_tests(delay)
locus_add_module_tests(model)
locus_add_module_tests(pilot)
locus_add_module_tests(frequency)
locus_add_module_tests(rootlocus EXTRA frequency)
locus_add_module_tests(sparse)
locus_add_module_tests(sim EXTRA frequency)
locus_add_module_tests(scenario)
locus_add_module_tests(io)
locus_add_module_tests(study)
locus_add_module_tests(paper)
locus_add_module_tests(locus)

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

# The Python package (python/): pytest over tests/python/test_*.py, the build tree's package on
# PYTHONPATH, the built command for the comparisons with its JSON, and the python-control snapshot
# of ../shared/peers when it is there (those tests skip otherwise). A sanitized extension needs
# the ASan and UBSan runtimes preloaded into the uninstrumented interpreter; leak detection is
# off there (the interpreter keeps allocations until exit by design).
if(TARGET locus_python)
  set(_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
              "LOCUS_PYTHON_CONTROL=${PROJECT_SOURCE_DIR}/../shared/peers/python-control")
  if(TARGET locus_cli)
    list(APPEND _py_env "LOCUS_CLI=$<TARGET_FILE:locus_cli>")
  endif()
  if(LOCUS_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE _ubsan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _py_env "LD_PRELOAD=${_asan_rt}:${_ubsan_rt}"
                        "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900 ENVIRONMENT "${_py_env}")
endif()

# Fuzzing smoke test (the ci preset): builds tests/fuzz with clang in build/<preset>-fuzz and runs
# every fuzzer on its regression inputs and for a short while on its seed corpus: 20 s each of
# the expression parser, the scenario loader and the Matrix Market reader (60 s in all).
if(LOCUS_FUZZ_SMOKE)
  add_test(NAME fuzz.smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 20 ${CMAKE_BINARY_DIR}-fuzz
                   expression scenario mtx)
  # Longest test: scheduled first (COST) and run beside the others, not alone.
  set_tests_properties(fuzz.smoke PROPERTIES TIMEOUT 1800 COST 10000)
endif()

# The module layout's include rules (tests/tools/check_includes.py): no upward or cyclic include,
# named by file and line; the self-test plants each kind of violation and expects it found.
add_test(NAME layout.includes
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_includes.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME layout.includes_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_includes.py
                 --self-test)

# Install and package: `cmake --install` into a scratch prefix and an out-of-tree project built
# against it with find_package(locus) (tests/consumer, every C++ block of the README); the .deb
# made by CPack unpacked with dpkg -x and its command run from there (tests/package/deb_test.sh).
if(TARGET locus_cli)
  set(_consumer_flags "")
  if(LOCUS_SANITIZE)
    set(_consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
  endif()
  add_test(NAME package.consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                   ${CMAKE_CXX_COMPILER} "${_consumer_flags}")
  add_test(NAME package.deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/deb_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/deb-work)
  set_tests_properties(package.consumer package.deb PROPERTIES TIMEOUT 900 RESOURCE_LOCK install)
  if(TARGET locus_python AND LOCUS_SANITIZE)
    set_tests_properties(package.deb PROPERTIES
                         ENVIRONMENT "LOCUS_PYTHON_PRELOAD=${_asan_rt}:${_ubsan_rt}")
  endif()
endif()

# The README cannot drift: every `$ locus ...` example with printed output is run and compared
# (tests/readme/check_readme.py says the normalisation); its C++ blocks are built by
# package.consumer.
if(TARGET locus_cli)
  add_test(NAME readme.examples
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_readme.py
                   ${PROJECT_SOURCE_DIR}/README.md $<TARGET_FILE:locus_cli>)
  add_test(NAME readme.check_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_readme.py
                   --self-test)
  set_tests_properties(readme.examples PROPERTIES TIMEOUT 900)
endif()
