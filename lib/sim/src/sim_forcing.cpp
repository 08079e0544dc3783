// Forcing of the simulation: the sum-of-sines design and CSV signals (sim.hpp).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/read_file.hpp"
#include "locus/sim/sim.hpp"

namespace locus::sim {
namespace {

bool IsPrime(int n) {
  if (n < 2) return false;
  for (int d = 2; d * d <= n; ++d) {
    if (n % d == 0) return false;
  }
  return true;
}

/// The prime in [lo, hi] nearest to `target` that is not in `used` (ties: the smaller); 0 when
/// there is none.
int NearestUnusedPrime(int target, int lo, int hi, const std::set<int>& used) {
  for (int d = 0; target - d >= lo || target + d <= hi; ++d) {
    const int below = target - d;
    const int above = target + d;
    if (below >= lo && below <= hi && IsPrime(below) && !used.contains(below)) return below;
    if (above >= lo && above <= hi && IsPrime(above) && !used.contains(above)) return above;
  }
  return 0;
}

/// How many primes lie in [lo, hi], counting no further than `enough`.
int CountPrimes(int lo, int hi, int enough) {
  int n = 0;
  for (int c = std::max(lo, 2); c <= hi && n < enough; ++c) n += IsPrime(c) ? 1 : 0;
  return n;
}

bool ParseDouble(const std::string& text, double* out) {
  std::size_t b = text.find_first_not_of(" \t\r");
  std::size_t e = text.find_last_not_of(" \t\r");
  if (b == std::string::npos) return false;
  const std::string t = text.substr(b, e - b + 1);
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && errno != ERANGE && std::isfinite(*out);
}

}  // namespace

bool SumOfSinesDesign::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (components < 1) return fail("components must be >= 1");
  if (components > kMaxSumOfSinesComponents) {
    return fail("components must be at most " + std::to_string(kMaxSumOfSinesComponents));
  }
  if (!(std::isfinite(omega_min_rad_s) && omega_min_rad_s > 0.0)) {
    return fail("omega_min_rad_s must be finite and > 0");
  }
  if (!(std::isfinite(omega_max_rad_s) && omega_max_rad_s >= omega_min_rad_s)) {
    return fail("omega_max_rad_s must be finite and >= omega_min_rad_s");
  }
  if (components > 1 && !(omega_max_rad_s > omega_min_rad_s)) {
    return fail("omega_max_rad_s must exceed omega_min_rad_s for more than one component");
  }
  if (!(std::isfinite(shelf_rad_s) && shelf_rad_s > 0.0)) {
    return fail("shelf_rad_s must be finite and > 0");
  }
  if (!(std::isfinite(amplitude) && amplitude > 0.0)) return fail("amplitude must be > 0");
  if (!(std::isfinite(high_ratio) && high_ratio > 0.0)) return fail("high_ratio must be > 0");
  return true;
}

std::vector<SineComponent> DesignSumOfSines(const SumOfSinesDesign& design, double window_s) {
  std::string why;
  if (!design.IsValid(&why)) throw InputError({.input = "sum of sines"}, why);
  if (!(std::isfinite(window_s) && window_s > 0.0)) {
    throw InputError({.input = "sum of sines", .text = locus::Format(window_s)},
                     "the measurement window must be > 0 s");
  }
  const double base = 2.0 * std::numbers::pi / window_s;  // rad/s per cycle in the window
  // The cycle counts of the frequency bins (width `base`) that the band covers, from the bin
  // of omega_min to the bin of omega_max: every component is one of their primes, so the sines
  // stay inside the band they were given, to within half a bin at its ends.
  const double lo_cycles = std::round(design.omega_min_rad_s / base);
  const double hi_cycles = std::round(design.omega_max_rad_s / base);
  if (hi_cycles > 1e8) {
    throw InputError({.input = "sum of sines", .text = locus::Format(design.omega_max_rad_s)},
                     "too many cycles in the window for a component");
  }
  const int lo = static_cast<int>(std::max(lo_cycles, 2.0));
  const int hi = static_cast<int>(hi_cycles);
  const int n = design.components;
  const int available = CountPrimes(lo, hi, n);
  if (available < n) {
    throw InputError({.input = "sum of sines", .text = std::to_string(n)},
                     "components: " + std::to_string(n) +
                         " sines need as many distinct prime cycle counts in the band " +
                         locus::Format(design.omega_min_rad_s) + " to " +
                         locus::Format(design.omega_max_rad_s) + " rad/s, but a window of " +
                         locus::Format(window_s) + " s (frequency bins of " + locus::Format(base) +
                         " rad/s) holds only " + std::to_string(available) +
                         ": fewer components, a longer window (--time) or a wider band");
  }
  std::vector<SineComponent> out;
  std::set<int> used;
  for (int i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    const double omega =
        design.omega_min_rad_s * std::pow(design.omega_max_rad_s / design.omega_min_rad_s, f);
    const double target =
        std::clamp(std::round(omega / base), static_cast<double>(lo), static_cast<double>(hi));
    const int cycles = NearestUnusedPrime(static_cast<int>(target), lo, hi, used);
    LOCUS_ASSERT(cycles != 0, "the band holds as many unused primes as components remain");
    used.insert(cycles);
    const double w = cycles * base;
    const double amp =
        w <= design.shelf_rad_s ? design.amplitude : design.amplitude * design.high_ratio;
    const double k = static_cast<double>(i + 1);
    out.push_back({cycles, amp, -std::numbers::pi * k * (k - 1.0) / n});
  }
  std::sort(out.begin(), out.end(),
            [](const SineComponent& a, const SineComponent& b) { return a.cycles < b.cycles; });
  return out;
}

Forcing ParseForcingCsv(const std::string& text, const std::string& name) {
  Forcing f;
  f.description = "CSV signal " + name + " (linear interpolation)";
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1) continue;  // header
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::size_t comma = line.find(',');
    double t = 0.0;
    double v = 0.0;
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos ||
        !ParseDouble(line.substr(0, comma), &t) || !ParseDouble(line.substr(comma + 1), &v)) {
      throw InputError({.input = name, .line = line_no, .text = line},
                       "expected two finite numbers time_s,value");
    }
    if (!f.signal_time_s.empty() && !(t > f.signal_time_s.back())) {
      throw InputError({.input = name, .line = line_no, .text = line},
                       "time_s must increase from row to row");
    }
    f.signal_time_s.push_back(t);
    f.signal_value.push_back(v);
  }
  if (f.signal_time_s.size() < 2) {
    throw InputError({.input = name},
                     "a forcing CSV needs a header line and at least two rows time_s,value");
  }
  return f;
}

Forcing LoadForcingCsv(const std::string& path) {
  return ParseForcingCsv(ReadRegularFile(path, "forcing file"), path);
}

}  // namespace locus::sim
