// Validity checks of the figure structs.
#include <cmath>
#include <set>

#include "locus/plots/figure.hpp"

namespace locus::plots {
namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why != nullptr) *why = message;
  return false;
}

bool SameSize(std::size_t n, std::size_t m, const char* a, const char* b, std::string* why) {
  if (n == m) return true;
  return Fail(why, std::string(a) + " has " + std::to_string(n) + " values but " + b + " has " +
                       std::to_string(m));
}

bool RangeOk(const std::optional<AxisRange>& r, const char* name, std::string* why,
             bool positive = false) {
  if (!r) return true;
  if (!std::isfinite(r->min) || !std::isfinite(r->max) || !(r->min < r->max)) {
    return Fail(why, std::string(name) + " must have finite min < max");
  }
  if (positive && !(r->min > 0.0)) {
    return Fail(why, std::string(name) + " is on a logarithmic axis: min must be > 0");
  }
  return true;
}

bool FrequenciesOk(const std::vector<double>& omega, std::string* why) {
  for (std::size_t i = 0; i < omega.size(); ++i) {
    if (!std::isfinite(omega[i]) || !(omega[i] > 0.0)) {
      return Fail(why, "omega_rad_s[" + std::to_string(i) + "] must be finite and > 0");
    }
    if (i > 0 && !(omega[i] > omega[i - 1])) {
      return Fail(why, "omega_rad_s must increase (index " + std::to_string(i) + ")");
    }
  }
  return true;
}

bool MinPoints(std::size_t n, const char* what, std::string* why) {
  if (n >= 2) return true;
  return Fail(why, std::string(what) + " needs at least 2 points, has " + std::to_string(n));
}

bool Finite(std::complex<double> z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag());
}

/// A curve gnuplot can draw: at least two points whose coordinates are all finite.
bool Drawable(std::size_t finite_points, const std::string& what, std::string* why) {
  if (finite_points >= 2) return true;
  return Fail(why, what + " has " + std::to_string(finite_points) +
                       " finite points; a curve needs at least 2");
}

std::size_t CountFinite(const std::vector<double>& v) {
  std::size_t n = 0;
  for (const double x : v) n += std::isfinite(x) ? 1 : 0;
  return n;
}

}  // namespace

bool BodePlot::IsValid(std::string* why) const {
  if (!MinPoints(omega_rad_s.size(), "the Bode curve", why)) return false;
  if (!SameSize(omega_rad_s.size(), magnitude_db.size(), "omega_rad_s", "magnitude_db", why) ||
      !SameSize(omega_rad_s.size(), phase_deg.size(), "omega_rad_s", "phase_deg", why) ||
      !FrequenciesOk(omega_rad_s, why) ||
      !Drawable(CountFinite(magnitude_db), "magnitude_db", why) ||
      !Drawable(CountFinite(phase_deg), "phase_deg", why)) {
    return false;
  }
  for (const auto& g : gain_crossovers) {
    if (!(g.omega_rad_s > 0.0) || !std::isfinite(g.omega_rad_s) ||
        !std::isfinite(g.phase_margin_deg) || !std::isfinite(g.reference_phase_deg)) {
      return Fail(why, "a gain crossover needs finite omega_rad_s > 0, phase margin, reference");
    }
  }
  for (const auto& p : phase_crossovers) {
    if (!(p.omega_rad_s > 0.0) || !std::isfinite(p.omega_rad_s) ||
        !std::isfinite(p.gain_margin_db) || !std::isfinite(p.phase_deg)) {
      return Fail(why, "a phase crossover needs finite omega_rad_s > 0, gain margin, phase");
    }
  }
  for (std::size_t c = 0; c < extra_curves.size(); ++c) {
    const BodeCurve& e = extra_curves[c];
    const std::string name = "extra_curves[" + std::to_string(c) + "]";
    if (!MinPoints(e.omega_rad_s.size(), name.c_str(), why) ||
        !SameSize(e.omega_rad_s.size(), e.magnitude_db.size(), "its omega_rad_s", "magnitude_db",
                  why) ||
        !SameSize(e.omega_rad_s.size(), e.phase_deg.size(), "its omega_rad_s", "phase_deg", why) ||
        !FrequenciesOk(e.omega_rad_s, why)) {
      return false;
    }
    if (e.line_type < 0 || e.line_type > 8) return Fail(why, name + ".line_type must be 0..8");
  }
  return RangeOk(omega_range_rad_s, "omega_range_rad_s", why, true) &&
         RangeOk(magnitude_range_db, "magnitude_range_db", why) &&
         RangeOk(phase_range_deg, "phase_range_deg", why);
}

bool NyquistPlot::IsValid(std::string* why) const {
  if (!MinPoints(response.size(), "the Nyquist curve", why)) return false;
  if (!SameSize(omega_rad_s.size(), response.size(), "omega_rad_s", "response", why) ||
      !FrequenciesOk(omega_rad_s, why)) {
    return false;
  }
  std::size_t finite = 0;
  for (const auto& z : response) finite += Finite(z) ? 1 : 0;
  if (!Drawable(finite, "response", why)) return false;
  return RangeOk(real_range, "real_range", why) && RangeOk(imag_range, "imag_range", why);
}

std::vector<double> DefaultMCirclesDb() {
  return {6.0, 3.0, 1.0, 0.5, 0.0, -1.0, -3.0, -6.0, -12.0};
}

bool NicholsPlot::IsValid(std::string* why) const {
  if (!MinPoints(phase_deg.size(), "the Nichols curve", why)) return false;
  if (!SameSize(omega_rad_s.size(), phase_deg.size(), "omega_rad_s", "phase_deg", why) ||
      !SameSize(omega_rad_s.size(), magnitude_db.size(), "omega_rad_s", "magnitude_db", why) ||
      !FrequenciesOk(omega_rad_s, why)) {
    return false;
  }
  std::size_t finite = 0;
  for (std::size_t i = 0; i < phase_deg.size(); ++i) {
    finite += std::isfinite(phase_deg[i]) && std::isfinite(magnitude_db[i]) ? 1 : 0;
  }
  if (!Drawable(finite, "the Nichols curve", why)) return false;
  for (const double m : m_circles_db) {
    if (!std::isfinite(m)) return Fail(why, "m_circles_db values must be finite");
  }
  return RangeOk(phase_range_deg, "phase_range_deg", why) &&
         RangeOk(magnitude_range_db, "magnitude_range_db", why);
}

bool RootLocusPlot::IsValid(std::string* why) const {
  // No branches is a pole-zero map (locus pzmap): it needs a marker to draw.
  if (branches.empty() && open_loop_poles.empty() && open_loop_zeros.empty() &&
      closed_loop_poles.empty()) {
    return Fail(why, "the root locus has no branches and no poles or zeros");
  }
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const auto& br = branches[b];
    const std::string name = "branch " + std::to_string(b + 1);
    if (!SameSize(br.s.size(), br.gain.size(), (name + " s").c_str(), "its gain", why)) {
      return false;
    }
    if (!MinPoints(br.s.size(), name.c_str(), why)) return false;
    std::size_t finite = 0;
    for (const auto& z : br.s) finite += Finite(z) ? 1 : 0;
    if (!Drawable(finite, name, why)) return false;
    for (std::size_t i = 0; i < br.gain.size(); ++i) {
      if (std::isnan(br.gain[i]) || br.gain[i] < 0.0 || (i > 0 && br.gain[i] < br.gain[i - 1])) {
        return Fail(why, name + ": gains must be >= 0 and non-decreasing (index " +
                             std::to_string(i) + ")");
      }
    }
    if (!SameSize(br.mark_s.size(), br.mark_gain.size(), (name + " mark_s").c_str(),
                  "its mark_gain", why)) {
      return false;
    }
    for (double g : br.mark_gain) {
      if (!(g > 0.0) || !std::isfinite(g)) return Fail(why, name + ": mark gains must be > 0");
    }
  }
  for (std::size_t b = 0; b < comparison_branches.size(); ++b) {
    const auto& br = comparison_branches[b];
    const std::string name = "comparison branch " + std::to_string(b + 1);
    if (!SameSize(br.s.size(), br.gain.size(), (name + " s").c_str(), "its gain", why)) {
      return false;
    }
    if (!MinPoints(br.s.size(), name.c_str(), why)) return false;
  }
  if (!comparison_branches.empty() && (comparison_label.empty() || branches_label.empty())) {
    return Fail(why, "comparison branches need comparison_label and branches_label (key entries)");
  }
  for (const auto& z : open_loop_poles) {
    if (!Finite(z)) return Fail(why, "open-loop poles must be finite");
  }
  for (const auto& z : open_loop_zeros) {
    if (!Finite(z)) return Fail(why, "open-loop zeros must be finite");
  }
  if (asymptotes) {
    if (!std::isfinite(asymptotes->centroid_1_s)) {
      return Fail(why, "the asymptote centroid must be finite");
    }
    for (const double a : asymptotes->angles_deg) {
      if (!std::isfinite(a)) return Fail(why, "asymptote angles must be finite");
    }
  }
  for (const auto& b : breakaway_points) {
    if (!Finite(b.s) || !std::isfinite(b.gain)) {
      return Fail(why, "breakaway points must be finite");
    }
  }
  for (const auto& c : axis_crossings) {
    if (!std::isfinite(c.omega_rad_s) || c.omega_rad_s < 0.0 || !std::isfinite(c.gain)) {
      return Fail(why, "axis crossings need finite omega_rad_s >= 0 and gain");
    }
  }
  if (closed_loop_poles.size() > 4) {
    return Fail(why, "at most 4 sets of closed-loop poles (one marker shape each)");
  }
  for (const auto& set : closed_loop_poles) {
    if (!std::isfinite(set.gain)) return Fail(why, "closed-loop pole gains must be finite");
    for (const auto& p : set.poles) {
      if (!Finite(p)) return Fail(why, "closed-loop poles must be finite");
    }
  }
  for (const double z : damping_ratios) {
    if (!(z > 0.0 && z < 1.0)) return Fail(why, "damping ratios must be in (0, 1)");
  }
  for (const double w : natural_frequencies_rad_s) {
    if (!(w > 0.0) || !std::isfinite(w)) {
      return Fail(why, "natural frequencies must be finite and > 0");
    }
  }
  if (real_range_1_s.has_value() != imag_range_rad_s.has_value()) {
    return Fail(why, "give both real_range_1_s and imag_range_rad_s, or neither");
  }
  return RangeOk(real_range_1_s, "real_range_1_s", why) &&
         RangeOk(imag_range_rad_s, "imag_range_rad_s", why);
}

bool TimePlot::IsValid(std::string* why) const {
  if (signals.empty()) return Fail(why, "the time plot has no signals");
  std::set<std::string> units;
  for (std::size_t k = 0; k < signals.size(); ++k) {
    const auto& sig = signals[k];
    const std::string name = "signal " + std::to_string(k + 1) + " ('" + sig.label + "')";
    if (!SameSize(sig.time_s.size(), sig.value.size(), (name + " time_s").c_str(), "its value",
                  why) ||
        !MinPoints(sig.time_s.size(), name.c_str(), why) ||
        !Drawable(CountFinite(sig.value), name, why)) {
      return false;
    }
    for (std::size_t i = 0; i < sig.time_s.size(); ++i) {
      if (!std::isfinite(sig.time_s[i]) || (i > 0 && !(sig.time_s[i] > sig.time_s[i - 1]))) {
        return Fail(
            why, name + ": time_s must be finite and increasing (index " + std::to_string(i) + ")");
      }
    }
    units.insert(sig.unit);
  }
  if (units.size() > 2) {
    return Fail(why, "the signals have " + std::to_string(units.size()) +
                         " different units; a time plot has two axes at most");
  }
  return RangeOk(time_range_s, "time_range_s", why) && RangeOk(value_range, "value_range", why);
}

bool IsValid(const Figure& figure, std::string* why) {
  return std::visit([why](const auto& plot) { return plot.IsValid(why); }, figure);
}

}  // namespace locus::plots
