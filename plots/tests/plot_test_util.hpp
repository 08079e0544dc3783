// Helpers of the plot tests: loops with closed-form responses and root loci, a scratch
// directory, and readers for the PNG header and (through python3's xml.etree) the SVG content.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "locus/plots/plots.hpp"

namespace locus::plots::testing {

namespace fs = std::filesystem;
using C = std::complex<double>;
constexpr double kPi = std::numbers::pi;

/// A fresh directory for one test's files; removed afterwards unless LOCUS_PLOTS_KEEP names a
/// directory, in which case the files go there and stay (to look at them).
class ScratchDir {
 public:
  ScratchDir() {
    const char* keep = std::getenv("LOCUS_PLOTS_KEEP");
    if (keep != nullptr && *keep != '\0') {
      path_ = keep;
      keep_ = true;
    } else {
      std::random_device rd;
      path_ = fs::temp_directory_path() / ("locus_plots_test_" + std::to_string(rd()));
    }
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    if (!keep_) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  /// Every entry of the directory (to show that nothing, not even a temporary, was left).
  std::vector<std::string> Entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    return out;
  }
  bool Kept() const { return keep_; }

 private:
  fs::path path_;
  bool keep_ = false;
};

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct PngInfo {
  bool signature_ok = false;
  bool ihdr_ok = false;
  unsigned width = 0, height = 0;
};

/// The PNG signature and the width and height of the IHDR chunk (big-endian, bytes 16..23).
inline PngInfo ReadPng(const std::string& path) {
  const std::string b = ReadAll(path);
  PngInfo info;
  info.signature_ok = b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
  if (b.size() < 24 || b.compare(12, 4, "IHDR") != 0) return info;
  info.ihdr_ok = true;
  auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  info.width = be32(16);
  info.height = be32(20);
  return info;
}

struct SvgInfo {
  bool well_formed = false;
  std::string width, height;
  std::vector<std::string> texts;
  std::vector<std::pair<std::string, int>> plots;  ///< plot group title, number of paths
  bool HasText(const std::string& t) const {
    for (const auto& x : texts) {
      if (x == t) return true;
    }
    return false;
  }
  int PlotsTitled(const std::string& prefix) const {
    int n = 0;
    for (const auto& [title, paths] : plots) n += title.rfind(prefix, 0) == 0 && paths > 0;
    return n;
  }
};

/// Parses the SVG with python3's xml.etree (tests/svg_check.py).
inline SvgInfo ReadSvg(const std::string& path) {
  SvgInfo info;
  const std::string cmd =
      std::string("'") + LOCUS_PYTHON3 + "' '" + LOCUS_SVG_CHECK + "' '" + path + "' 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return info;
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  info.well_formed = pclose(pipe) == 0;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::size_t start = 0;
    for (std::size_t tab; (tab = line.find('\t', start)) != std::string::npos; start = tab + 1) {
      f.push_back(line.substr(start, tab - start));
    }
    f.push_back(line.substr(start));
    if (f[0] == "SIZE" && f.size() == 3) {
      info.width = f[1];
      info.height = f[2];
    } else if (f[0] == "TEXT" && f.size() == 2) {
      info.texts.push_back(f[1]);
    } else if (f[0] == "PLOT" && f.size() == 3) {
      info.plots.emplace_back(f[1], std::stoi(f[2]));
    }
  }
  return info;
}

/// Render into dir/name; when the directory is kept, also the script as dir/name.gp.
inline RenderReport Draw(const ScratchDir& dir, const Figure& figure, const std::string& name,
                         const RenderOptions& options = {}) {
  if (dir.Kept()) {
    std::ofstream(dir.File(name + ".gp")) << GnuplotScript(figure, FormatFromPath(name), options);
  }
  return Render(figure, dir.File(name), options);
}

/// w logarithmically spaced from 10^a to 10^b.
/// A PNG of width x height pixels (checks the signature and the IHDR chunk).
inline void ExpectPng(const std::string& path, unsigned width, unsigned height) {
  const PngInfo png = ReadPng(path);
  EXPECT_TRUE(png.signature_ok) << path;
  ASSERT_TRUE(png.ihdr_ok) << path;
  EXPECT_EQ(png.width, width) << path;
  EXPECT_EQ(png.height, height) << path;
}

/// Every one of `texts` is a text element of the SVG.
inline void ExpectTexts(const SvgInfo& svg, const std::vector<std::string>& texts) {
  for (const auto& t : texts) EXPECT_TRUE(svg.HasText(t)) << "missing text: " << t;
}

/// How often `needle` occurs in `text`.
inline int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size()))
    ++n;
  return n;
}

inline std::vector<double> LogSpace(double a, double b, int n) {
  std::vector<double> w;
  for (int i = 0; i < n; ++i) w.push_back(std::pow(10.0, a + (b - a) * i / (n - 1)));
  return w;
}

/// L(s) = 1 / (s (s + 1) (s + 2)).
inline C Loop3(C s) {
  return 1.0 / (s * (s + 1.0) * (s + 2.0));
}

/// The gain crossover of Loop3: |L(jw)| = 1, i.e. x^3 + 5x^2 + 4x - 1 = 0 for x = w^2
/// (bisection on [0, 1], where the left side goes from -1 to 9).
inline double Loop3GainCrossover() {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    (x * x * x + 5 * x * x + 4 * x - 1 > 0 ? hi : lo) = x;
  }
  return std::sqrt(0.5 * (lo + hi));
}

/// Bode data of Loop3 with its margins: phase -90 - atan w - atan(w/2) deg (continuous, so
/// unwrapped), phase crossover w = sqrt 2 with |L| = 1/6 (GM = 20 log10 6 dB), gain crossover
/// from Loop3GainCrossover.
inline BodePlot Loop3Bode() {
  BodePlot b;
  b.omega_rad_s = LogSpace(-2, 2, 400);
  for (const double w : b.omega_rad_s) {
    b.magnitude_db.push_back(20.0 * std::log10(std::abs(Loop3({0.0, w}))));
    b.phase_deg.push_back(-90.0 - (std::atan(w) + std::atan(w / 2.0)) * 180.0 / kPi);
  }
  const double wgc = Loop3GainCrossover();
  b.gain_crossovers.push_back(
      {wgc, 180.0 - 90.0 - (std::atan(wgc) + std::atan(wgc / 2.0)) * 180.0 / kPi, -180.0});
  b.phase_crossovers.push_back({std::sqrt(2.0), 20.0 * std::log10(6.0), -180.0});
  return b;
}

/// Root locus of 1 / (s (s + 2)): s = -1 +- sqrt(1 - K). Branch 1 starts at 0 and leaves the
/// real axis upwards at the breakaway -1 (K = 1), branch 2 starts at -2 and goes down.
inline RootLocusPlot Loop2Locus() {
  RootLocusPlot p;
  p.branches.resize(2);
  for (int i = 0; i <= 400; ++i) {
    const double k = i < 200 ? i / 200.0 : std::pow(10.0, 2.0 * (i - 200) / 200.0);
    const C r = std::sqrt(C(1.0 - k, 0.0));
    const C up(-1.0 + r.real(), r.imag());  // r is real for K <= 1, +j sqrt(K - 1) above
    p.branches[0].s.push_back(up);
    p.branches[0].gain.push_back(k);
    p.branches[1].s.push_back(k <= 1.0 ? C(-1.0 - r.real(), 0.0) : std::conj(up));
    p.branches[1].gain.push_back(k);
  }
  p.open_loop_poles = {0.0, -2.0};
  p.asymptotes = RootLocusAsymptotes{-1.0, {90.0, 270.0}};
  p.breakaway_points = {{C(-1.0, 0.0), 1.0}};
  p.closed_loop_poles = {{2.0, {C(-1.0, 1.0), C(-1.0, -1.0)}}};
  return p;
}

/// Root locus of 1 / (s (s + 1) (s + 2)): with s = t - 1 the characteristic polynomial
/// s^3 + 3s^2 + 2s + K becomes t^3 - t + K, solved by Cardano's formula. Breakaway at
/// t = 1/sqrt 3 (s = -0.42265, K = 2 / (3 sqrt 3)), imaginary-axis crossing at w = sqrt 2 with
/// K = 6, asymptotes from -1 at 60, 180 and 300 deg.
inline RootLocusPlot Loop3Locus() {
  RootLocusPlot p;
  p.branches.resize(3);
  const double k_break = 2.0 / (3.0 * std::sqrt(3.0));
  const C omega3 = std::polar(1.0, 2.0 * kPi / 3.0);
  for (int i = 0; i <= 600; ++i) {
    const double k = i == 0 ? 0.0 : std::pow(10.0, -3.0 + 6.0 * i / 600.0);
    const C u = std::pow(C(-k / 2.0, 0.0) + std::sqrt(C(k * k / 4.0 - 1.0 / 27.0, 0.0)), 1.0 / 3.0);
    std::vector<C> s;
    for (int j = 0; j < 3; ++j) {
      const C uj = u * std::pow(omega3, j);
      s.push_back(k == 0.0 ? C(j == 0 ? 1.0 : (j == 1 ? 0.0 : -1.0), 0.0) - 1.0
                           : uj + 1.0 / (3.0 * uj) - 1.0);
    }
    // Branch 3: the real root left of -1 (s < -1); branches 1 and 2: the other two, ordered
    // by real part below the breakaway gain, by the sign of the imaginary part above it.
    std::sort(s.begin(), s.end(), [](C a, C b) { return a.real() < b.real(); });
    std::vector<C> rest = {s[1], s[2]};
    if (k > k_break) {
      if (rest[0].imag() < rest[1].imag()) std::swap(rest[0], rest[1]);
      rest[1] = std::conj(rest[0]);
    } else {
      rest[0] = C(s[2].real(), 0.0);
      rest[1] = C(s[1].real(), 0.0);
    }
    p.branches[0].s.push_back(rest[0]);
    p.branches[1].s.push_back(rest[1]);
    p.branches[2].s.push_back(C(s[0].real(), 0.0));
    for (auto& b : p.branches) b.gain.push_back(k);
  }
  p.open_loop_poles = {0.0, -1.0, -2.0};
  p.asymptotes = RootLocusAsymptotes{-1.0, {60.0, 180.0, 300.0}};
  p.breakaway_points = {{C(-1.0 + 1.0 / std::sqrt(3.0), 0.0), k_break}};
  p.axis_crossings = {{std::sqrt(2.0), 6.0}};
  return p;
}

}  // namespace locus::plots::testing
