# The Python package `locus`: the compiled extension locus._locus (pybind11, src/*.cpp: one file a
# topic) and the pure-Python package around it (locus/*.py). Built into
# <build>/python/locus (PYTHONPATH=<build>/python imports it from the build tree) and installed
# into LOCUS_PYTHON_INSTALL_DIR/locus, Debian's dist-packages of /usr/bin/python3 for the prefix
# /usr (the .deb). The extension links the library's modules statically (position-independent).
set(LOCUS_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Python package directory, relative to the prefix (Debian: lib/python3/dist-packages for /usr, lib/python3.X/dist-packages for /usr/local)")

file(GLOB _locus_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(locus_python MODULE NO_EXTRAS ${_locus_py_sources})
set_target_properties(locus_python PROPERTIES
  OUTPUT_NAME _locus
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/locus
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(locus_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(locus_python PRIVATE locus::io locus::paper locus::study)
locus_set_warnings(locus_python)

# The pure-Python files, copied next to the extension (cmake re-runs when one changes).
file(GLOB _locus_py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/locus/*.py)
foreach(_f IN LISTS _locus_py_files)
  get_filename_component(_n ${_f} NAME)
  configure_file(${_f} ${PROJECT_BINARY_DIR}/python/locus/${_n} COPYONLY)
endforeach()

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/locus/_version.py.in
               ${PROJECT_BINARY_DIR}/python/locus/_version.py @ONLY)

install(TARGETS locus_python LIBRARY DESTINATION ${LOCUS_PYTHON_INSTALL_DIR}/locus
        COMPONENT python)
install(FILES ${_locus_py_files} ${PROJECT_BINARY_DIR}/python/locus/_version.py
        DESTINATION ${LOCUS_PYTHON_INSTALL_DIR}/locus COMPONENT python)
