// The progress bar of `locus sweep` (study_options.hpp).
#include "study_options.hpp"

#include <chrono>
#include <cstdio>

namespace locus::cli {
namespace {
double NowS() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressBar::ProgressBar(std::string what) : what_(std::move(what)), start_s_(NowS()) {}

void ProgressBar::Update(std::size_t done, std::size_t total) {
  constexpr int kWidth = 30;
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  const double elapsed = NowS() - start_s_;
  std::fprintf(stderr, "\r%s [%s] %3d%% %zu/%zu points, %.1f s", what_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100.0), done, total, elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\n");
}

}  // namespace locus::cli
