// `locus measure SCENARIO [--time T] [--step DT] [--seed N] [--csv FILE] [--plot FILE] ...`:
// the describing functions Y_p = u_delta/e_d and Y_p Y_c = y/e_d measured from a simulated
// sum-of-sines run by Fourier analysis at the forcing frequencies (locus/sim/sim.hpp), printed
// beside the analytic ones of the structural model, with the remnant share of u_delta at each
// frequency. --csv writes the table; --plot draws the analytic curves and the measured points on
// one Bode chart. A run that diverges has no describing function: exit 1.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "command.hpp"
#include "locus/core/format.hpp"
#include "sim_cli.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::measure_command {
namespace {

double Db(Complex z) {
  return 20.0 * std::log10(std::abs(z));
}
double Deg(Complex z) {
  return std::arg(z) * 180.0 / std::numbers::pi;
}
/// arg z in degrees on the branch nearest `reference`.
double DegNear(Complex z, double reference) {
  double d = Deg(z);
  d += 360.0 * std::round((reference - d) / 360.0);
  return d;
}

/// Unwrapped phases (deg) along a frequency grid.
std::vector<double> Unwrap(const std::vector<Complex>& values) {
  std::vector<double> out;
  for (const Complex& v : values) {
    out.push_back(out.empty() ? Deg(v) : DegNear(v, out.back()));
  }
  return out;
}

struct Curves {
  std::vector<double> omega;
  std::vector<Complex> pilot, open_loop;
};

Curves Analytic(const pilot::PilotVehicleModel& model, double lo, double hi) {
  Curves c;
  const DelaySum yp = model.pilot.PilotDescribingFunction();
  const int n = 600;
  for (int i = 0; i < n; ++i) {
    const double w = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
    c.omega.push_back(w);
    c.pilot.push_back(yp.FrequencyResponse(w));
    c.open_loop.push_back(c.pilot.back() * model.vehicle.FrequencyResponse(w));
  }
  return c;
}

/// Phase (deg) of the analytic curve at w, by interpolation in log omega.
double PhaseAt(const Curves& c, const std::vector<double>& phase, double w) {
  for (std::size_t i = 1; i < c.omega.size(); ++i) {
    if (c.omega[i] >= w) {
      const double f = std::log(w / c.omega[i - 1]) / std::log(c.omega[i] / c.omega[i - 1]);
      return phase[i - 1] + f * (phase[i] - phase[i - 1]);
    }
  }
  return phase.back();
}

int Run(const SimCliState& state) {
  std::string description;
  const pilot::PilotVehicleModel model = LoadPilotVehicle(state, &description);
  sim::SimulationOptions options = MakeSimOptions(state);
  const sim::Forcing forcing = MakeForcing(state, options);
  options.progress = MakeProgress(state);
  const sim::SimulationResult r = sim::Simulate(model, forcing, options);
  FinishProgress(state);
  const sim::Measurement m = sim::Measure(r, model);

  const double lo = m.points.front().omega_rad_s / 2.0;
  const double hi = m.points.back().omega_rad_s * 2.0;
  const Curves curves = Analytic(model, lo, hi);
  const std::vector<double> pilot_phase = Unwrap(curves.pilot);
  const std::vector<double> open_phase = Unwrap(curves.open_loop);

  struct Row {
    double w, yp_db, yp_db_model, yp_deg, yp_deg_model, l_db, l_db_model, l_deg, l_deg_model, share;
  };
  std::vector<Row> rows;
  for (const sim::MeasuredPoint& p : m.points) {
    const double ref_p = PhaseAt(curves, pilot_phase, p.omega_rad_s);
    const double ref_l = PhaseAt(curves, open_phase, p.omega_rad_s);
    rows.push_back({p.omega_rad_s, Db(p.pilot_measured), Db(p.pilot_analytic),
                    DegNear(p.pilot_measured, ref_p), DegNear(p.pilot_analytic, ref_p),
                    Db(p.open_loop_measured), Db(p.open_loop_analytic),
                    DegNear(p.open_loop_measured, ref_l), DegNear(p.open_loop_analytic, ref_l),
                    p.remnant_share});
  }

  // All or nothing: the CSV and the plot are staged and moved into place together.
  StagedOutputs outputs;
  if (!state.csv.empty()) {
    std::ostringstream csv;
    csv << "omega_rad_s,pilot_measured_db,pilot_model_db,pilot_measured_deg,pilot_model_deg,"
           "open_loop_measured_db,open_loop_model_db,open_loop_measured_deg,"
           "open_loop_model_deg,remnant_share\n";
    for (const Row& x : rows) {
      csv << locus::Format(x.w) << "," << locus::Format(x.yp_db) << ","
          << locus::Format(x.yp_db_model) << "," << locus::Format(x.yp_deg) << ","
          << locus::Format(x.yp_deg_model) << "," << locus::Format(x.l_db) << ","
          << locus::Format(x.l_db_model) << "," << locus::Format(x.l_deg) << ","
          << locus::Format(x.l_deg_model) << "," << locus::Format(x.share) << "\n";
    }
    outputs.WriteText(state.csv, csv.str());
  }
#if LOCUS_HAVE_PLOTS
  if (state.plot.Requested()) {
    plots::BodePlot b;
    b.title = "Y_p and Y_p Y_c, model and measured: " + state.scenario;
    b.curve_label = "Y_p model";
    b.omega_rad_s = curves.omega;
    for (std::size_t i = 0; i < curves.omega.size(); ++i) {
      b.magnitude_db.push_back(Db(curves.pilot[i]));
      b.phase_deg.push_back(pilot_phase[i]);
    }
    plots::BodeCurve yp_meas{"Y_p measured (DFT)", {}, {}, {}, 1, true};
    plots::BodeCurve l_model{"Y_p Y_c model", curves.omega, {}, open_phase, 2, false};
    for (const Complex& z : curves.open_loop) l_model.magnitude_db.push_back(Db(z));
    plots::BodeCurve l_meas{"Y_p Y_c measured (DFT)", {}, {}, {}, 2, true};
    for (const Row& x : rows) {
      yp_meas.omega_rad_s.push_back(x.w);
      yp_meas.magnitude_db.push_back(x.yp_db);
      yp_meas.phase_deg.push_back(x.yp_deg);
      l_meas.omega_rad_s.push_back(x.w);
      l_meas.magnitude_db.push_back(x.l_db);
      l_meas.phase_deg.push_back(x.l_deg);
    }
    b.extra_curves = {yp_meas, l_model, l_meas};
    outputs.Plot(state.plot, b);
  }
#endif
  outputs.Commit();

  std::cout << "scenario   " << description << "\n"
            << "vehicle    " << model.vehicle_description << "\n";
  for (const std::string& a : model.assumptions) std::cout << "assumes    " << a << "\n";
  std::cout << "run        " << r.total_steps << " steps of " << locus::Format(r.step_s)
            << " s, seed " << options.seed << ", remnant rms " << locus::Format(options.remnant.rms)
            << "\n\n";
  std::printf("%11s  %21s  %21s  %21s  %21s  %8s\n", "", "|Y_p| dB", "arg Y_p deg", "|Y_p Y_c| dB",
              "arg Y_p Y_c deg", "remnant");
  std::printf("%11s  %10s %10s  %10s %10s  %10s %10s  %10s %10s  %8s\n", "omega_rad_s", "measured",
              "model", "measured", "model", "measured", "model", "measured", "model", "share");
  for (const Row& x : rows) {
    std::printf("%11.5g  %10.4f %10.4f  %10.3f %10.3f  %10.4f %10.4f  %10.3f %10.3f  %8.2e\n", x.w,
                x.yp_db, x.yp_db_model, x.yp_deg, x.yp_deg_model, x.l_db, x.l_db_model, x.l_deg,
                x.l_deg_model, x.share);
  }
  std::fflush(stdout);
  std::cout << "\n";
  for (const std::string& n : r.notes) std::cout << "note       " << n << "\n";
  for (const std::string& n : m.notes) std::cout << "note       " << n << "\n";
  if (!state.csv.empty()) std::cout << "wrote      " << state.csv << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<SimCliState>();
  AddSimOptions(sub, state.get(),
                "write the table to FILE: omega_rad_s, measured and model dB and deg of Y_p and "
                "Y_p Y_c, remnant_share",
                false, BodeAxes());
  return [state] { return Run(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "measure",
                      .description = "describing functions measured from a simulation (DFT)",
                      .setup = Setup,
                      .order = 61});

}  // namespace locus::cli::measure_command
