// Describing functions measured from a simulated run by Fourier analysis (sim.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/sim/sim.hpp"

namespace locus::sim {
namespace {

/// (2/N) sum_n x[k0 + n] w^(m n), w = exp(-2 pi j / N), the exponent reduced modulo N.
Complex Bin(const std::vector<double>& x, std::size_t k0, long n, long m,
            const std::vector<Complex>& twiddle) {
  Complex acc = 0.0;
  long idx = 0;
  for (long i = 0; i < n; ++i) {
    acc += x[k0 + static_cast<std::size_t>(i)] * twiddle[static_cast<std::size_t>(idx)];
    idx += m;
    if (idx >= n) idx -= n;
  }
  return acc * (2.0 / static_cast<double>(n));
}

}  // namespace

Measurement Measure(const SimulationResult& result, const pilot::PilotVehicleModel& model) {
  if (!result.forcing.IsSumOfSines()) {
    throw InputError({.input = "forcing"},
                     "measuring a describing function needs a sum-of-sines forcing (a CSV "
                     "signal has no forcing frequencies)");
  }
  if (result.diverged) {
    throw NumericalError("the loop diverged at t = " + locus::Format(result.diverged_at_s, 6) +
                         " s: there is no steady state to measure a describing function from");
  }
  const long n = result.total_steps - result.warmup_steps;
  const TimeHistory& h = result.history;
  LOCUS_ASSERT(h.time_s.size() == static_cast<std::size_t>(result.total_steps),
               "a run that did not diverge has every step");
  const auto k0 = static_cast<std::size_t>(result.warmup_steps);
  std::vector<Complex> twiddle(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    twiddle[static_cast<std::size_t>(i)] =
        std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n));
  }
  std::set<long> forced;
  for (const SineComponent& c : result.forcing.sines) forced.insert(c.cycles);

  const DelaySum pilot_df = model.pilot.PilotDescribingFunction();
  Measurement out;
  out.window_steps = static_cast<int>(n);
  for (std::size_t i = 0; i < result.forcing.sines.size(); ++i) {
    const long m = result.forcing.sines[i].cycles;
    const double omega = result.sine_omega_rad_s[i];
    MeasuredPoint pt;
    pt.omega_rad_s = omega;
    const Complex u = Bin(h.pilot_output, k0, n, m, twiddle);
    const Complex e = Bin(h.displayed_error, k0, n, m, twiddle);
    const Complex y = Bin(h.output, k0, n, m, twiddle);
    pt.pilot_measured = u / e;
    pt.open_loop_measured = y / e;
    pt.pilot_analytic = pilot_df.FrequencyResponse(omega);
    pt.open_loop_analytic = pt.pilot_analytic * model.vehicle.FrequencyResponse(omega);
    double noise = 0.0;
    int count = 0;
    for (long d : {-2L, -1L, 1L, 2L}) {
      const long b = m + d;
      if (b < 1 || 2 * b >= n || forced.contains(b)) continue;
      noise += std::norm(Bin(h.pilot_output, k0, n, b, twiddle));
      ++count;
    }
    const double power = std::norm(u);
    pt.remnant_share = count == 0 || power == 0.0 ? 0.0 : std::min(1.0, noise / count / power);
    out.points.push_back(pt);
  }
  std::sort(
      out.points.begin(), out.points.end(),
      [](const MeasuredPoint& a, const MeasuredPoint& b) { return a.omega_rad_s < b.omega_rad_s; });
  out.notes.push_back("DFT over the last " + std::to_string(n) + " steps (" +
                      locus::Format(result.window_s, 6) + " s, after " +
                      locus::Format(result.warmup_steps * result.step_s, 6) +
                      " s warm-up); every sine has an integer number of periods in it");
  if (model.pilot.P1 > 0.0 && model.pilot.P1 < 1.0) {
    out.notes.push_back(
        "the analytic Y_p is the expected-value describing function of the "
        "switch (1 - P1) K_e + P1 K_edot s exp(-tau1 s); the simulated switch is "
        "random, and what it adds away from that shows as remnant share");
  }
  return out;
}

}  // namespace locus::sim
