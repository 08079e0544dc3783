// Frequency-response data (frd.hpp): construction, the interpolant, the curves at the given
// points.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/frd.hpp"

namespace locus {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// x reduced to (-180, 180].
double WrapDeg(double x) {
  double r = std::remainder(x, 360.0);
  if (r <= -180.0) r += 360.0;
  return r;
}

std::vector<double> Unwrap(const std::vector<double>& phase_deg) {
  std::vector<double> out(phase_deg.size());
  for (std::size_t i = 0; i < phase_deg.size(); ++i) {
    out[i] = i == 0 ? phase_deg[0] : out[i - 1] + WrapDeg(phase_deg[i] - phase_deg[i - 1]);
  }
  return out;
}

void Check(const FrequencyResponseData& d) {
  const std::string why = FrdProblem(d);
  if (!why.empty()) throw InputError({.input = d.name}, why);
}

// Index i of the interval [w_i, w_(i+1)] holding w and its t.
std::pair<std::size_t, double> Locate(const FrequencyResponseData& d, double w) {
  LOCUS_ASSERT(w >= d.omega_rad_s.front() && w <= d.omega_rad_s.back(),
               "FRD evaluated outside its data");
  const auto it = std::upper_bound(d.omega_rad_s.begin(), d.omega_rad_s.end(), w);
  std::size_t i = static_cast<std::size_t>(it - d.omega_rad_s.begin());
  i = i == 0 ? 0 : std::min(i - 1, d.Size() - 2);
  const double t =
      std::log(w / d.omega_rad_s[i]) / std::log(d.omega_rad_s[i + 1] / d.omega_rad_s[i]);
  return {i, t};
}

// The points of `d` inside [lo, hi] (both <= 0: all), as index range [first, last].
std::pair<std::size_t, std::size_t> Window(const FrequencyResponseData& d, double lo, double hi,
                                           FrequencyRange* range) {
  const double w0 = d.omega_rad_s.front(), w1 = d.omega_rad_s.back();
  range->rule = "the data: " + std::to_string(d.Size()) + " points of " + d.name;
  if (!(lo > 0.0) && !(hi > 0.0)) {
    range->lo_rad_s = w0;
    range->hi_rad_s = w1;
    return {0, d.Size() - 1};
  }
  const auto first = std::lower_bound(d.omega_rad_s.begin(), d.omega_rad_s.end(), lo);
  const auto last = std::upper_bound(d.omega_rad_s.begin(), d.omega_rad_s.end(), hi);
  if (!(lo < hi) || first == last) {
    throw InputError({.input = "--range", .text = locus::Format(lo) + ":" + locus::Format(hi)},
                     "no data point in the range: the data span " + locus::Format(w0) + " to " +
                         locus::Format(w1) + " rad/s");
  }
  range->lo_rad_s = lo;
  range->hi_rad_s = hi;
  range->rule = "given; " + range->rule;
  return {static_cast<std::size_t>(first - d.omega_rad_s.begin()),
          static_cast<std::size_t>(last - d.omega_rad_s.begin()) - 1};
}

}  // namespace

std::pair<double, double> FrequencyResponseData::PolarAt(double w) const {
  const auto [i, t] = Locate(*this, w);
  if (t == 0.0) return {magnitude_db[i], phase_deg[i]};
  if (t == 1.0) return {magnitude_db[i + 1], phase_deg[i + 1]};
  return {(1.0 - t) * magnitude_db[i] + t * magnitude_db[i + 1],
          (1.0 - t) * phase_deg[i] + t * phase_deg[i + 1]};
}

Complex FrequencyResponseData::At(double w) const {
  const auto [db, deg] = PolarAt(w);
  return std::polar(std::pow(10.0, db / 20.0), deg * kDegToRad);
}

std::string FrdProblem(const FrequencyResponseData& d) {
  const std::size_t n = d.omega_rad_s.size();
  if (d.magnitude_db.size() != n || d.phase_deg.size() != n || d.response.size() != n) {
    return "the columns have different lengths";
  }
  if (n < 2) return "frequency-response data need at least two points";
  for (std::size_t i = 0; i < n; ++i) {
    const std::string row = "row " + std::to_string(i) + ": ";
    const double w = d.omega_rad_s[i];
    if (!std::isfinite(w) || !(w > 0.0)) {
      return row + "omega_rad_s must be a finite number > 0, got " + locus::Format(w);
    }
    if (i > 0 && w == d.omega_rad_s[i - 1]) return row + "duplicate frequency " + locus::Format(w);
    if (i > 0 && !(w > d.omega_rad_s[i - 1])) return row + "omega_rad_s must increase";
    if (!std::isfinite(d.magnitude_db[i]) || !std::isfinite(d.phase_deg[i])) {
      return row + "the response must be finite and nonzero";
    }
  }
  return "";
}

FrequencyResponseData FrdFromPolar(std::vector<double> omega_rad_s,
                                   std::vector<double> magnitude_db,
                                   const std::vector<double>& phase_deg, std::string name) {
  FrequencyResponseData d;
  d.name = std::move(name);
  d.omega_rad_s = std::move(omega_rad_s);
  d.magnitude_db = std::move(magnitude_db);
  d.phase_deg = Unwrap(phase_deg);
  for (std::size_t i = 0; i < d.magnitude_db.size() && i < d.phase_deg.size(); ++i) {
    d.response.push_back(
        std::polar(std::pow(10.0, d.magnitude_db[i] / 20.0), d.phase_deg[i] * kDegToRad));
  }
  Check(d);
  return d;
}

FrequencyResponseData FrdFromComplex(std::vector<double> omega_rad_s,
                                     const std::vector<Complex>& response, std::string name) {
  FrequencyResponseData d;
  d.name = std::move(name);
  d.omega_rad_s = std::move(omega_rad_s);
  d.response = response;
  std::vector<double> raw;
  for (const Complex& l : response) {
    d.magnitude_db.push_back(20.0 * std::log10(std::abs(l)));
    raw.push_back(std::arg(l) / kDegToRad);
  }
  d.phase_deg = Unwrap(raw);
  Check(d);
  return d;
}

FrequencyResponseData FrdClosedLoopData(const FrequencyResponseData& d, ClosedLoopKind kind) {
  std::vector<Complex> f;
  for (const Complex& l : d.response) {
    f.push_back(kind == ClosedLoopKind::kSensitivity ? 1.0 / (1.0 + l) : l / (1.0 + l));
  }
  const std::string what = kind == ClosedLoopKind::kSensitivity ? "S" : "T";
  FrequencyResponseData out = FrdFromComplex(d.omega_rad_s, f, what + " of " + d.name);
  // Keep the branch of L's phase at the first point: arg T = arg L - arg(1 + L).
  const double shift =
      360.0 * std::round(((kind == ClosedLoopKind::kSensitivity ? 0.0 : d.phase_deg[0]) -
                          std::arg(1.0 + d.response[0]) / kDegToRad - out.phase_deg[0]) /
                         360.0);
  for (double& p : out.phase_deg) p += shift;
  return out;
}

BodeData FrdBode(const FrequencyResponseData& d, double lo, double hi) {
  BodeData out;
  const auto [first, last] = Window(d, lo, hi, &out.range);
  for (std::size_t i = first; i <= last; ++i) {
    out.omega_rad_s.push_back(d.omega_rad_s[i]);
    out.magnitude_db.push_back(d.magnitude_db[i]);
    out.phase_deg.push_back(d.phase_deg[i]);
  }
  out.base_points = static_cast<int>(last - first + 1);
  out.added_points = 0;
  out.notes.push_back(
      "frequency-response data: the given points only (the phase unwrapped along the rows, each "
      "step taken as its principal value)");
  return out;
}

NyquistData FrdNyquist(const FrequencyResponseData& d, double lo, double hi) {
  NyquistData out;
  const auto [first, last] = Window(d, lo, hi, &out.range);
  for (std::size_t i = first; i <= last; ++i) {
    out.omega_rad_s.push_back(d.omega_rad_s[i]);
    out.real.push_back(d.response[i].real());
    out.imag.push_back(d.response[i].imag());
  }
  out.base_points = static_cast<int>(last - first + 1);
  out.notes.push_back("frequency-response data: the given points only");
  return out;
}

}  // namespace locus
