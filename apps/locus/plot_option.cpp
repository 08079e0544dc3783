#include "plot_option.hpp"

#include <filesystem>
#include <iostream>

#include "locus/core/error.hpp"

namespace locus::cli {

std::string PlotPathProblem(const std::string& path) {
#if LOCUS_HAVE_PLOTS
  try {
    locus::plots::FormatFromPath(path);
  } catch (const locus::InputError& e) {
    return e.what();
  }
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    return path + ": the directory '" + dir.string() + "' does not exist";
  }
  return "";
#else
  return path + ": this locus was built without plots (LOCUS_BUILD_PLOTS=OFF)";
#endif
}

void AddPlotOptions(CLI::App& sub, PlotRequest* request) {
  sub.add_option("--plot", request->path,
                 "Draw the result into FILE; the format follows the extension (.png, .svg)")
      ->type_name("FILE")
      ->check(CLI::Validator([](std::string& path) { return PlotPathProblem(path); }, "FILE",
                             "plot file"));
  auto* show = sub.add_flag("--show", request->show,
                            "Also open the plot in a window (when a display is available)");
#if !LOCUS_HAVE_PLOTS
  show->check(CLI::Validator(
      [](std::string&) {
        return std::string("--show: this locus was built without plots (LOCUS_BUILD_PLOTS=OFF)");
      },
      "", "plots"));
#else
  (void)show;
#endif
}

#if LOCUS_HAVE_PLOTS
void EmitPlot(const PlotRequest& request, const locus::plots::Figure& figure) {
  locus::plots::RenderReport report;
  if (!request.path.empty()) {
    locus::plots::RenderOptions options;
    options.show = request.show;
    report = locus::plots::Render(figure, request.path, options);
  } else if (request.show) {
    report = locus::plots::Show(figure);
  } else {
    return;
  }
  if (!report.notice.empty()) std::cerr << "locus: note: " << report.notice << "\n";
  if (!report.gnuplot_warnings.empty()) {
    std::cerr << "locus: note: gnuplot said:\n" << report.gnuplot_warnings << "\n";
  }
}
#endif

}  // namespace locus::cli
