# locus_add_module(NAME [DEPS module...] [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
#
# One library module of lib/NAME: the target locus_NAME (alias locus::NAME, exported as
# locus::NAME), every src/*.cpp, public headers in include/locus/NAME/, private ones in src/.
# DEPS are the locus modules directly below it: it links them and sees only their include
# folders, so an include of a module above (or beside) it does not compile. The module list and
# the dependencies are recorded as global properties for the installed package's components
# (cmake/locusConfig.cmake.in) and for the include-rule test (tests/tools/check_includes.py).
include(GNUInstallDirs)

function(locus_add_module name)
  cmake_parse_arguments(M "" "" "DEPS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(locus_${name} ${_sources})
  add_library(locus::${name} ALIAS locus_${name})
  set_target_properties(locus_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(locus_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(locus_${name} PUBLIC cxx_std_20)
  foreach(_dep IN LISTS M_DEPS)
    if(NOT TARGET locus::${_dep})
      message(FATAL_ERROR "locus module ${name}: module ${_dep} must be added before it")
    endif()
    target_link_libraries(locus_${name} PUBLIC locus::${_dep})
  endforeach()
  target_link_libraries(locus_${name} PUBLIC ${M_PUBLIC_LIBS} PRIVATE ${M_PRIVATE_LIBS})
  locus_set_warnings(locus_${name})
  set_property(GLOBAL APPEND PROPERTY LOCUS_MODULES ${name})
  set_property(GLOBAL PROPERTY LOCUS_MODULE_DEPS_${name} "${M_DEPS}")
  install(TARGETS locus_${name} EXPORT locus-${name}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT development)
  install(EXPORT locus-${name}-targets NAMESPACE locus::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/locus COMPONENT development)
endfunction()
