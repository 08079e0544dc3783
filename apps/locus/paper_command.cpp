// `locus paper [--out DIR] [--fig7-gain K_v]`: the reproduction of Hess (1983). Computes the paper
// study (locus/paper/paper_study.hpp), then writes into DIR (default ./paper-out) the figures (PNG
// and SVG, through the plots library), report.md and summary.json, and prints a short summary.
//
// Files are written into a fresh staging directory beside DIR and moved into place only when
// every one of them has been written: when DIR does not exist the staging directory is renamed
// to DIR, otherwise each file is renamed into DIR (each rename atomic, other files in DIR left
// alone). On any failure the staging directory, and any parent directory this command created,
// are removed: nothing partial is left. A DIR that is not a directory, or lies under a regular
// file, is bad input (exit 2) and is detected before anything is computed or written.
#include <stdlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <system_error>
#include <thread>

#include "command.hpp"
#include "locus/core/error.hpp"
#include "locus/io/io.hpp"
#include "locus/paper/paper_study.hpp"
#include "paper_figures.hpp"
#include "paper_report.hpp"
#include "paper_time_histories.hpp"

#if LOCUS_HAVE_PLOTS
#include "locus/plots/render.hpp"
#endif

namespace locus::cli::paper_command {
namespace {

namespace fs = std::filesystem;

InputError OutError(const std::string& out, const std::string& message) {
  return InputError({.input = "--out", .text = out}, message);
}

/// Checks DIR and its ancestors without touching anything: the nearest existing one must be a
/// directory (and DIR, when it exists, a directory).
void CheckOutDir(const std::string& out) {
  if (out.empty()) throw OutError(out, "the output directory name is empty");
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(out), ec);
  if (ec) throw OutError(out, "cannot resolve the path: " + ec.message());
  for (fs::path p = target; !p.empty(); p = p.parent_path()) {
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st)) {
        throw OutError(out, p == target ? "exists and is not a directory"
                                        : "'" + p.string() + "' is not a directory");
      }
      return;
    }
    if (p == p.parent_path()) break;
  }
  throw OutError(out, "no existing parent directory");
}

/// The staging area and the rollback of everything this command created.
class Staging {
 public:
  explicit Staging(const std::string& out) : out_(out) {
    target_ = fs::absolute(fs::path(out)).lexically_normal();
    if (target_.filename().empty()) target_ = target_.parent_path();  // "dir/" -> "dir"
    target_existed_ = fs::exists(target_);
    // Create missing parents, remembering them for the rollback (deepest last).
    std::vector<fs::path> missing;
    for (fs::path p = target_.parent_path(); !fs::exists(p); p = p.parent_path()) {
      missing.push_back(p);
      if (p == p.parent_path()) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      std::error_code ec;
      if (!fs::create_directory(*it, ec) && ec) {
        Rollback();
        throw OutError(out, "cannot create '" + it->string() + "': " + ec.message());
      }
      created_.push_back(*it);
    }
    std::string pattern =
        (target_.parent_path() / ("." + target_.filename().string() + ".locus-tmp-XXXXXX"))
            .string();
    if (mkdtemp(pattern.data()) == nullptr) {
      const std::error_code ec(errno, std::generic_category());
      Rollback();
      throw OutError(out, "cannot create a staging directory beside it: " + ec.message());
    }
    dir_ = pattern;
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  ~Staging() {
    if (!committed_) Rollback();
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  /// Moves the staged files into DIR.
  void Commit(const std::vector<std::string>& names) {
    std::error_code ec;
    if (!target_existed_ && !fs::exists(target_)) {
      fs::rename(dir_, target_, ec);
      if (ec) throw OutError(out_, "cannot move the results into place: " + ec.message());
    } else {
      if (!fs::is_directory(target_)) throw OutError(out_, "exists and is not a directory");
      for (const auto& name : names) {
        fs::rename(dir_ / name, target_ / name, ec);
        if (ec) {
          throw OutError(out_, "cannot move '" + name + "' into place: " + ec.message() +
                                   " (files moved before it are complete)");
        }
      }
      fs::remove_all(dir_, ec);
    }
    committed_ = true;
  }

  const fs::path& Target() const { return target_; }

 private:
  void Rollback() noexcept {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ec);
  }

  std::string out_;
  fs::path target_;
  fs::path dir_;
  bool target_existed_ = false;
  bool committed_ = false;
  std::vector<fs::path> created_;
};

#if LOCUS_HAVE_PLOTS
/// Renders every figure as PNG and SVG into the staging directory. Each render is one gnuplot
/// process, mostly waited on, so they run on a few threads; the first failure is rethrown once
/// all have finished (the staging directory is then removed by its owner).
void RenderAll(const std::vector<PaperFigure>& figures, const Staging& staging,
               std::vector<std::string>* names) {
  struct Job {
    const plots::Figure* figure;
    std::string name;
    std::string warnings;
    std::exception_ptr error;
  };
  std::vector<Job> jobs;
  for (const auto& f : figures) {
    for (const char* ext : {".png", ".svg"}) jobs.push_back({&f.figure, f.stem + ext, {}, {}});
  }
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      try {
        jobs[i].warnings =
            plots::Render(*jobs[i].figure, staging.Path(jobs[i].name)).gnuplot_warnings;
      } catch (...) {
        jobs[i].error = std::current_exception();
      }
    }
  };
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 2u, 4u);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (const auto& j : jobs) {
    if (j.error) std::rethrow_exception(j.error);
  }
  for (const auto& j : jobs) {
    if (!j.warnings.empty()) {
      std::cerr << "locus paper: gnuplot warnings for " << j.name << ": " << j.warnings << "\n";
    }
    names->push_back(j.name);
  }
}
#endif

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int RunPaper(const std::string& out, double fig7_gain) {
  pilot::PaperStudyOptions options;
  options.fig7_vehicle_gain = fig7_gain;
  std::string why;
  if (!options.IsValid(&why)) {
    throw InputError({.input = "--fig7-gain", .text = locus::Format(fig7_gain)}, why);
  }
  CheckOutDir(out);
  const auto t0 = std::chrono::steady_clock::now();
  const pilot::PaperStudy study = pilot::RunPaperStudy(options);
  std::vector<PaperFigure> figures = PaperFigures(study);
  const std::vector<PaperTimeHistory> histories = RunPaperTimeHistories();  // Figs. 2 and 3
  AddTimeHistoryFigures(histories, &figures);
  const double compute_s = Seconds(t0);

  const auto t1 = std::chrono::steady_clock::now();
  Staging staging(out);
  std::vector<std::string> names;
#if LOCUS_HAVE_PLOTS
  RenderAll(figures, staging, &names);
#endif
  names.push_back("report.md");
  names.push_back("summary.json");
  io::WriteFileAtomic(staging.Path("report.md"), PaperReportMarkdown(study, figures) + "\n" +
                                                     PaperTimeHistoryMarkdown(histories, figures));
  nlohmann::json summary = nlohmann::json::parse(PaperSummaryJson(study, names));
  summary["time_histories"] = PaperTimeHistoryJson(histories);
  io::WriteFileAtomic(staging.Path("summary.json"), summary.dump(2) + "\n");
  staging.Commit(names);
  const double write_s = Seconds(t1);

  std::cout << "locus paper: Hess (1983) reproduced; wrote " << names.size() << " files to "
            << staging.Target().string() << "/ (" << figures.size()
            << " figures as PNG and SVG, report.md, summary.json)\n"
            << "  computed in " << locus::Format(compute_s, 3) << " s, written in "
            << locus::Format(write_s, 3)
            << " s; K_v = " << locus::Format(study.options.fig7_vehicle_gain)
            << " (Fig. 7 vehicle K_v/s), " << study.fig12.delay_model << " for the Fig. 12 locus\n"
            << PaperStdoutSummary(study);
  return 0;
}

}  // namespace

LOCUS_COMMAND(Command{
    .name = "paper",
    .description = "Reproduce Hess (1983): figures, report.md and summary.json in a directory",
    .setup = [](CLI::App& sub) -> Runner {
      auto out = std::make_shared<std::string>("paper-out");
      auto gain = std::make_shared<double>(1.0);
      sub.add_option("--out", *out, "output directory (created; default ./paper-out)");
      sub.add_option("--fig7-gain", *gain,
                     "gain K_v of the Fig. 7 effective vehicle K_v/s of rows 5 and 6 (the paper "
                     "gives none; default 1)");
      return [out, gain]() { return RunPaper(*out, *gain); };
    },
    .order = 10,
});

}  // namespace locus::cli::paper_command
