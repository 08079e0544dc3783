#include "staged_outputs.hpp"

#include <filesystem>
#include <iostream>
#include <random>

#include "locus/core/error.hpp"
#include "locus/io/io.hpp"

namespace locus::cli {

namespace fs = std::filesystem;

StagedOutputs::~StagedOutputs() {
  for (const auto& [tmp, path] : staged_) {
    std::error_code ec;
    fs::remove(tmp, ec);
  }
}

namespace {

// The path as the file system resolves it (links, '.', '..'), for comparing two outputs.
std::string Resolved(const std::string& path) {
  std::error_code ec;
  const fs::path r = fs::weakly_canonical(fs::absolute(fs::path(path), ec), ec);
  return ec ? fs::path(path).lexically_normal().string() : r.string();
}

}  // namespace

std::string StagedOutputs::TemporaryFor(const std::string& path) {
  // Refused before anything is written: two outputs on one file, or an output that is a
  // directory (its rename at Commit would fail after the other outputs had been moved).
  const std::string resolved = Resolved(path);
  for (const auto& [tmp, other] : staged_) {
    if (Resolved(other) == resolved) {
      throw InputError({.input = path},
                       other == path ? "two outputs of this command name this one file: give "
                                       "each output its own file"
                                     : "two outputs of this command name one file ('" + other +
                                           "' and this one): give each output its own file");
    }
  }
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError({.input = path}, "is a directory: an output must name a file");
  }
  // A device or FIFO is never replaced: the finished file is moved into place by a rename,
  // which would put a regular file where /dev/null was.
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
    throw InputError({.input = path},
                     "is a device, FIFO or socket, not a regular file: an output must name a "
                     "regular file");
  }
  const fs::path target(path);
  std::random_device rd;
  const std::string name = ".locus-staged-" + std::to_string(rd() % 100000000) + "-" +
                           target.stem().string() + target.extension().string();
  return (target.parent_path() / name).string();
}

void StagedOutputs::WriteText(const std::string& path, const std::string& content) {
  const std::string tmp = TemporaryFor(path);
  try {
    io::WriteFileAtomic(tmp, content);
  } catch (const InputError& e) {
    throw InputError({.input = path}, e.message());
  }
  staged_.emplace_back(tmp, path);
}

#if LOCUS_HAVE_PLOTS
void StagedOutputs::Plot(const PlotRequest& request, const plots::Figure& given) {
  plots::Figure figure = given;
  ApplyAxisLimits(request.xlim, request.ylim, "--xlim", "--ylim", &figure);
  if (request.show) windows_.push_back(figure);
  if (request.path.empty()) {
    // Check the figure now, so that a --show-only command fails before printing anything.
    std::string why;
    if (!plots::IsValid(figure, &why)) throw InputError({.input = "--show"}, why);
    return;
  }
  const std::string tmp = TemporaryFor(request.path);
  plots::RenderReport report;
  try {
    report = plots::Render(figure, tmp);
  } catch (const InputError& e) {
    throw InputError({.input = request.path}, e.message());
  }
  staged_.emplace_back(tmp, request.path);
  if (!report.gnuplot_warnings.empty()) {
    std::cerr << "locus: note: gnuplot said:\n" << report.gnuplot_warnings << "\n";
  }
}

void StagedOutputs::LinePlot(const PlotRequest& request, const plots::LinePlot& given) {
  plots::LinePlot plot = given;
  ApplyAxisLimits(request.xlim, request.ylim, "--xlim", "--ylim", &plot);
  if (request.show) {
    // Checked now, so that a --show-only command fails before printing anything.
    std::string why;
    if (!plot.IsValid(&why)) throw InputError({.input = "--show"}, why);
    line_windows_.push_back(plot);
  }
  if (!request.path.empty()) LinePlot(request.path, plot);
}

void StagedOutputs::LinePlot(const std::string& path, const plots::LinePlot& plot) {
  const std::string tmp = TemporaryFor(path);
  plots::RenderReport report;
  try {
    report = plots::RenderLinePlot(plot, tmp);
  } catch (const InputError& e) {
    throw InputError({.input = path}, e.message());
  }
  staged_.emplace_back(tmp, path);
  if (!report.gnuplot_warnings.empty()) {
    std::cerr << "locus: note: gnuplot said:\n" << report.gnuplot_warnings << "\n";
  }
}
#endif

void StagedOutputs::Commit() {
  std::vector<std::pair<std::string, std::string>> pending = std::move(staged_);
  staged_.clear();
  // Every output is checked first: an output that became a directory since it was staged is
  // refused before any file moves.
  for (const auto& [tmp, path] : pending) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      for (const auto& p : pending) fs::remove(p.first, ec);
      throw InputError({.input = path}, "is a directory: an output must name a file");
    }
  }
  // An existing file at a final path is kept under a hidden name until every rename has
  // succeeded, so a failed rename can put back what was there: all or nothing.
  std::vector<std::string> backups(pending.size());
  std::size_t moved = 0;
  std::string failed;
  for (; moved < pending.size(); ++moved) {
    const auto& [tmp, path] = pending[moved];
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) {
      backups[moved] = tmp + ".previous";
      fs::rename(path, backups[moved], ec);
      if (ec) {
        backups[moved].clear();
        failed = path;
        break;
      }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
      failed = path;
      break;
    }
  }
  std::error_code ec;
  if (!failed.empty()) {
    for (std::size_t j = 0; j < pending.size(); ++j) {
      if (j < moved) fs::remove(pending[j].second, ec);  // the new file that was moved
      fs::remove(pending[j].first, ec);                  // the temporaries not moved
      if (j <= moved && !backups[j].empty()) fs::rename(backups[j], pending[j].second, ec);
    }
    throw InputError({.input = failed},
                     "cannot move the finished file into place (no output was written)");
  }
  for (const std::string& b : backups) {
    if (!b.empty()) fs::remove(b, ec);
  }
#if LOCUS_HAVE_PLOTS
  for (const plots::Figure& f : windows_) {
    const plots::RenderReport report = plots::Show(f);
    if (!report.notice.empty()) std::cerr << "locus: note: " << report.notice << "\n";
  }
  windows_.clear();
  for (const plots::LinePlot& p : line_windows_) {
    const plots::RenderReport report = plots::ShowLinePlot(p);
    if (!report.notice.empty()) std::cerr << "locus: note: " << report.notice << "\n";
  }
  line_windows_.clear();
#endif
}

std::vector<std::string> StagedOutputs::Paths() const {
  std::vector<std::string> out;
  for (const auto& [tmp, path] : staged_) out.push_back(path);
  return out;
}

}  // namespace locus::cli
