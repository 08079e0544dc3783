find_package(CLI11 2.1 REQUIRED)
# The locus command: main.cpp plus one <name>_command.cpp per subcommand (self-registering).
file(GLOB _locus_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/locus/*.cpp)
add_executable(locus_cli ${_locus_app_sources})
set_target_properties(locus_cli PROPERTIES OUTPUT_NAME locus)
target_link_libraries(locus_cli PRIVATE locus::locus CLI11::CLI11)
if(TARGET locus::plots)
  target_link_libraries(locus_cli PRIVATE locus::plots)
  target_compile_definitions(locus_cli PRIVATE LOCUS_HAVE_PLOTS=1)
endif()
target_compile_definitions(locus_cli PRIVATE LOCUS_VERSION="${PROJECT_VERSION}")
# CLI11 (header-only here) and nlohmann/json are parsed once, in a precompiled header, not in
# each of the command's translation units.
target_precompile_headers(locus_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>)
# CLI11 2.1 is header-only: every translation unit that declares options emits its own copy of
# CLI11's App and Option code. With LOCUS_UNITY_BUILD (on by default) the files that register a
# subcommand (LOCUS_COMMAND, each in its own namespace locus::cli::<file name>) are compiled in batches of
# 6, so that code is generated a few times instead of once per subcommand. The other files keep
# their own translation units: their anonymous namespaces may share names.
set_target_properties(locus_cli PROPERTIES UNITY_BUILD ${LOCUS_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 6)
foreach(_src ${_locus_app_sources})
  file(STRINGS ${_src} _registers REGEX "^LOCUS_COMMAND\\(")
  if(NOT _registers)
    set_source_files_properties(${_src} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endforeach()
locus_set_warnings(locus_cli)
install(TARGETS locus_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
