// Fits of the simplified pilot forms of Table 2 (and the AP1 lead-lag) to a describing function:
// separable least squares on ln Y (see FitPilotForm in paper_study.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/detail/brent.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/paper/paper_study.hpp"
#include "locus/paper/tolerances.hpp"
#include "paper_detail.hpp"

namespace locus::pilot {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / kPi;
/// Slopes: central difference in ln omega with this step (truncation ~h^2, rounding ~eps/h).
constexpr double kSlopeStep = 1e-4;

std::string FormName(bool lead, bool lag) {
  std::string s = "K_p";
  if (lead) s += " (T_L s + 1)";
  s += " exp(-tau_e s)";
  if (lag) s += "/(T_I s + 1)";
  return s;
}

struct Sample {
  double omega = 0.0;
  double log_magnitude = 0.0;
  double phase = 0.0;  // rad, unwrapped
};

// ln|R| and arg R of R = (1 + j w T_L)^a / (1 + j w T_I)^b.
void RationalPart(double w, bool lead, double t_lead, bool lag, double t_lag, double* log_mag,
                  double* phase) {
  *log_mag = 0.0;
  *phase = 0.0;
  if (lead) {
    *log_mag += 0.5 * std::log1p((w * t_lead) * (w * t_lead));
    *phase += std::atan(w * t_lead);
  }
  if (lag) {
    *log_mag -= 0.5 * std::log1p((w * t_lag) * (w * t_lag));
    *phase -= std::atan(w * t_lag);
  }
}

struct Projection {
  double log_gain = 0.0;
  double tau = 0.0;
  double objective = 0.0;
};

// For fixed time constants: ln K_p and tau_e by linear least squares, and the residual sum.
Projection Project(const std::vector<Sample>& data, bool lead, double t_lead, bool lag,
                   double t_lag) {
  double sum_mag = 0.0, sum_w_phase = 0.0, sum_w2 = 0.0;
  std::vector<double> lm(data.size()), ph(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    RationalPart(data[i].omega, lead, t_lead, lag, t_lag, &lm[i], &ph[i]);
    sum_mag += data[i].log_magnitude - lm[i];
    // arg Y = -tau w + arg R  =>  tau = sum w (arg R - arg Y) / sum w^2.
    sum_w_phase += data[i].omega * (ph[i] - data[i].phase);
    sum_w2 += data[i].omega * data[i].omega;
  }
  Projection p;
  p.log_gain = sum_mag / static_cast<double>(data.size());
  p.tau = sum_w_phase / sum_w2;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const double em = data[i].log_magnitude - p.log_gain - lm[i];
    const double ep = data[i].phase - (-p.tau * data[i].omega + ph[i]);
    p.objective += em * em + ep * ep;
  }
  return p;
}

}  // namespace

namespace detail {

std::vector<double> UnwrappedPhase(const DelaySum& y, const std::vector<double>& omega,
                                   double start_rad_s) {
  // Log steps of at most kUnwrapRatio, halved while a step turns the principal phase by more
  // than pi/4, so that the continuous branch is followed.
  constexpr double kUnwrapRatio = 1.02;
  std::vector<double> out;
  out.reserve(omega.size());
  double w = start_rad_s;
  double phase = std::arg(y.FrequencyResponse(w));
  for (double target : omega) {
    while (w < target) {
      double next = std::min(w * kUnwrapRatio, target);
      double d = std::remainder(std::arg(y.FrequencyResponse(next)) - phase, 2.0 * kPi);
      for (int halvings = 0; std::abs(d) > kPi / 4.0 && halvings < 50; ++halvings) {
        next = w * std::sqrt(next / w);
        d = std::remainder(std::arg(y.FrequencyResponse(next)) - phase, 2.0 * kPi);
      }
      phase += d;
      w = next;
    }
    out.push_back(phase);
  }
  return out;
}

double LogMagnitudeSlope(const DelaySum& y, double omega_rad_s) {
  const double up = std::log(std::abs(y.FrequencyResponse(omega_rad_s * std::exp(kSlopeStep))));
  const double down = std::log(std::abs(y.FrequencyResponse(omega_rad_s * std::exp(-kSlopeStep))));
  return (up - down) / (2.0 * kSlopeStep);
}

std::vector<double> LogSpaced(double lo, double hi, int n) {
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    w[static_cast<std::size_t>(i)] =
        i == n - 1 ? hi : lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  }
  return w;
}

}  // namespace detail

PilotFormFit FitPilotForm(const DelaySum& y, bool lead, bool lag, double omega_min_rad_s,
                          double omega_max_rad_s, int points) {
  if (!(std::isfinite(omega_min_rad_s) && std::isfinite(omega_max_rad_s) && omega_min_rad_s > 0.0 &&
        omega_min_rad_s < omega_max_rad_s)) {
    throw InputError(
        {.input = "pilot-form fit",
         .key = "band",
         .text = locus::Format(omega_min_rad_s) + ".." + locus::Format(omega_max_rad_s)},
        "the fit band must be finite with 0 < omega_min < omega_max (rad/s)");
  }
  if (points < 8) {
    throw InputError({.input = "pilot-form fit", .key = "points", .text = std::to_string(points)},
                     "the fit needs at least 8 frequencies");
  }
  if (y.IsZero()) throw InputError("pilot-form fit: the describing function is zero");

  PilotFormFit fit;
  fit.form = FormName(lead, lag);
  fit.lead = lead;
  fit.lag = lag;
  fit.omega_min_rad_s = omega_min_rad_s;
  fit.omega_max_rad_s = omega_max_rad_s;
  fit.omega_rad_s = detail::LogSpaced(omega_min_rad_s, omega_max_rad_s, points);
  const std::vector<double> phase =
      detail::UnwrappedPhase(y, fit.omega_rad_s, omega_min_rad_s / 1000.0);
  std::vector<Sample> data(fit.omega_rad_s.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    data[i].omega = fit.omega_rad_s[i];
    data[i].log_magnitude = std::log(std::abs(y.FrequencyResponse(data[i].omega)));
    data[i].phase = phase[i];
  }

  // Time constants, searched in u = ln T over break frequencies omega_min/100 .. 100 omega_max.
  const double u_lo = std::log(1.0 / (100.0 * omega_max_rad_s));
  const double u_hi = std::log(100.0 / omega_min_rad_s);
  double u_lead = 0.0, u_lag = 0.0;
  const auto objective = [&](double ul, double ui) {
    ++fit.evaluations;
    return Project(data, lead, std::exp(ul), lag, std::exp(ui)).objective;
  };
  if (lead || lag) {
    const int grid = (lead && lag) ? 41 : 121;
    const double du = (u_hi - u_lo) / (grid - 1);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < (lead ? grid : 1); ++i) {
      for (int j = 0; j < (lag ? grid : 1); ++j) {
        const double ul = u_lo + i * du;
        const double ui = u_lo + j * du;
        const double f = objective(ul, ui);
        if (f < best) {
          best = f;
          u_lead = ul;
          u_lag = ui;
        }
      }
    }
    // Coordinate sweeps, each a 1-D minimisation in a window of +-2 grid steps (widened when
    // the minimum sits at its edge).
    double window = 2.0 * du;
    for (int sweep = 0; sweep < 100; ++sweep) {
      const double before = best;
      if (lead) {
        const auto f = [&](double u) { return objective(u, u_lag); };
        const locus::detail::BrentResult m = locus::detail::BrentMinimize(
            f, std::max(u_lo - 4.0 * du, u_lead - window),
            std::min(u_hi + 4.0 * du, u_lead + window), tol::kPaperFitRel, tol::kPaperFitAbs);
        u_lead = m.x;
        fit.evaluations += m.evaluations;
      }
      if (lag) {
        const auto f = [&](double u) { return objective(u_lead, u); };
        const locus::detail::BrentResult m = locus::detail::BrentMinimize(
            f, std::max(u_lo - 4.0 * du, u_lag - window), std::min(u_hi + 4.0 * du, u_lag + window),
            tol::kPaperFitRel, tol::kPaperFitAbs);
        u_lag = m.x;
        fit.evaluations += m.evaluations;
      }
      best = objective(u_lead, u_lag);
      if (!(lead && lag) || before - best <= tol::kPaperFitRel * std::max(best, 1e-300)) break;
      window = std::max(du / 4.0, window / 2.0);
    }
  }
  const double t_lead = lead ? std::exp(u_lead) : kNaN;
  const double t_lag = lag ? std::exp(u_lag) : kNaN;
  const Projection p = Project(data, lead, t_lead, lag, t_lag);
  fit.gain_K_p = std::exp(p.log_gain);
  fit.tau_e_s = p.tau;
  fit.lead_T_L_s = t_lead;
  fit.lag_T_I_s = t_lag;
  fit.rms_log_error = std::sqrt(p.objective / static_cast<double>(data.size()));
  fit.asymptotic_slope = (lead ? 1.0 : 0.0) - (lag ? 1.0 : 0.0);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const double w = data[i].omega;
    double lm = 0.0, ph = 0.0;
    RationalPart(w, lead, t_lead, lag, t_lag, &lm, &ph);
    const double form_log = p.log_gain + lm;
    const double form_phase = -p.tau * w + ph;
    fit.model_magnitude_db.push_back(20.0 / std::log(10.0) * data[i].log_magnitude);
    fit.model_phase_deg.push_back(data[i].phase * kRadToDeg);
    fit.form_magnitude_db.push_back(20.0 / std::log(10.0) * form_log);
    fit.form_phase_deg.push_back(form_phase * kRadToDeg);
    fit.max_magnitude_error_db =
        std::max(fit.max_magnitude_error_db,
                 std::abs(fit.model_magnitude_db.back() - fit.form_magnitude_db.back()));
    fit.max_phase_error_deg = std::max(
        fit.max_phase_error_deg, std::abs(fit.model_phase_deg.back() - fit.form_phase_deg.back()));
    double slope = 0.0;
    if (lead) slope += (w * t_lead) * (w * t_lead) / (1.0 + (w * t_lead) * (w * t_lead));
    if (lag) slope -= (w * t_lag) * (w * t_lag) / (1.0 + (w * t_lag) * (w * t_lag));
    fit.form_slope.push_back(slope);
    fit.model_slope.push_back(detail::LogMagnitudeSlope(y, w));
    fit.max_slope_difference =
        std::max(fit.max_slope_difference, std::abs(fit.model_slope.back() - slope));
  }
  // Curves for figures, on a wider grid.
  constexpr int kCurvePoints = 200;
  const std::vector<double> wide =
      detail::LogSpaced(omega_min_rad_s / 10.0, 3.0 * omega_max_rad_s, kCurvePoints);
  const std::vector<double> wide_phase = detail::UnwrappedPhase(y, wide, omega_min_rad_s / 1000.0);
  fit.model_curve.omega_rad_s = wide;
  fit.form_curve.omega_rad_s = wide;
  for (std::size_t i = 0; i < wide.size(); ++i) {
    double lm = 0.0, ph = 0.0;
    RationalPart(wide[i], lead, t_lead, lag, t_lag, &lm, &ph);
    fit.model_curve.magnitude_db.push_back(20.0 *
                                           std::log10(std::abs(y.FrequencyResponse(wide[i]))));
    fit.model_curve.phase_deg.push_back(wide_phase[i] * kRadToDeg);
    fit.form_curve.magnitude_db.push_back(20.0 / std::log(10.0) * (p.log_gain + lm));
    fit.form_curve.phase_deg.push_back((-p.tau * wide[i] + ph) * kRadToDeg);
  }
  return fit;
}

std::vector<Table2Row> StudyTable2(const PaperStudyOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "paper study options"}, why);
  static const char* const kFeedback[] = {"du_delta/dt", "u_delta", "integral of u_delta dt"};
  std::vector<Table2Row> rows;
  for (int row = 1; row <= 3; ++row) {
    Table2Row r;
    r.row = row;
    r.k = row - 1;
    r.scenario = "hess-row" + std::to_string(row);
    r.proprioceptive_feedback = kFeedback[row - 1];
    const StructuralModel m = HessTable1Model(row);
    // Table 2, column 2: k = 0 a lag, k = 1 a gain, k = 2 a lead, each with a delay.
    r.fit = FitPilotForm(m.PilotDescribingFunction(), /*lead=*/r.k == 2, /*lag=*/r.k == 0,
                         options.table2_omega_min_rad_s, options.table2_omega_max_rad_s,
                         options.table2_points);
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace locus::pilot
