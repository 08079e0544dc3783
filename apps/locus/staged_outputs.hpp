// The output files of one command, made all-or-nothing.
//
// Each file (CSV, JSON, plot) is first written, atomically (locus::io::WriteFileAtomic, or
// locus::plots::Render which uses it), under a hidden temporary name next to its final path with
// the same extension; Commit() renames them all into place. The destructor removes every file
// not committed, so a command that fails at any step (a bad option found late, a numerical
// failure, gnuplot failing on the second of two plots) leaves no output file behind, and an
// existing file at a final path stays as it was.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "plot_option.hpp"
#if LOCUS_HAVE_PLOTS
#include "locus/plots/line_plot.hpp"
#endif

namespace locus::cli {

class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs();

  /// Stages `content` for `path`. Throws InputError naming `path` when it cannot be written.
  void WriteText(const std::string& path, const std::string& content);
#if LOCUS_HAVE_PLOTS
  /// Stages the plot of `figure`, with the request's --xlim/--ylim applied (ApplyAxisLimits),
  /// for request.path (nothing when it is empty) and remembers whether a window was asked for
  /// (opened by Commit). Throws like locus::plots::Render.
  void Plot(const PlotRequest& request, const plots::Figure& figure);
  /// Stages the line plot `plot` for `path` (locus::plots::RenderLinePlot), as given.
  void LinePlot(const std::string& path, const plots::LinePlot& plot);
  /// Stages the line plot `plot` with the request's --xlim/--ylim applied for request.path
  /// (nothing when it is empty) and remembers whether a window was asked for (opened by Commit).
  void LinePlot(const PlotRequest& request, const plots::LinePlot& plot);
#endif
  /// Moves every staged file into place, then opens the windows asked for with --show. Throws
  /// InputError when a rename fails; then no output is written: the files already moved are
  /// removed again and the files they replaced put back.
  /// Staging refuses (InputError naming the path, exit 2) an output that is a directory, and two
  /// outputs naming one file (compared after resolving links, '.' and '..').
  void Commit();

  /// The final paths staged so far, in order.
  std::vector<std::string> Paths() const;

 private:
  std::string TemporaryFor(const std::string& path);
  std::vector<std::pair<std::string, std::string>> staged_;  ///< (temporary, final)
#if LOCUS_HAVE_PLOTS
  std::vector<plots::Figure> windows_;
  std::vector<plots::LinePlot> line_windows_;
#endif
};

}  // namespace locus::cli
