// Shared by the response-based Bode (response_bode.cpp) and Margins (response_margins.cpp)
// (library-internal): the sample grid refined in ln w, the low-frequency order and the unwrapped
// phase along the grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "locus/frequency/response_function.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::detail::response {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Principal value of x in (-pi, pi].
inline double Wrap(double x) {
  double r = std::remainder(x, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

inline double Db(Complex l) {
  return 20.0 * std::log10(std::abs(l));
}

struct Sample {
  double w = 0.0;
  Complex l;
  double error = 0.0;  ///< estimated relative error of l (ResponseFunction::EvaluateWithError)
};

// The stated error estimate of a value, 0 where the response states none (NaN).
inline double StatedError(double estimate) {
  return std::isnan(estimate) ? 0.0 : estimate;
}

// A log grid over [lo, hi], refined where `split` says so (batches of midpoints, evaluated
// together so that a ResponseFunction can use its threads).
class Grid {
 public:
  Grid(const ResponseFunction& f, double lo, double hi, int points)
      : Grid(f, LogSpaced(lo, hi, points)) {}
  Grid(const ResponseFunction& f, const std::vector<double>& w) : f_(f) {
    std::vector<double> err;
    const std::vector<Complex> l = f_.EvaluateWithError(w, &err);
    for (std::size_t i = 0; i < w.size(); ++i)
      samples_.push_back({w[i], l[i], StatedError(err[i])});
    evaluations_ = static_cast<int>(w.size());
  }

  static std::vector<double> LogSpaced(double lo, double hi, int points) {
    std::vector<double> w(static_cast<std::size_t>(points));
    for (int i = 0; i < points; ++i) {
      w[static_cast<std::size_t>(i)] =
          std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * i / (points - 1));
    }
    w.back() = hi;
    return w;
  }

  template <typename Split>
  void Refine(const Split& split, int max_points) {
    for (;;) {
      std::vector<double> mids;
      for (std::size_t i = 0; i + 1 < samples_.size(); ++i) {
        const Sample& a = samples_[i];
        const Sample& b = samples_[i + 1];
        if (!split(a, b)) continue;
        if (b.w / a.w - 1.0 <= tol::kResponseMinRelWidth) {
          unresolved_ = true;
          continue;
        }
        mids.push_back(std::sqrt(a.w * b.w));
      }
      if (mids.empty()) return;
      if (static_cast<int>(samples_.size() + mids.size()) > max_points) {
        capped_ = true;
        return;
      }
      std::vector<double> err;
      const std::vector<Complex> l = f_.EvaluateWithError(mids, &err);
      evaluations_ += static_cast<int>(mids.size());
      for (std::size_t i = 0; i < mids.size(); ++i) {
        samples_.push_back({mids[i], l[i], StatedError(err[i])});
      }
      std::sort(samples_.begin(), samples_.end(),
                [](const Sample& x, const Sample& y) { return x.w < y.w; });
    }
  }

  const std::vector<Sample>& Samples() const { return samples_; }
  int Evaluations() const { return evaluations_; }
  bool Capped() const { return capped_; }
  bool Unresolved() const { return unresolved_; }

 private:
  const ResponseFunction& f_;
  std::vector<Sample> samples_;
  int evaluations_ = 0;
  bool capped_ = false;
  bool unresolved_ = false;
};

// Net number of poles at s = 0 (slope of ln|L| in ln w at the bottom), when integer-like.
inline std::optional<int> OriginOrder(const std::vector<Sample>& s, double* estimate) {
  const double slope = (std::log(std::abs(s[1].l)) - std::log(std::abs(s[0].l))) /
                       (std::log(s[1].w) - std::log(s[0].w));
  *estimate = -slope;
  if (!std::isfinite(slope)) return std::nullopt;
  const double q = std::round(-slope);
  if (std::abs(-slope - q) > tol::kResponseOriginSlope) return std::nullopt;
  return static_cast<int>(q);
}

// The unwrapped phase along the grid (radians): the first sample on the branch nearest
// -q pi/2, then principal steps.
inline std::vector<double> UnwrappedPhase(const std::vector<Sample>& s, int q) {
  std::vector<double> phi(s.size());
  const double target = -q * kPi / 2.0;
  phi[0] = target + Wrap(std::arg(s[0].l) - target);
  for (std::size_t i = 1; i < s.size(); ++i) {
    phi[i] = phi[i - 1] + Wrap(std::arg(s[i].l) - std::arg(s[i - 1].l));
  }
  return phi;
}

}  // namespace locus::detail::response
