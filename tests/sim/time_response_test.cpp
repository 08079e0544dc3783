// Time responses (locus/sim/time_response.hpp) against closed forms and mpmath.
//
// Closed forms used:
//   * open loop e^(-sT)/(s + 1):            step 1 - e^-(t - T), impulse e^-(t - T) for t >= T;
//   * closed loop of K e^(-sT)/s (method of steps, T/(1 + L) = sum_k (-1)^(k+1) L^k):
//       step     y(t) = sum_{k >= 1, kT <= t} (-1)^(k+1) K^k (t - kT)^k / k!
//       impulse  y(t) = sum_{k >= 1, kT <= t} (-1)^(k+1) K^k (t - kT)^(k-1) / (k-1)!
//       ramp     y(t) = sum_{k >= 1, kT <= t} (-1)^(k+1) K^k (t - kT)^(k+1) / (k+1)!
//   * closed loop of K e^(-sT) (biproper, no dynamics): y = sum_{k <= t/T} (-1)^(k+1) K^k;
//   * closed loop of 1/(s (s + 1)) (no delay): 1/(s^2 + s + 1), zeta = 1/2, wn = 1.
// mpmath values: tests/data/sim/row6_step_mpmath.py (hess-row6 closed, method of steps with de
// Hoog's inversion of each rational term at 40 digits), row6_peak_mpmath.py and
// stepinfo_second_order_mpmath.py.
#include "locus/sim/time_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/model/expression.hpp"

namespace locus::sim {
namespace {

TransferFunction Tf(const std::string& text) {
  return ParseTransferFunction(text);
}

double Factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

// sum_{k >= 1, k T <= t} (-1)^(k+1) K^k (t - kT)^(k + extra) / (k + extra)!
double IntegratorLoopSeries(double k_gain, double delay, double t, int extra) {
  double y = 0.0;
  for (int k = 1; k * delay <= t * (1.0 + 1e-14); ++k) {
    const double u = std::max(0.0, t - k * delay);
    const int p = k + extra;
    y += (k % 2 == 1 ? 1.0 : -1.0) * std::pow(k_gain, k) * std::pow(u, p) / Factorial(p);
  }
  return y;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

TEST(TimeResponse, OpenLoopDelayedLagStepAndImpulse) {
  for (double step : {0.0, 0.0137}) {
    TimeResponseOptions o{.duration_s = 4.0, .step_s = step};
    const TimeResponse r = StepResponse(Tf("exp(-0.3*s)/(s+1)"), o);
    ASSERT_EQ(r.time_s.back(), 4.0);
    for (std::size_t i = 0; i < r.time_s.size(); ++i) {
      const double t = r.time_s[i];
      const double want = t < 0.3 - 1e-12 ? 0.0 : 1.0 - std::exp(-(t - 0.3));
      EXPECT_NEAR(r.response[i], want, 1e-12) << "t = " << t << " step " << step;
    }
    const TimeResponse g = ImpulseResponse(Tf("exp(-0.3*s)/(s+1)"), o);
    for (std::size_t i = 0; i < g.time_s.size(); ++i) {
      const double t = g.time_s[i];
      const double want = t < 0.3 - 1e-12 ? 0.0 : std::exp(-(t - 0.3));
      EXPECT_NEAR(g.response[i], want, 1e-12) << "t = " << t;
    }
  }
}

TEST(TimeResponse, ClosedIntegratorDelayLoopIsExactWhateverTheStep) {
  const double k = 0.77, delay = 0.5;
  for (double step : {0.0, 0.01, 0.0173, 0.25}) {
    TimeResponseOptions o{.duration_s = 5.0, .step_s = step, .closed_loop = true};
    const TimeResponse r = StepResponse(Tf("0.77*exp(-0.5*s)/s"), o);
    EXPECT_GE(r.delay_steps, 1);
    EXPECT_NEAR(r.delay_steps * r.step_s, delay, 1e-15);
    double err = 0.0;
    for (std::size_t i = 0; i < r.time_s.size(); ++i) {
      err = std::max(err, std::abs(r.response[i] - IntegratorLoopSeries(k, delay, r.time_s[i], 0)));
    }
    EXPECT_LE(err, 1e-12 * MaxAbs(r.response)) << "step " << step;
    const TimeResponse g = ImpulseResponse(Tf("0.77*exp(-0.5*s)/s"), o);
    double gerr = 0.0;
    for (std::size_t i = 0; i < g.time_s.size(); ++i) {
      gerr =
          std::max(gerr, std::abs(g.response[i] - IntegratorLoopSeries(k, delay, g.time_s[i], -1)));
    }
    EXPECT_LE(gerr, 1e-12 * MaxAbs(g.response)) << "step " << step;
  }
}

TEST(TimeResponse, ClosedPureGainDelayLoopIsPiecewiseConstant) {
  // L = 0.5 e^(-0.2 s): y jumps at every k T; samples at a jump are the right limit.
  TimeResponseOptions o{.duration_s = 1.0, .step_s = 0.05, .closed_loop = true};
  const TimeResponse r = StepResponse(Tf("0.5*exp(-0.2*s)"), o);
  ASSERT_EQ(r.delay_steps, 4);
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    const int levels = static_cast<int>(i) / r.delay_steps;
    double want = 0.0;
    for (int k = 1; k <= levels; ++k) want += (k % 2 == 1 ? 1.0 : -1.0) * std::pow(0.5, k);
    EXPECT_NEAR(r.response[i], want, 1e-15) << "t = " << r.time_s[i];
  }
  EXPECT_FALSE(r.notes.empty());
}

TEST(TimeResponse, Row6ClosedLoopAgainstMpmath) {
  // hess-row6 at K_e = 0.77: (77 s + 385)/(s^4 + 19.14 s^3 + 1170.7 s^2 + 500 s) e^(-0.5 s).
  const TransferFunction loop = Tf("(77*s+385)/(s^4+19.14*s^3+1170.7*s^2+500*s)*exp(-0.5*s)");
  // tests/data/sim/row6_step_mpmath.py
  const std::vector<std::pair<double, double>> reference = {
      {0.75, 0.023120242729586713309},
      {1.3, 0.13484773297731267127},
      {2.0, 0.36024087218166640223},
      {3.7, 1.0041887025585857546},
  };
  TimeResponseOptions o{.duration_s = 3.7, .step_s = 0.01, .closed_loop = true};
  const TimeResponse r = StepResponse(loop, o);
  ASSERT_NEAR(r.step_s, 0.01, 1e-17);
  for (const auto& [t, want] : reference) {
    const auto i = static_cast<std::size_t>(std::lround(t / r.step_s));
    ASSERT_LT(i, r.time_s.size());
    EXPECT_NEAR(r.time_s[i], t, 1e-12);
    EXPECT_NEAR(r.response[i], want, 1e-12) << "t = " << t;
  }
  // Another step (69 per delay): the value at the end (between samples) is the same.
  for (const auto& [t, want] : reference) {
    TimeResponseOptions o2{.duration_s = t, .step_s = 0.0073, .closed_loop = true};
    const TimeResponse r2 = StepResponse(loop, o2);
    EXPECT_EQ(r2.delay_steps, 69);
    EXPECT_NEAR(r2.response.back(), want, 1e-12) << "t = " << t;
  }
}

TEST(TimeResponse, Row6PeakAgainstMpmath) {
  // tests/data/sim/row6_peak_mpmath.py: y'(t) = 0 by mpmath.findroot on the method-of-steps series.
  const TransferFunction loop = Tf("(77*s+385)/(s^4+19.14*s^3+1170.7*s^2+500*s)*exp(-0.5*s)");
  TimeResponseOptions o{.duration_s = 30.0, .closed_loop = true, .steady_state = 1.0};
  const TimeResponse r = StepResponse(loop, o);
  EXPECT_NEAR(r.info.peak_time_s, 6.026938506677672, 1e-10);
  EXPECT_NEAR(r.info.peak, 1.401341946295236, 1e-12);
  EXPECT_NEAR(r.info.overshoot_pct, 40.1341946295236, 1e-9);
}

TEST(TimeResponse, StepInfoOfASecondOrderLoop) {
  // 1/(s (s + 1)) closed: zeta = 1/2, wn = 1 (tests/data/sim/stepinfo_second_order_mpmath.py).
  TimeResponseOptions o{.duration_s = 20.0, .closed_loop = true, .steady_state = 1.0};
  const TimeResponse r = StepResponse(Tf("1/(s*(s+1))"), o);
  EXPECT_NEAR(r.info.rise_time_s, 1.6375729473283475044, 1e-11);
  EXPECT_NEAR(r.info.settling_time_s, 8.0763489739279973382, 1e-11);
  EXPECT_NEAR(r.info.overshoot_pct, 16.303353482158046486, 1e-10);
  EXPECT_NEAR(r.info.peak, 1.16303353482158046486, 1e-13);
  EXPECT_NEAR(r.info.peak_time_s, 3.6275987284684357012, 1e-11);
  EXPECT_EQ(r.info.undershoot_pct, 0.0);
  EXPECT_EQ(r.info.steady_state, 1.0);
  // The closed form at every sample.
  const double wd = std::sqrt(3.0) / 2.0;
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    const double t = r.time_s[i];
    const double want = 1.0 - std::exp(-t / 2) * (std::cos(wd * t) + std::sin(wd * t) / (2 * wd));
    EXPECT_NEAR(r.response[i], want, 1e-12);
  }
}

TEST(TimeResponse, StepInfoOfTheDelayLoopIsRefinedBetweenSamples) {
  // K e^(-sT)/s, K = 0.77, T = 0.5: on [T, 2T] y = K (t - T), so y reaches 0.1 at
  // t = T + 0.1/K exactly (the steady state is 1: the loop is stable, K T < pi/2).
  TimeResponseOptions o{
      .duration_s = 30.0, .step_s = 0.1, .closed_loop = true, .steady_state = 1.0};
  const TimeResponse r = StepResponse(Tf("0.77*exp(-0.5*s)/s"), o);
  // The 90 % crossing: y - 0.9 from the series by bisection to 1e-15 (independent code).
  auto y = [](double t) { return IntegratorLoopSeries(0.77, 0.5, t, 0); };
  double a = 0.5, b = 3.0;
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    const double m = 0.5 * (a + b);
    (y(m) < 0.9 ? a : b) = m;
  }
  EXPECT_NEAR(r.info.rise_time_s, a - (0.5 + 0.1 / 0.77), 1e-11);
  // The peak: y' = 0 between samples, y'' < 0.
  EXPECT_NEAR(y(r.info.peak_time_s), r.info.peak, 1e-13);
  EXPECT_NEAR(IntegratorLoopSeries(0.77, 0.5, r.info.peak_time_s, -1), 0.0, 1e-12);
  EXPECT_GT(r.info.overshoot_pct, 0.0);
}

TEST(TimeResponse, LsimRampThroughTheDelayLoopAndAFractionalOpenLoopDelay) {
  SampledInput ramp;
  for (int i = 0; i <= 400; ++i) {
    ramp.time_s.push_back(i * 0.01);
    ramp.value.push_back(i * 0.01);
  }
  TimeResponseOptions closed{.closed_loop = true};
  const TimeResponse r = InputResponse(Tf("0.77*exp(-0.5*s)/s"), ramp, closed);
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    EXPECT_NEAR(r.response[i], IntegratorLoopSeries(0.77, 0.5, r.time_s[i], 1), 1e-13);
  }
  // Open loop, delay 0.123 s = 12.3 steps: the fractional step (modified z-transform).
  const TimeResponse q = InputResponse(Tf("exp(-0.123*s)/(s+1)"), ramp, {});
  for (std::size_t i = 0; i < q.time_s.size(); ++i) {
    const double u = q.time_s[i] - 0.123;
    const double want = u <= 0.0 ? 0.0 : u - 1.0 + std::exp(-u);
    EXPECT_NEAR(q.response[i], want, 1e-14) << "t = " << q.time_s[i];
  }
  // A closed loop's delay off the input grid is refused, naming --input.
  try {
    InputResponse(Tf("0.77*exp(-0.505*s)/s"), ramp, closed);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().input, "--input");
  }
}

TEST(TimeResponse, SampledInputCsvErrorsNameTheLine) {
  EXPECT_EQ(ParseSampledInputCsv("time_s,u\n0,1\n0.5,2\n1,3\n", "in.csv").value.size(), 3u);
  auto line_of = [](const std::string& text) -> std::size_t {
    try {
      ParseSampledInputCsv(text, "in.csv");
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().input, "in.csv");
      return e.where().line.value_or(0);
    }
    return 0;
  };
  EXPECT_EQ(line_of("t,u\n0,1\n1,2\n"), 1u);
  EXPECT_EQ(line_of("time_s,u\n0.1,1\n1,2\n"), 2u);
  EXPECT_EQ(line_of("time_s,u\n0,1\n1,2\n2.5,3\n"), 4u);
  EXPECT_EQ(line_of("time_s,u\n0,1\n1,x\n"), 3u);
  EXPECT_EQ(line_of("time_s,u\n0,1\n0,2\n"), 3u);
  EXPECT_THROW(ParseSampledInputCsv("time_s,u\n0,1\n", "in.csv"), InputError);
}

TEST(TimeResponse, BadOptionsAndAlgebraicLoops) {
  EXPECT_THROW(StepResponse(Tf("1/(s+1)"), {.duration_s = -1.0}), InputError);
  EXPECT_THROW(StepResponse(Tf("s^2/(s+1)"), {.duration_s = 1.0}), InputError);
  EXPECT_THROW(StepResponse(Tf("-(s+2)/(s+1)"), {.duration_s = 1.0, .closed_loop = true}),
               InputError);
}

}  // namespace
}  // namespace locus::sim
