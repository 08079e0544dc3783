// Stacked line plots of measures against a parameter (line_plot.hpp).
#include "locus/plots/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "gnuplot_process.hpp"
#include "locus/core/error.hpp"
#include "locus/io/io.hpp"
#include "locus_style.hpp"
#include "script.hpp"

namespace locus::plots {
namespace {

constexpr std::size_t kMaxPanels = 8;

int FinitePoints(const LineSeries& s, bool log_x) {
  int n = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!log_x || s.x[i] > 0.0)) ++n;
  }
  return n;
}

void Size(const LinePlot& plot, ImageFormat format, const RenderOptions& options, int* w, int* h) {
  const double scale = format == ImageFormat::kSvg ? 0.76 : 1.0;
  *w = options.width_px > 0 ? options.width_px : static_cast<int>(std::lround(800 * scale));
  *h = options.height_px > 0
           ? options.height_px
           : static_cast<int>(
                 std::lround((90.0 + 230.0 * static_cast<double>(plot.panels.size())) * scale));
}

}  // namespace

bool LinePlot::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (panels.empty() || panels.size() > kMaxPanels) {
    return fail("a line plot needs 1 to " + std::to_string(kMaxPanels) + " panels");
  }
  for (const auto* r : {&x_range, &top_y_range}) {
    if (*r &&
        (!std::isfinite((*r)->min) || !std::isfinite((*r)->max) || !((*r)->min < (*r)->max))) {
      return fail("an axis range must have finite min < max");
    }
  }
  if (log_x && x_range && !(x_range->min > 0.0)) {
    return fail("x_range is on a logarithmic axis: min must be > 0");
  }
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const auto& panel = panels[p];
    bool drawable = false;
    for (const auto& s : panel.series) {
      if (s.x.size() != s.y.size()) {
        return fail("panel " + std::to_string(p + 1) + ": x and y of a series differ in length");
      }
      for (double x : s.x) {
        if (log_x && std::isfinite(x) && x <= 0.0) {
          return fail("a logarithmic x axis needs x > 0");
        }
      }
      drawable = drawable || FinitePoints(s, log_x) >= 2;
    }
    if (!drawable) {
      return fail("panel " + std::to_string(p + 1) + " (" + panel.y_label +
                  ") has no series with two finite points");
    }
  }
  return true;
}

namespace {
/// gnuplot autoscales y over the points inside the x view and fails when there are none (a
/// --xlim between the samples of a sweep): then the panel's y range is that of all its finite
/// points, 5 % around (±1 about a single value). Empty when some point lies in the view.
std::optional<AxisRange> FallbackYRange(const LinePanel& panel,
                                        const std::optional<AxisRange>& x_range) {
  if (!x_range) return std::nullopt;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& series : panel.series) {
    for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
      if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
      if (series.x[i] >= x_range->min && series.x[i] <= x_range->max) return std::nullopt;
      lo = std::min(lo, series.y[i]);
      hi = std::max(hi, series.y[i]);
    }
  }
  if (!(lo <= hi)) return std::nullopt;  // IsValid refuses a panel without finite points
  const double pad = hi > lo ? 0.05 * (hi - lo) : 1.0;
  return AxisRange{lo - pad, hi + pad};
}
}  // namespace

namespace {

void CheckLinePlot(const LinePlot& plot, const RenderOptions& options, const std::string& where) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = where}, "render options: " + why);
  if (!plot.IsValid(&why)) throw InputError({.input = where}, "line plot: " + why);
}

/// The script for `format_name` "png", "svg" or "window" (then drawn on `window_terminal`, at
/// the PNG size).
std::string Script(const LinePlot& plot, const std::string& format_name,
                   const std::string& window_terminal, const RenderOptions& options) {
  int width = 0, height = 0;
  Size(plot, format_name == "svg" ? ImageFormat::kSvg : ImageFormat::kPng, options, &width,
       &height);
  std::ostringstream out;
  out << "locus_format = '" << format_name << "'\n";
  out << "locus_window_terminal = '" << window_terminal << "'\n";
  out << "locus_kind = 'time'\n";
  out << "locus_width = " << width << "\nlocus_height = " << height << "\n";
  out << detail::kStyle << "\n";
  char buf[40];
  for (std::size_t p = 0; p < plot.panels.size(); ++p) {
    for (std::size_t s = 0; s < plot.panels[p].series.size(); ++s) {
      const auto& series = plot.panels[p].series[s];
      out << "$panel_" << p + 1 << "_" << s + 1 << " << EOD\n";
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        const double xy[2] = {series.x[i], series.y[i]};
        for (int k = 0; k < 2; ++k) {
          if (std::isfinite(xy[k])) {
            std::snprintf(buf, sizeof buf, "%.17g", xy[k]);
            out << buf;
          } else {
            out << "NaN";
          }
          out << (k == 0 ? " " : "\n");
        }
      }
      out << "EOD\n";
    }
  }
  const double top_margin = plot.title.empty() ? 0.03 : 0.07;
  const double bottom_margin = 70.0 / height;
  const double panel_h =
      (1.0 - top_margin - bottom_margin) / static_cast<double>(plot.panels.size());
  out << "set multiplot" << (plot.title.empty() ? "" : " title " + detail::QuoteLiteral(plot.title))
      << "\n";
  out << "set lmargin at screen 0.12\nset rmargin at screen 0.96\n";
  if (plot.log_x) out << "set logscale x\nset format x '%g'\n";
  if (plot.x_range) out << detail::RangeCommand("x", plot.x_range->min, plot.x_range->max) << "\n";
  for (std::size_t p = 0; p < plot.panels.size(); ++p) {
    const auto& panel = plot.panels[p];
    const double top = 1.0 - top_margin - panel_h * static_cast<double>(p);
    out << "set tmargin at screen " << detail::Num(top) << "\n";
    out << "set bmargin at screen " << detail::Num(top - panel_h + 0.045) << "\n";
    out << "set ylabel " << detail::QuoteLiteral(panel.y_label) << "\n";
    if (p == 0 && plot.top_y_range) {
      out << detail::RangeCommand("y", plot.top_y_range->min, plot.top_y_range->max) << "\n";
    } else if (const auto y = FallbackYRange(panel, plot.x_range)) {
      out << detail::RangeCommand("y", y->min, y->max) << "\n";
    } else {
      out << "set autoscale y\n";
    }
    const bool last = p + 1 == plot.panels.size();
    out << (last ? "set xlabel " + detail::QuoteLiteral(plot.x_label) + "\nset format x '%g'\n"
                 : "unset xlabel\nset format x ''\n");
    bool labelled = false;
    for (const auto& series : panel.series) labelled = labelled || !series.label.empty();
    out << (labelled ? "set key top right opaque\n" : "unset key\n");
    std::string cmd = "plot ";
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const auto& series = panel.series[s];
      cmd += std::string(s ? ", " : "") + "$panel_" + std::to_string(p + 1) + "_" +
             std::to_string(s + 1) + " using 1:2 with linespoints lt " + std::to_string(s % 8 + 1) +
             " pt 7 ps 0.5 " +
             (series.label.empty() ? "notitle" : "title " + detail::QuoteLiteral(series.label));
    }
    out << cmd << "\n";
  }
  out << "unset multiplot\n";
  return out.str();
}

}  // namespace

std::string LinePlotScript(const LinePlot& plot, ImageFormat format, const RenderOptions& options) {
  CheckLinePlot(plot, options, "figure");
  return Script(plot, format == ImageFormat::kPng ? "png" : "svg", "", options);
}

RenderReport ShowLinePlot(const LinePlot& plot, const RenderOptions& options) {
  CheckLinePlot(plot, options, "--show");
  RenderReport report;
  const std::string terminal = detail::WindowTerminal(options.gnuplot_program, &report.notice);
  if (terminal.empty()) return report;
  const detail::GnuplotRun run =
      detail::RunGnuplotScript(options.gnuplot_program, {"-d", "-persist"},
                               Script(plot, "window", terminal, options), false);
  if (run.signal != 0 || run.exit_status != 0) {
    throw NumericalError("cannot open the plot window: " + detail::FailureText(run));
  }
  report.window_opened = true;
  report.gnuplot_warnings = detail::TrimmedMessages(run.errors);
  return report;
}

RenderReport RenderLinePlot(const LinePlot& plot, const std::string& path,
                            const RenderOptions& options) {
  const ImageFormat format = FormatFromPath(path);
  const std::string script = LinePlotScript(plot, format, options);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
    throw InputError({.input = path}, "the directory '" + dir.string() + "' does not exist");
  }
  const detail::GnuplotRun run =
      detail::RunGnuplotScript(options.gnuplot_program, {"-d"}, script, true);
  const bool image = format == ImageFormat::kPng ? run.output.rfind("\x89PNG\r\n\x1a\n", 0) == 0
                                                 : run.output.find("</svg>") != std::string::npos;
  if (run.signal != 0 || run.exit_status != 0 || !image) {
    throw NumericalError("cannot draw '" + path + "': gnuplot failed" +
                         (run.errors.empty() ? std::string() : ":\n" + run.errors));
  }
  io::WriteFileAtomic(path, run.output);
  RenderReport report;
  report.gnuplot_warnings = detail::TrimmedMessages(run.errors);
  if (options.show) {
    // The file is written: a window that cannot be opened is a notice, not a failure.
    try {
      const RenderReport shown = ShowLinePlot(plot, options);
      report.window_opened = shown.window_opened;
      report.notice = shown.notice;
    } catch (const NumericalError& e) {
      report.notice = std::string("the plot window could not be opened: ") + e.what();
    }
  }
  return report;
}

}  // namespace locus::plots
