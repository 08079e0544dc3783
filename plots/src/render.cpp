// Render and Show: a figure's script fed to gnuplot, the image written atomically.
#include "locus/plots/render.hpp"

#include <gnuplot-iostream.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <sstream>

#include "gnuplot_process.hpp"
#include "locus/core/error.hpp"
#include "locus/io/io.hpp"
#include "locus_style.hpp"
#include "root_locus_views_detail.hpp"
#include "script.hpp"

namespace locus::plots {
namespace {

constexpr int kMaxImageSidePx = 20000;

/// The number assigned to `name` on a line `name = number` of the embedded style.
double StyleNumber(std::string_view name) {
  std::istringstream in{std::string(detail::kStyle)};
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, name.size(), name) != 0) continue;
    const auto rest = line.find_first_not_of(" \t", first + name.size());
    if (rest == std::string::npos || line[rest] != '=') continue;
    try {
      return std::stod(line.substr(rest + 1));
    } catch (const std::exception&) {
      break;
    }
  }
  LOCUS_ASSERT(false, "a size the renderer needs is missing from plots/style/locus.gp");
  return 0.0;
}

detail::Script BuildScript(const Figure& figure, const detail::Canvas& canvas) {
  struct Visitor {
    const detail::Canvas& canvas;
    detail::Script operator()(const BodePlot& p) const { return detail::BuildBode(p, canvas); }
    detail::Script operator()(const NyquistPlot& p) const {
      return detail::BuildNyquist(p, canvas);
    }
    detail::Script operator()(const NicholsPlot& p) const {
      return detail::BuildNichols(p, canvas);
    }
    detail::Script operator()(const RootLocusPlot& p) const {
      return detail::BuildRootLocus(p, canvas);
    }
    detail::Script operator()(const TimePlot& p) const { return detail::BuildTime(p, canvas); }
  };
  return std::visit(Visitor{canvas}, figure);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The variables the style expects, then the style itself.
void Preamble(std::ostream& out, const detail::Script& script, const std::string& format,
              const std::string& window_terminal, const detail::Canvas& canvas) {
  out << "locus_format = '" << format << "'\n";
  out << "locus_window_terminal = '" << window_terminal << "'\n";
  out << "locus_kind = '" << script.kind << "'\n";
  out << "locus_width = " << static_cast<int>(std::lround(canvas.width_px)) << "\n";
  out << "locus_height = " << static_cast<int>(std::lround(canvas.height_px)) << "\n";
  out << detail::kStyle << "\n";
}

std::vector<std::vector<double>> Sanitised(const detail::DataBlock& block) {
  std::vector<std::vector<double>> rows = block.rows;
  for (auto& row : rows) {
    for (double& v : row) {
      if (!std::isfinite(v)) v = std::nan("");
    }
  }
  return rows;
}

/// The whole script gnuplot runs: variables, style, datablocks (every value to 19 significant
/// digits, non-finite ones as nan) and commands.
std::string ScriptText(const detail::Script& script, const std::string& format,
                       const std::string& window_terminal, const detail::Canvas& canvas) {
  std::ostringstream out;
  Preamble(out, script, format, window_terminal, canvas);
  char buf[32];
  for (const auto& block : script.data) {
    out << "$" << block.name << " << e\n";
    for (const auto& row : Sanitised(block)) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.18e", row[i]);
        out << (i ? " " : "") << (std::isnan(row[i]) ? "nan" : buf);
      }
      out << "\n";
    }
    out << "e\n";
  }
  out << script.commands;
  return out.str();
}

void CheckInputs(const Figure& figure, const RenderOptions& options, const std::string& where) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = where}, "render options: " + why);
  if (!IsValid(figure, &why)) throw InputError({.input = where}, "figure: " + why);
}

bool LooksLike(ImageFormat format, const std::string& bytes) {
  if (format == ImageFormat::kPng) return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
  return bytes.find("<svg") != std::string::npos && bytes.find("</svg>") != std::string::npos;
}

}  // namespace

/// The image size: the caller's, else the style's default for the figure kind and format (a
/// root locus with its overview panel 1.35 times as wide).
detail::Canvas detail::CanvasFor(const Figure& figure, const std::string& format,
                                 const RenderOptions& options) {
  const std::string prefix = format == "svg" ? "locus_svg_" : "locus_png_";
  const bool bode = std::holds_alternative<BodePlot>(figure);
  detail::Canvas c;
  c.width_px = StyleNumber(prefix + "width");
  c.height_px = StyleNumber(prefix + (bode ? "height_bode" : "height"));
  if (format == "svg") {
    c.char_width_px = 7.69;
    c.char_height_px = 16.5;
  }
  if (options.width_px > 0) c.width_px = options.width_px;
  if (options.height_px > 0) c.height_px = options.height_px;
  if (const auto* locus = std::get_if<RootLocusPlot>(&figure)) {
    c.root_locus_overview = detail::RootLocusWantsOverview(*locus, c);
    if (c.root_locus_overview && options.width_px <= 0) c.width_px *= detail::kOverviewWidening;
  }
  return c;
}

std::string_view AcceptedExtensions() {
  return ".png, .svg";
}

ImageFormat FormatFromPath(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".svg") return ImageFormat::kSvg;
  throw InputError({.input = path},
                   (ext.empty() ? std::string("the plot file has no extension")
                                : "unsupported plot file extension '" + ext + "'") +
                       "; the format follows the extension: use one of " +
                       std::string(AcceptedExtensions()));
}

bool RenderOptions::IsValid(std::string* why) const {
  if (width_px > kMaxImageSidePx || height_px > kMaxImageSidePx) {
    if (why) *why = "width_px and height_px must be at most " + std::to_string(kMaxImageSidePx);
    return false;
  }
  if (gnuplot_program.empty()) {
    if (why) *why = "gnuplot_program is empty";
    return false;
  }
  return true;
}

RenderReport Render(const Figure& figure, const std::string& path, const RenderOptions& options) {
  const ImageFormat format = FormatFromPath(path);
  CheckInputs(figure, options, path);
  {
    // Before drawing: a file that cannot be written is the user's to fix (WriteFileAtomic
    // checks again, and for permissions).
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw InputError({.input = path}, "the directory '" + dir.string() + "' does not exist");
    }
  }
  const std::string format_name = format == ImageFormat::kPng ? "png" : "svg";
  const detail::Canvas canvas = detail::CanvasFor(figure, format_name, options);
  const detail::Script script = BuildScript(figure, canvas);

  const detail::GnuplotRun run = detail::RunGnuplotScript(
      options.gnuplot_program, {"-d"}, ScriptText(script, format_name, "", canvas), true);
  if (run.signal != 0 || run.exit_status != 0 || !LooksLike(format, run.output)) {
    throw NumericalError("cannot draw '" + path + "': " + detail::FailureText(run));
  }
  io::WriteFileAtomic(path, run.output);

  RenderReport report;
  report.gnuplot_warnings = detail::TrimmedMessages(run.errors);
  if (options.show) {
    // The file is written: a window that cannot be opened is a notice, not a failure.
    RenderReport shown;
    try {
      shown = Show(figure, options);
    } catch (const NumericalError& e) {
      shown.notice = std::string("the plot window could not be opened: ") + e.what();
    }
    report.window_opened = shown.window_opened;
    report.notice = shown.notice;
    if (!shown.gnuplot_warnings.empty()) {
      report.gnuplot_warnings +=
          (report.gnuplot_warnings.empty() ? "" : "\n") + shown.gnuplot_warnings;
    }
  }
  return report;
}

std::string GnuplotScript(const Figure& figure, ImageFormat format, const RenderOptions& options) {
  CheckInputs(figure, options, "figure");
  const std::string format_name = format == ImageFormat::kPng ? "png" : "svg";
  const detail::Canvas canvas = detail::CanvasFor(figure, format_name, options);
  return ScriptText(BuildScript(figure, canvas), format_name, "", canvas);
}

RenderReport Show(const Figure& figure, const RenderOptions& options) {
  CheckInputs(figure, options, "--show");
  RenderReport report;
  const std::string terminal = detail::WindowTerminal(options.gnuplot_program, &report.notice);
  if (terminal.empty()) return report;

  const detail::Canvas canvas = detail::CanvasFor(figure, "png", options);
  const detail::Script script = BuildScript(figure, canvas);
  const detail::GnuplotRun run =
      detail::RunGnuplotScript(options.gnuplot_program, {"-d", "-persist"},
                               ScriptText(script, "window", terminal, canvas), false);
  if (run.signal != 0 || run.exit_status != 0) {
    throw NumericalError("cannot open the plot window: " + detail::FailureText(run));
  }
  report.window_opened = true;
  report.gnuplot_warnings = detail::TrimmedMessages(run.errors);
  return report;
}

}  // namespace locus::plots
