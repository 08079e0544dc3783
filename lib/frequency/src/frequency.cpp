#include "locus/frequency/frequency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "crossing_search.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/tolerances.hpp"
#include "log_response.hpp"
#include "loop_factors.hpp"

namespace locus {

using namespace std::string_view_literals;  // append("..."sv): no strlen

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

namespace detail {

const TransferFunction& WithinOrderLimit(const TransferFunction& loop) {
  const int order = std::max(loop.Num().Degree(), loop.Den().Degree());
  if (order > tol::kFrequencyMaxOrder) {
    throw InputError({.input = "MODEL"},
                     "L has order " + std::to_string(order) + " (degree of " +
                         (loop.Num().Degree() >= loop.Den().Degree() ? "N" : "D") +
                         "): the frequency analyses take loops up to order " +
                         std::to_string(tol::kFrequencyMaxOrder) +
                         "; above, the certified crossover search cannot finish in bounded "
                         "time and memory, and an expanded polynomial's response is seldom "
                         "accurate: reduce the order of the model");
  }
  return loop;
}

}  // namespace detail

FrequencyEvaluator::FrequencyEvaluator(const TransferFunction& loop)
    : loop_(detail::WithinOrderLimit(loop)),
      factors_(std::make_shared<detail::LoopFactors>(detail::Factorize(loop))) {}

Complex FrequencyEvaluator::Response(double omega_rad_s) const {
  return loop_.FrequencyResponse(omega_rad_s);
}

double FrequencyEvaluator::LogMagnitude(double omega_rad_s) const {
  return detail::JwResponse(loop_, omega_rad_s).LogMagnitude();
}

double FrequencyEvaluator::MagnitudeDb(double omega_rad_s) const {
  return 20.0 / std::numbers::ln10 * LogMagnitude(omega_rad_s);
}

double FrequencyEvaluator::PhaseRad(double omega_rad_s) const {
  return detail::LoopPhaseRad(loop_, *factors_, omega_rad_s);
}

double FrequencyEvaluator::PhaseDeg(double omega_rad_s) const {
  return kRadToDeg * PhaseRad(omega_rad_s);
}

double FrequencyEvaluator::RootPhaseRad(double omega_rad_s, int side) const {
  return detail::RootPhase(*factors_, omega_rad_s, side);
}

int FrequencyEvaluator::DcPhaseQuarterTurns() const {
  return factors_->DcQuarterTurns();
}

std::vector<Complex> FrequencyEvaluator::Zeros() const {
  std::vector<Complex> out;
  out.reserve(static_cast<std::size_t>(factors_->origin_zeros) + factors_->terms.size());
  out.assign(static_cast<std::size_t>(factors_->origin_zeros), Complex(0.0, 0.0));
  for (const auto& t : factors_->terms) {
    if (t.sign > 0) out.emplace_back(t.re, t.im);
  }
  return out;
}

std::vector<Complex> FrequencyEvaluator::Poles() const {
  std::vector<Complex> out;
  out.reserve(static_cast<std::size_t>(factors_->origin_poles) + factors_->terms.size());
  out.assign(static_cast<std::size_t>(factors_->origin_poles), Complex(0.0, 0.0));
  for (const auto& t : factors_->terms) {
    if (t.sign < 0) out.emplace_back(t.re, t.im);
  }
  return out;
}

const std::string& FrequencyEvaluator::RootsMessage() const {
  return factors_->roots_message;
}

FrequencyRange DefaultFrequencyRange(const TransferFunction& loop) {
  return DefaultFrequencyRange(FrequencyEvaluator(loop));
}

namespace detail {

double LoopPhaseRad(const TransferFunction& g, const LoopFactors& f, double w) {
  const double root = RootPhase(f, w);
  if (f.zero_loop) return root;
  const Complex le = LogResponseAtJw(g, w);
  if (!std::isfinite(le.real())) return root;
  return root + std::remainder(le.imag() - root, 2.0 * kPi);
}

RangeAnalysis AnalyseRange(const LoopFactors& f, double lo_rad_s, double hi_rad_s) {
  RangeAnalysis out;
  // The smallest and largest natural frequency (NaturalFrequencies().front() and back(), without
  // the sorted copy).
  double min_r = std::numeric_limits<double>::infinity();
  double max_r = 0.0;
  for (const RootTerm& t : f.terms) {
    min_r = std::min(min_r, t.modulus);
    max_r = std::max(max_r, t.modulus);
  }
  if (lo_rad_s > 0.0) {
    out.range = {lo_rad_s, hi_rad_s, "given", false};
    out.low_start_rad_s = lo_rad_s;
    out.low = AnalyseLowTail(f, lo_rad_s);
    out.high_start_rad_s = f.delay_s > 0.0 ? std::max(2.0 * max_r, lo_rad_s) : hi_rad_s;
    out.high = AnalyseHighTail(f, out.high_start_rad_s);
    return out;
  }
  FrequencyRange& r = out.range;
  const double decades = std::pow(10.0, tol::kRangeDecades);
  static const std::string dec = locus::Format(std::pow(10.0, tol::kRangeDecades));  // a constant
  if (f.zero_loop) {
    r.lo_rad_s = 1.0 / decades;
    r.hi_rad_s = decades;
    r.rule = "L = 0: 1/" + dec + " to " + dec + " rad/s";
    return out;
  }
  if (!f.terms.empty()) {
    r.lo_rad_s = min_r / decades;
    r.hi_rad_s = max_r * decades;
    std::string& rule = r.rule;  // one buffer, appended to (the sums' temporaries cost more)
    rule.reserve(384);           // room for the delay's and the certificate's parts below
    rule.append("1/"sv).append(dec).append(" x the smallest ("sv).append(locus::Format(min_r));
    rule.append(" rad/s) to "sv).append(dec).append(" x the largest ("sv);
    rule.append(locus::Format(max_r)).append(" rad/s) natural frequency of the poles and zeros"sv);
  } else {
    std::vector<double> refs;
    std::string why;
    if (f.OriginOrder() != 0) {
      refs.push_back(std::pow(std::abs(f.gain), -1.0 / f.OriginOrder()));
      why = "the gain crossover " + locus::Format(refs.back()) + " rad/s of k s^q";
    }
    if (f.delay_s > 0.0) {
      refs.push_back(1.0 / f.delay_s);
      why += std::string(why.empty() ? "" : " and ") + "1/T = " + locus::Format(refs.back()) +
             " rad/s";
    }
    if (refs.empty()) {
      refs.push_back(1.0);
      why = "1 rad/s (no dynamics)";
    }
    const auto [mn, mx] = std::minmax_element(refs.begin(), refs.end());
    r.lo_rad_s = *mn / decades;
    r.hi_rad_s = *mx * decades;
    r.rule = "1/" + dec + " to " + dec + " x " + why;
  }
  std::vector<std::string> widened;
  out.low_start_rad_s = r.lo_rad_s;
  out.low = AnalyseLowTail(f, r.lo_rad_s);
  const LowTail& low = out.low;
  if (low.gain_certified && low.gain_eps_rad_s < r.lo_rad_s) {
    r.lo_rad_s = low.gain_eps_rad_s;
    widened.push_back("down to " + locus::Format(r.lo_rad_s) + " rad/s (gain bound)");
  }
  if (low.phase_certified && low.phase_eps_rad_s < r.lo_rad_s) {
    r.lo_rad_s = low.phase_eps_rad_s;
    widened.push_back("down to " + locus::Format(r.lo_rad_s) + " rad/s (phase bound)");
  }
  if (!low.gain_certified || !low.phase_certified) r.certified = false;
  out.high_start_rad_s = f.delay_s > 0.0 ? std::max(2.0 * max_r, r.lo_rad_s) : r.hi_rad_s;
  out.high = AnalyseHighTail(f, out.high_start_rad_s);
  const HighTail& high = out.high;
  if (f.delay_s > 0.0) {
    const double turns = (2.0 * tol::kDelayTurnsShown + 1.0) * kPi / f.delay_s;
    double top = turns;
    const bool gain_top = high.gain_certified && high.gain_w_rad_s > top;
    if (gain_top) top = high.gain_w_rad_s;
    if (!high.gain_certified) r.certified = false;
    r.hi_rad_s = top;
    // Appended in place (the temporaries of a sum cost more).
    r.rule.append("; with the delay the top is "sv);
    if (gain_top) {
      r.rule.append(locus::Format(top)).append(" rad/s, beyond which |L| < 1 (gain bound)"sv);
    } else {
      r.rule.append("(2*"sv)
          .append(std::to_string(tol::kDelayTurnsShown))
          .append(" + 1) pi/T = "sv);
      r.rule.append(locus::Format(turns)).append(" rad/s"sv);
    }
    r.rule.append(": the delay gives infinitely many phase crossovers beyond"sv);
  } else {
    if (high.gain_certified && high.gain_w_rad_s > r.hi_rad_s) {
      r.hi_rad_s = high.gain_w_rad_s;
      widened.push_back("up to " + locus::Format(r.hi_rad_s) + " rad/s (gain bound)");
    }
    if (high.phase_certified && high.phase_w_rad_s > r.hi_rad_s) {
      r.hi_rad_s = high.phase_w_rad_s;
      widened.push_back("up to " + locus::Format(r.hi_rad_s) + " rad/s (phase bound)");
    }
    if (!high.gain_certified || !high.phase_certified) r.certified = false;
  }
  if (!widened.empty()) {
    r.rule += "; widened";
    for (const auto& w : widened) r.rule.append(" "sv).append(w);
  }
  if (f.delay_s > 0.0) {
    r.rule += r.certified ? "; every gain crossover lies inside (certified bounds)"
                          : "; gain crossovers outside the range could not be excluded";
  } else {
    r.rule += r.certified ? "; no crossover lies outside (certified bounds)"
                          : "; crossovers outside the range could not be excluded";
  }
  return out;
}

}  // namespace detail

FrequencyRange DefaultFrequencyRange(const FrequencyEvaluator& loop) {
  return detail::AnalyseRange(detail::FactorsAccess::Of(loop), 0.0, 0.0).range;
}

bool BodeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const bool given = omega_min_rad_s > 0.0 || omega_max_rad_s > 0.0;
  if (given || std::isnan(omega_min_rad_s) || std::isnan(omega_max_rad_s)) {
    if (!std::isfinite(omega_min_rad_s) || !std::isfinite(omega_max_rad_s) ||
        omega_min_rad_s <= 0.0 || omega_max_rad_s <= 0.0) {
      return fail("omega_min_rad_s and omega_max_rad_s must both be finite and > 0");
    }
    if (!(omega_min_rad_s < omega_max_rad_s)) {
      return fail("omega_min_rad_s must be below omega_max_rad_s");
    }
  }
  if (points == 1 || points > tol::kBodeMaxPoints) {
    return fail("points must be between 2 and " + std::to_string(tol::kBodeMaxPoints));
  }
  return true;
}

BodeData Bode(const TransferFunction& loop, const BodeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "BodeOptions"}, why);
  const FrequencyEvaluator ev(loop);
  const detail::LoopFactors& f = detail::FactorsAccess::Of(ev);
  BodeData out;
  out.range = detail::AnalyseRange(f, options.omega_min_rad_s, options.omega_max_rad_s).range;
  const double lo = out.range.lo_rad_s;
  const double hi = out.range.hi_rad_s;
  const int n = options.points > 0 ? options.points : tol::kBodeDefaultPoints;
  std::vector<double> w;
  for (int i = 0; i < n; ++i) w.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  w.front() = lo;
  w.back() = hi;
  out.base_points = n;
  if (options.adaptive) {
    for (const detail::RootTerm& t : f.terms) {
      const double a = std::abs(t.re);
      const double mod = std::hypot(t.re, t.im);
      if (t.im <= 0.0 || a >= tol::kBodeResonanceDamping * mod) continue;
      for (double c : {0.0, 0.25, -0.25, 0.5, -0.5, 1.0, -1.0, 2.0, -2.0, 4.0, -4.0}) {
        w.push_back(t.im + c * a);
      }
    }
    detail::SearchRequest req;
    req.lo_rad_s = lo;
    req.hi_rad_s = hi;
    req.gain_lo_rad_s = lo;
    req.gain_hi_rad_s = hi;
    req.phase_lo_rad_s = lo;
    req.phase_hi_rad_s = hi;
    // A delay turns the phase by pi every pi/T rad/s: the crossovers the grid is refined
    // around are searched up to tol::kSearchMaxDelayHalfTurns half-turns (as in Margins),
    // and at most tol::kBodeMaxPoints points are added for them; a delay of 1e6 s would
    // otherwise set one search interval and five points per 3e-6 rad/s.
    if (f.delay_s > 0.0) {
      const double cap = lo + tol::kSearchMaxDelayHalfTurns * std::numbers::pi / f.delay_s;
      if (hi > cap) {
        req.hi_rad_s = std::max(cap, lo);
        req.gain_hi_rad_s = req.phase_hi_rad_s = req.hi_rad_s;
        out.notes.push_back("the delay turns the phase by more than " +
                            locus::Format(tol::kSearchMaxDelayHalfTurns) +
                            " half-turns in the range: the grid is refined around the "
                            "crossovers up to " +
                            locus::Format(req.hi_rad_s) + " rad/s only");
      }
    }
    const detail::SearchResult found = detail::FindCrossings(ev, req);
    const std::size_t budget = static_cast<std::size_t>(tol::kBodeMaxPoints);
    bool crossings_capped = false;
    for (const auto* list : {&found.gain, &found.phase}) {
      for (const detail::Crossing& c : *list) {
        if (w.size() + 5 > budget) {
          crossings_capped = true;
          break;
        }
        for (double rel : {0.0, 0.005, -0.005, 0.02, -0.02}) w.push_back(c.omega_rad_s * (1 + rel));
      }
    }
    if (crossings_capped) {
      out.notes.push_back("the points around the crossovers stopped at " +
                          std::to_string(tol::kBodeMaxPoints) + " (tol::kBodeMaxPoints)");
    }
    out.notes.insert(out.notes.end(), found.notes.begin(), found.notes.end());
  }
  auto on_axis = [&](double x) {
    return std::any_of(f.axis_modes.begin(), f.axis_modes.end(),
                       [&](const detail::AxisMode& m) { return m.omega_rad_s == x; });
  };
  std::erase_if(w, [&](double x) { return !(x >= lo && x <= hi) || on_axis(x); });
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end()), w.end());
  // An end of the range on a j omega axis pole has no finite point: say so, with the ends the
  // curve actually has, instead of starting silently elsewhere.
  for (const double end : {lo, hi}) {
    if (on_axis(end) && !w.empty()) {
      out.notes.push_back("the range's " + std::string(end == lo ? "lower" : "upper") + " end " +
                          locus::Format(end) +
                          " rad/s is a pole on the j omega axis (|L| is infinite there): the "
                          "curve runs from " +
                          locus::Format(w.front()) + " to " + locus::Format(w.back()) + " rad/s");
    }
  }
  std::vector<double> mag(w.size());
  std::vector<double> ph(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    mag[i] = ev.MagnitudeDb(w[i]);
    ph[i] = ev.PhaseDeg(w[i]);
  }
  if (options.adaptive) {
    auto spans_axis = [&](double a, double b) {
      return std::any_of(f.axis_modes.begin(), f.axis_modes.end(), [&](const detail::AxisMode& m) {
        return m.omega_rad_s > a && m.omega_rad_s < b;
      });
    };
    bool changed = true;
    while (changed && static_cast<int>(w.size()) < tol::kBodeMaxPoints) {
      changed = false;
      std::vector<double> nw;
      std::vector<double> nm;
      std::vector<double> np;
      for (std::size_t i = 0; i < w.size(); ++i) {
        nw.push_back(w[i]);
        nm.push_back(mag[i]);
        np.push_back(ph[i]);
        if (i + 1 == w.size()) break;
        const bool coarse = std::abs(ph[i + 1] - ph[i]) > tol::kBodeMaxPhaseStepDeg ||
                            std::abs(mag[i + 1] - mag[i]) > tol::kBodeMaxMagnitudeStepDb;
        if (coarse && w[i + 1] > w[i] * (1.0 + 1e-9) && !spans_axis(w[i], w[i + 1]) &&
            static_cast<int>(w.size() + nw.size() - i) < tol::kBodeMaxPoints) {
          const double m = std::sqrt(w[i] * w[i + 1]);
          nw.push_back(m);
          nm.push_back(ev.MagnitudeDb(m));
          np.push_back(ev.PhaseDeg(m));
          changed = true;
        }
      }
      w.swap(nw);
      mag.swap(nm);
      ph.swap(np);
    }
    if (static_cast<int>(w.size()) >= tol::kBodeMaxPoints) {
      out.notes.push_back("refinement stopped at " + std::to_string(tol::kBodeMaxPoints) +
                          " points (tol::kBodeMaxPoints)");
    }
  }
  out.omega_rad_s = std::move(w);
  out.magnitude_db = std::move(mag);
  out.phase_deg = std::move(ph);
  out.added_points = static_cast<int>(out.omega_rad_s.size()) - out.base_points;
  out.notes.insert(out.notes.begin(), "range: " + out.range.rule);
  if (f.delay_s > 0.0) {
    out.notes.push_back("phase includes the exact delay -omega*" + locus::Format(f.delay_s) + " s");
  }
  if (!f.roots_converged) out.notes.push_back("root computation: " + f.roots_message);
  return out;
}

}  // namespace locus
