// Step, impulse and sampled-input responses of a loop, open or closed, delays exact
// (time_response.hpp; the engine is loop_chain.hpp).
#include "locus/sim/time_response.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/sim/tolerances.hpp"
#include "loop_chain.hpp"
#include "sim_detail.hpp"
#include "step_info.hpp"

namespace locus::sim {
namespace {

/// How the loop is solved: the system driven directly (shifted by an open loop's delay), or G
/// in the delay-loop chain.
struct Plan {
  detail::ContinuousSystem system;
  bool feedback = false;
  double delay_s = 0.0;  ///< feedback delay, or the open loop's shift
  std::string method;
};

Plan MakePlan(const TransferFunction& loop, bool closed) {
  Plan plan;
  const TransferFunction rational = loop.WithDelay(0.0);
  plan.delay_s = loop.Delay();
  if (!closed) {
    plan.system = detail::Realize(rational, "MODEL");
    plan.method = loop.HasDelay()
                      ? "open loop: exact hold discretisation of N/D, shifted by the delay"
                      : "open loop: exact hold discretisation of N/D";
    return plan;
  }
  rational.RequireProper("MODEL");
  if (!loop.HasDelay()) {
    const Polynomial den = rational.Den() + rational.Num();
    if (den.IsZero() || den.Degree() < rational.Num().Degree()) {
      throw InputError({.input = "MODEL", .text = loop.ToString()},
                       "the closed loop N/(D + N) is improper: D + N loses its leading term (an "
                       "algebraic loop with L(inf) = -1)");
    }
    plan.system = detail::Realize(Feedback(rational), "MODEL");
    plan.method = "closed loop N/(D + N): exact hold discretisation";
    return plan;
  }
  plan.system = detail::Realize(rational, "MODEL");
  plan.feedback = true;
  plan.method = "closed loop with the delay: exact method-of-steps chain on a grid of T/m";
  return plan;
}

double FastestMode(const detail::ContinuousSystem& s) {
  double fastest = 0.0;
  for (const Complex& p : s.poles) fastest = std::max(fastest, std::abs(p));
  return fastest;
}

/// The step of an automatic (or given) grid; a whole number m of steps per delay when the
/// delay is on the grid.
double ChooseStep(const Plan& plan, const TimeResponseOptions& o, int* delay_steps) {
  double h = o.step_s;
  if (!(h > 0.0)) {
    h = o.duration_s / tol::kSimAutoSamples;
    const double fastest = FastestMode(plan.system);
    if (fastest > 0.0) h = std::min(h, std::numbers::pi / (tol::kSimAutoModeFraction * fastest));
    h = std::max(h, o.duration_s / tol::kSimMaxSamples);
  }
  *delay_steps = 0;
  if (plan.delay_s > 0.0) {
    const double m = std::max(1.0, std::ceil(plan.delay_s / h * (1.0 - 1e-12)));
    if (m > 1e7) {
      throw InputError({.input = "--step", .text = locus::Format(h)},
                       "more than 10^7 steps per delay of " + locus::Format(plan.delay_s) + " s");
    }
    *delay_steps = static_cast<int>(m);
    h = plan.delay_s / m;
  }
  return h;
}

int StepsFor(double duration, double h, const std::string& input) {
  const double n = std::ceil(duration / h * (1.0 - 1e-12));
  if (n > 1e7) {
    throw InputError({.input = input, .text = locus::Format(h)},
                     "more than 10^7 steps over " + locus::Format(duration) + " s");
  }
  return std::max(1, static_cast<int>(n));
}

/// The chain of the plan on a grid of `steps` steps of h, run with the input pieces.
std::shared_ptr<detail::LoopChain> RunChain(const Plan& plan, double h, int delay_steps, int steps,
                                            int input_terms, const std::vector<double>& value,
                                            const std::vector<double>& slope) {
  detail::LoopChain::Setup setup;
  setup.system = plan.system;
  setup.feedback = plan.feedback;
  setup.delay_steps = plan.feedback ? delay_steps : 0;
  setup.step_s = h;
  setup.input_terms = input_terms;
  setup.steps = steps;
  auto chain = std::make_shared<detail::LoopChain>(setup);
  chain->Run(value, slope);
  return chain;
}

/// y (or y') of the plan at any t in [0, duration]: the chain's, shifted by an open loop's
/// delay (0 before it).
double At(const detail::LoopChain& chain, const Plan& plan, double t, bool slope) {
  const double shift = plan.feedback ? 0.0 : plan.delay_s;
  const double u = t - shift;
  if (u < 0.0) return 0.0;
  const double h = chain.StepS();
  int i = static_cast<int>(std::floor(u / h));
  i = std::clamp(i, 0, chain.Steps() - 1);
  const double tau = std::clamp(u - i * h, 0.0, h);
  // On a grid point (to rounding) the grid sample: the right limit where the response jumps.
  if (tau <= 1e-12 * h) return slope ? chain.Slope(i) : chain.Output(i);
  if (tau >= h * (1.0 - 1e-12)) return slope ? chain.Slope(i + 1) : chain.Output(i + 1);
  return slope ? chain.SlopeAt(i, tau) : chain.OutputAt(i, tau);
}

/// Grid times i h below the end, then the end itself.
std::vector<double> Times(double h, int steps, double duration) {
  std::vector<double> t;
  for (int i = 0; i <= steps; ++i) {
    const double ti = i * h;
    if (ti >= duration * (1.0 - 1e-12)) break;
    t.push_back(ti);
  }
  t.push_back(duration);
  return t;
}

void AddBiproperNotes(const Plan& plan, bool closed, bool impulse, TimeResponse* out) {
  const double d = plan.system.D;
  if (d == 0.0) return;
  if (impulse) {
    std::string where = plan.delay_s > 0.0 ? "t = " + locus::Format(plan.delay_s) + " s" : "t = 0";
    if (closed && plan.delay_s > 0.0) {
      out->notes.push_back(
          "the loop is biproper: the impulse response also has Dirac impulses of "
          "weight D (-D)^(k-1) at t = k T, D = " +
          locus::Format(d, 12) + ", T = " + locus::Format(plan.delay_s) + " s, not in the samples");
    } else {
      out->notes.push_back(
          "the system is biproper: the impulse response also has a Dirac impulse "
          "of weight " +
          locus::Format(d, 12) + " at " + where + ", not in the samples");
    }
  } else {
    out->notes.push_back(
        "the system is biproper: the response jumps (samples at a jump are the "
        "right limit)");
  }
}

TimeResponse GridResponse(const TransferFunction& loop, const TimeResponseOptions& o,
                          bool impulse) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = "--time"}, why);
  const Plan plan = MakePlan(loop, o.closed_loop);
  int m = 0;
  const double h = ChooseStep(plan, o, &m);
  const int steps = StepsFor(o.duration_s, h, o.step_s > 0.0 ? "--step" : "--time");
  const std::vector<double> ones(static_cast<std::size_t>(steps + 1), 1.0);
  const std::vector<double> zeros(static_cast<std::size_t>(steps + 1), 0.0);
  const std::shared_ptr<detail::LoopChain> chain = RunChain(plan, h, m, steps, 1, ones, zeros);

  TimeResponse out;
  out.step_s = h;
  out.delay_steps = m;
  out.history_levels = plan.feedback ? chain->Levels() - 1 : 0;
  out.method = plan.method;
  out.time_s = Times(h, steps, o.duration_s);
  const int shift = plan.feedback ? 0 : m;
  for (std::size_t k = 0; k < out.time_s.size(); ++k) {
    double y = 0.0;
    if (k + 1 < out.time_s.size()) {
      const int i = static_cast<int>(k) - shift;  // grid sample
      if (i >= 0) y = impulse ? chain->Slope(i) : chain->Output(i);
    } else {
      y = At(*chain, plan, out.time_s[k], impulse);
    }
    out.response.push_back(y);
  }
  detail::ResponseCurve curve;
  curve.time_s = &out.time_s;
  curve.value = &out.response;
  // The step's instants are refined with its exact derivative; the impulse's peak (its
  // derivative would be the step's second) by Brent's minimiser (time to sqrt(eps) relative).
  curve.value_at = [chain, plan, impulse](double t) { return At(*chain, plan, t, impulse); };
  if (!impulse) curve.slope_at = [chain, plan](double t) { return At(*chain, plan, t, true); };
  out.info = detail::ComputeStepInfo(curve, o.steady_state, !impulse);
  AddBiproperNotes(plan, o.closed_loop, impulse, &out);
  return out;
}

}  // namespace

bool TimeResponseOptions::IsValid(std::string* why) const {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    *why = "the duration must be a finite number of seconds > 0, not " + locus::Format(duration_s);
    return false;
  }
  if (!std::isfinite(step_s)) {
    *why = "the step must be finite";
    return false;
  }
  if (step_s > duration_s) {
    *why = "the step " + locus::Format(step_s) + " s is longer than the duration " +
           locus::Format(duration_s) + " s";
    return false;
  }
  return true;
}

TimeResponse StepResponse(const TransferFunction& loop, const TimeResponseOptions& options) {
  return GridResponse(loop, options, false);
}

TimeResponse ImpulseResponse(const TransferFunction& loop, const TimeResponseOptions& options) {
  return GridResponse(loop, options, true);
}

TimeResponse InputResponse(const TransferFunction& loop, const SampledInput& input,
                           const TimeResponseOptions& options) {
  const std::size_t count = input.time_s.size();
  LOCUS_ASSERT(count >= 2 && input.value.size() == count, "a sampled input of two samples or more");
  const Plan plan = MakePlan(loop, options.closed_loop);
  const double duration = input.time_s.back();
  const int steps = static_cast<int>(count) - 1;
  const double h = duration / steps;
  int m = 0;
  bool on_grid = false;
  if (plan.delay_s > 0.0) {
    const double ratio = plan.delay_s / h;
    const double whole = std::round(ratio);
    on_grid = whole >= 1.0 && std::abs(ratio - whole) <= tol::kSimUniformStep * ratio;
    if (on_grid) m = static_cast<int>(whole);
    if (plan.feedback && !on_grid) {
      throw InputError({.input = "--input", .text = locus::Format(h)},
                       "the delay " + locus::Format(plan.delay_s) +
                           " s of a closed loop must be a "
                           "whole number of input steps (it is " +
                           locus::Format(ratio) + " steps of " + locus::Format(h) +
                           " s): resample the input");
    }
  }
  std::vector<double> value = input.value;
  std::vector<double> slope(count, 0.0);
  for (std::size_t i = 0; i + 1 < count; ++i) slope[i] = (value[i + 1] - value[i]) / h;
  const std::shared_ptr<detail::LoopChain> chain = RunChain(plan, h, m, steps, 2, value, slope);

  TimeResponse out;
  out.step_s = h;
  out.delay_steps = on_grid ? m : 0;
  out.history_levels = plan.feedback ? chain->Levels() - 1 : 0;
  out.method = plan.method + "; the input linear between samples (first-order hold)";
  out.time_s.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) * h;
    out.time_s.push_back(k + 1 == count ? duration : t);
    out.input.push_back(value[k]);
    double y = 0.0;
    if (plan.feedback || plan.delay_s == 0.0) {
      y = chain->Output(static_cast<int>(k));
    } else if (on_grid) {
      const int i = static_cast<int>(k) - m;
      if (i >= 0) y = chain->Output(i);
    } else {
      y = At(*chain, plan, t, false);  // the modified z-transform: a fractional step
    }
    out.response.push_back(y);
  }
  if (plan.delay_s > 0.0 && !plan.feedback && !on_grid) {
    out.notes.push_back(
        "the delay is not a whole number of input steps: each sample is the exact "
        "state propagated over the fractional step (modified z-transform)");
  }
  out.notes.push_back("the input is taken as zero before t = 0 and linear between its samples");
  AddBiproperNotes(plan, options.closed_loop, false, &out);
  return out;
}

}  // namespace locus::sim
