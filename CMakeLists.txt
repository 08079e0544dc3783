cmake_minimum_required(VERSION 3.25)
project(locus VERSION 0.1.0 DESCRIPTION "Root-locus and stability analysis of pilot/vehicle systems"
        LANGUAGES CXX)

# Options default on only when locus is the top-level project (fmt's convention).
set(_locus_top OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_locus_top ON)
endif()
option(LOCUS_BUILD_APPS "Build the locus command" ${_locus_top})
option(LOCUS_BUILD_PLOTS "Build the gnuplot plotting library" ${_locus_top})
option(LOCUS_BUILD_TESTS "Build the unit and paper tests" ${_locus_top})
option(LOCUS_BUILD_BENCH "Build the Google Benchmark programs" ${_locus_top})
option(LOCUS_WERROR "Treat warnings as errors" OFF)
option(LOCUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOCUS_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(LOCUS_FUZZ_SMOKE "Add the fuzz.smoke CTest test (builds tests/fuzz with clang, runs each)" OFF)
option(LOCUS_UNITY_BUILD "Compile the locus command in unity batches (faster builds)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(LocusWarnings)
include(LocusSanitizers)
if(LOCUS_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LOCUS_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED COMPONENTS KLU UMFPACK)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(Threads REQUIRED)

# The Python package `locus` (python/, pybind11 + NumPy): on by default in a new build folder when
# pybind11 and the development files of Debian's Python 3 (/usr/bin/python3, which sees the
# Debian packages) are found, quietly off otherwise. With it the libraries are position-independent
# (the extension module links them), so turning it on in a build folder rebuilds them: a folder
# configured before the package existed is switched off once, -DLOCUS_BUILD_PYTHON=ON turns it on.
set(_locus_python_default OFF)
if(NOT DEFINED CACHE{_LOCUS_PYTHON_DEFAULT_SET})
  # A folder configured before (Python found by tests/, or the package's first version): keep
  # its non-PIC objects.
  if(DEFINED CACHE{_Python3_EXECUTABLE} OR DEFINED CACHE{LOCUS_PYTHON_INSTALL_DIR})
    set(LOCUS_BUILD_PYTHON OFF CACHE BOOL "Build the Python package locus (pybind11, NumPy)" FORCE)
  endif()
  set(_LOCUS_PYTHON_DEFAULT_SET ON CACHE INTERNAL "LOCUS_BUILD_PYTHON's default was decided")
endif()
if(NOT DEFINED LOCUS_BUILD_PYTHON OR LOCUS_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter")
  endif()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_Development.Module_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_Development.Module_FOUND AND pybind11_FOUND)
    set(_locus_python_default ${_locus_top})
  endif()
endif()
option(LOCUS_BUILD_PYTHON "Build the Python package locus (pybind11, NumPy)" ${_locus_python_default})
if(LOCUS_BUILD_PYTHON)
  if(NOT pybind11_FOUND OR NOT Python3_Development.Module_FOUND)
    message(FATAL_ERROR "LOCUS_BUILD_PYTHON needs pybind11 and the Python 3 development files "
                        "(bash cmake/install-deps.sh installs pybind11-dev and python3-pybind11)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(lib)
if(LOCUS_BUILD_PLOTS)
  add_subdirectory(plots)
endif()
if(LOCUS_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(LOCUS_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(LOCUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LOCUS_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()
if(LOCUS_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The installed package: headers, libraries, the locus command and the CMake package files
# (find_package(locus CONFIG [COMPONENTS ...]), see cmake/locusConfig.cmake.in).
include(CMakePackageConfigHelpers)
get_property(LOCUS_CONFIG_MODULES GLOBAL PROPERTY LOCUS_MODULES)
set(LOCUS_CONFIG_DEPS "")
foreach(_m IN LISTS LOCUS_CONFIG_MODULES)
  get_property(_d GLOBAL PROPERTY LOCUS_MODULE_DEPS_${_m})
  string(APPEND LOCUS_CONFIG_DEPS "set(_locus_deps_${_m} ${_d})\n")
endforeach()
configure_package_config_file(cmake/locusConfig.cmake.in
  ${PROJECT_BINARY_DIR}/locusConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/locus)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/locusConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/locusConfig.cmake ${PROJECT_BINARY_DIR}/locusConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/locus COMPONENT development)

# A Debian package of the whole install (cpack -G DEB in the build folder).
set(CPACK_PACKAGE_NAME locus)
set(CPACK_PACKAGE_VENDOR "locus developers")
set(CPACK_PACKAGE_CONTACT "locus developers <locus@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libsuitesparse-dev, libeigen3-dev, nlohmann-json3-dev, libtomlplusplus-dev, gnuplot-nox")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
