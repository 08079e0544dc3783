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

std::string StagedOutputs::TemporaryFor(const std::string& path) {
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
void StagedOutputs::Plot(const PlotRequest& request, const plots::Figure& figure) {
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
  for (std::size_t i = 0; i < pending.size(); ++i) {
    std::error_code ec;
    fs::rename(pending[i].first, pending[i].second, ec);
    if (ec) {
      for (std::size_t j = i; j < pending.size(); ++j) fs::remove(pending[j].first, ec);
      throw InputError({.input = pending[i].second}, "cannot move the finished file into place");
    }
  }
#if LOCUS_HAVE_PLOTS
  for (const plots::Figure& f : windows_) {
    const plots::RenderReport report = plots::Show(f);
    if (!report.notice.empty()) std::cerr << "locus: note: " << report.notice << "\n";
  }
  windows_.clear();
#endif
}

std::vector<std::string> StagedOutputs::Paths() const {
  std::vector<std::string> out;
  for (const auto& [tmp, path] : staged_) out.push_back(path);
  return out;
}

}  // namespace locus::cli
