# The locus library: one module a folder (lib/<module>/, target locus::<module>), each linking
# only the modules below it (DEPS), and the umbrella locus::locus with locus/locus.hpp.
#
#   core < delay < model < pilot < sim
#                  frequency (core, delay) < rootlocus (core) ... sparse (frequency, model)
#   scenario (sparse, pilot: the model resolver) < study (scenario, rootlocus); paper
#   io (frequency, rootlocus, study and paper results) < plots: every writer, above the results it
#   writes.
#
# The graph is the DEPS of each add_subdirectory below; tests/tools/check_includes.py reads it
# back and fails on an include that it does not allow.
include(LocusModule)

add_subdirectory(core)
add_subdirectory(delay)
add_subdirectory(model)
add_subdirectory(pilot)
add_subdirectory(frequency)
add_subdirectory(rootlocus)
add_subdirectory(sparse)
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(study)
add_subdirectory(paper)
add_subdirectory(io)

# The umbrella: every module, and locus/locus.hpp including every public header.
add_library(locus INTERFACE)
add_library(locus::locus ALIAS locus)
set_target_properties(locus PROPERTIES EXPORT_NAME locus)
target_include_directories(locus INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/locus/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
get_property(_modules GLOBAL PROPERTY LOCUS_MODULES)
foreach(_m IN LISTS _modules)
  target_link_libraries(locus INTERFACE locus::${_m})
endforeach()
install(TARGETS locus EXPORT locus-locus-targets)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/locus/include/locus/locus.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/locus COMPONENT development)
install(EXPORT locus-locus-targets NAMESPACE locus::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/locus COMPONENT development)
