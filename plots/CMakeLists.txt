# The plotting library: locus figures drawn by gnuplot through gnuplot-iostream.
# Public headers in include/locus/plots/, sources in src/, the style in style/locus.gp (embedded
# into the library at build time).
find_package(Boost 1.66 REQUIRED COMPONENTS iostreams system filesystem)
find_path(LOCUS_GNUPLOT_IOSTREAM_INCLUDE_DIR gnuplot-iostream.h REQUIRED
          DOC "Directory holding gnuplot-iostream.h")
find_program(LOCUS_GNUPLOT_EXECUTABLE gnuplot DOC "gnuplot, used by the plot tests")
if(NOT LOCUS_GNUPLOT_EXECUTABLE)
  message(WARNING "gnuplot not found: locus plots will fail at run time until it is installed")
endif()

set(_style ${CMAKE_CURRENT_SOURCE_DIR}/style/locus.gp)
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${_generated}/locus_style.hpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${_style} -DOUTPUT=${_generated}/locus_style.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedStyle.cmake
  DEPENDS ${_style} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedStyle.cmake
  COMMENT "Embedding plots/style/locus.gp"
  VERBATIM)

file(GLOB _plots_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(locus_plots ${_plots_sources} ${_generated}/locus_style.hpp)
add_library(locus::plots ALIAS locus_plots)
set_target_properties(locus_plots PROPERTIES EXPORT_NAME plots)
target_include_directories(locus_plots
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${_generated})
target_include_directories(locus_plots SYSTEM PRIVATE ${LOCUS_GNUPLOT_IOSTREAM_INCLUDE_DIR})
target_compile_features(locus_plots PUBLIC cxx_std_20)
target_link_libraries(locus_plots
  PUBLIC locus::io
  PRIVATE Boost::iostreams Boost::system Boost::filesystem Threads::Threads)
locus_set_warnings(locus_plots)
# Installed and exported like a library module (find_package(locus COMPONENTS plots)).
set_property(GLOBAL APPEND PROPERTY LOCUS_MODULES plots)
set_property(GLOBAL PROPERTY LOCUS_MODULE_DEPS_plots io)
install(TARGETS locus_plots EXPORT locus-plots-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT development)
install(EXPORT locus-plots-targets NAMESPACE locus::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/locus COMPONENT development)

# Every kind of figure from the C++ API, for closed-form loops (plots/examples/gallery.cpp):
# locus_plots_gallery DIR [png|svg]. The README's images come from examples/gallery.sh.
add_executable(locus_plots_gallery examples/gallery.cpp)
target_link_libraries(locus_plots_gallery PRIVATE locus::plots)
locus_set_warnings(locus_plots_gallery)

if(LOCUS_BUILD_TESTS)
  enable_testing()  # the top level enables testing after this directory is added
  add_subdirectory(tests)
endif()
