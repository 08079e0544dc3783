// Fits of the simplified pilot forms of Table 2 (and the AP1 lead-lag) to a describing function:
// separable least squares on ln Y (see FitPilotForm in paper_study.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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

RootResult BrentZero(const std::function<double(double)>& f, double a, double b, double fa,
                     double fb, double xtol, int max_evaluations) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  RootResult r;
  if (fa == 0.0) return {a, 0.0, 0, true};
  if (fb == 0.0) return {b, 0.0, 0, true};
  if ((fa > 0.0) == (fb > 0.0)) return {b, fb, 0, false};
  double c = a, fc = fa, d = b - a, e = d;
  for (;;) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * kEps * std::abs(b) + 0.5 * xtol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) {
      r.x = b;
      r.fx = fb;
      r.converged = true;
      return r;
    }
    if (r.evaluations >= max_evaluations) {
      r.x = b;
      r.fx = fb;
      return r;
    }
    if (std::abs(e) < tol || std::abs(fa) <= std::abs(fb)) {
      d = e = m;  // bisection
    } else {
      double p = 0.0, q = 0.0;
      const double sb = fb / fa;
      if (a == c) {  // secant
        p = 2.0 * m * sb;
        q = 1.0 - sb;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc;
        const double rb = fb / fc;
        p = sb * (2.0 * m * qa * (qa - rb) - (b - a) * (rb - 1.0));
        q = (qa - 1.0) * (rb - 1.0) * (sb - 1.0);
      }
      if (p > 0.0) {
        q = -q;
      } else {
        p = -p;
      }
      if (2.0 * p < 3.0 * m * q - std::abs(tol * q) && p < std::abs(0.5 * e * q)) {
        e = d;
        d = p / q;
      } else {
        d = e = m;
      }
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = f(b);
    ++r.evaluations;
  }
}

double GoldenMinimize(const std::function<double(double)>& f, double a, double b, double tol,
                      int* evaluations) {
  // Brent's localmin (Algorithms for Minimization without Derivatives, ch. 5): golden section
  // safeguarding parabolic interpolation.
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5)/2
  double v = a + kGolden * (b - a);
  double w = v, x = v;
  double fx = f(x);
  ++*evaluations;
  double fv = fx, fw = fx;
  double d = 0.0, e = 0.0;
  for (int iter = 0; iter < 200; ++iter) {
    const double m = 0.5 * (a + b);
    const double t1 = tol * std::abs(x) + 1e-14;
    const double t2 = 2.0 * t1;
    if (std::abs(x - m) <= t2 - 0.5 * (b - a)) break;
    double p = 0.0, q = 0.0, r = 0.0;
    if (std::abs(e) > t1) {
      r = (x - w) * (fx - fv);
      q = (x - v) * (fx - fw);
      p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      r = e;
      e = d;
    }
    if (std::abs(p) < std::abs(0.5 * q * r) && p > q * (a - x) && p < q * (b - x)) {
      d = p / q;
      const double u = x + d;
      if (u - a < t2 || b - u < t2) d = x < m ? t1 : -t1;
    } else {
      e = (x < m ? b : a) - x;
      d = kGolden * e;
    }
    const double u = x + (std::abs(d) >= t1 ? d : (d > 0.0 ? t1 : -t1));
    const double fu = f(u);
    ++*evaluations;
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  return x;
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
        u_lead = detail::GoldenMinimize(f, std::max(u_lo - 4.0 * du, u_lead - window),
                                        std::min(u_hi + 4.0 * du, u_lead + window),
                                        tol::kPaperFitRel, &fit.evaluations);
      }
      if (lag) {
        const auto f = [&](double u) { return objective(u_lead, u); };
        u_lag = detail::GoldenMinimize(f, std::max(u_lo - 4.0 * du, u_lag - window),
                                       std::min(u_hi + 4.0 * du, u_lag + window), tol::kPaperFitRel,
                                       &fit.evaluations);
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
