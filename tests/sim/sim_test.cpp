// The simulation unit (locus/sim/sim.hpp and its private parts in lib/sim/src/sim_detail.hpp)
// against independent values: closed-form step responses and zero-order-hold maps, the C++
// standard's fixed output of std::mt19937_64, statistics with bounds derived from the process, the
// describing function of the sampled loop derived by Poisson summation, and the stability
// verdict of locus::Margins.
#include "locus/sim/sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/pilot/scenarios.hpp"
#include "sim_detail.hpp"

namespace locus::sim {
namespace {

using C = std::complex<double>;
constexpr double kPi = std::numbers::pi;

TransferFunction Tf(std::vector<double> num_desc, std::vector<double> den_desc) {
  return TransferFunction(Polynomial::FromDescending(num_desc),
                          Polynomial::FromDescending(den_desc));
}

// Output samples of a discrete system for a unit step input (u_k = 1 for k >= 0).
std::vector<double> StepSamples(const detail::DiscreteSystem& d, int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.Order());
  std::vector<double> y;
  for (int k = 0; k < n; ++k) {
    y.push_back((d.Order() ? d.C.dot(x) : 0.0) + d.D);
    if (d.Order()) x = d.Phi * x + d.Gamma;
  }
  return y;
}

// --- Zero-order hold ------------------------------------------------------------------------

TEST(SimZoh, FirstOrderMatchesClosedForm) {
  // G = b / (s + a): Phi = exp(-a dt), C Gamma = b (1 - exp(-a dt)) / a.
  const double a = 3.0, b = 2.5, dt = 0.05;
  const auto c = detail::Realize(Tf({b}, {1.0, a}), "G");
  const auto d = detail::ZeroOrderHold(c, dt);
  ASSERT_EQ(d.Order(), 1);
  EXPECT_NEAR(d.Phi(0, 0), std::exp(-a * dt), 1e-15);
  EXPECT_NEAR(d.C(0) * d.Gamma(0), b * (1.0 - std::exp(-a * dt)) / a, 1e-15);
  EXPECT_EQ(d.D, 0.0);
}

TEST(SimZoh, StepSamplesAreTheContinuousStepResponse) {
  // A step is held exactly by a zero-order hold, so the samples equal the continuous step
  // response at t_k. Second order: 1 - exp(-zeta wn t) (cos wd t + zeta/sqrt(1-zeta^2) sin wd t).
  const double wn = 10.0, zeta = 0.3, dt = 0.01;
  const auto d =
      detail::ZeroOrderHold(detail::Realize(Tf({wn * wn}, {1.0, 2 * zeta * wn, wn * wn}), "G"), dt);
  const auto y = StepSamples(d, 300);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    const double exact =
        1 - std::exp(-zeta * wn * t) *
                (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
    EXPECT_NEAR(y[k], exact, 1e-13) << "k = " << k;
  }
  // Biproper with a real and a complex pair, an integrator, zeros:
  // (s+1)(s^2+2s+5)/(s(s+2)(s^2+s+4)) step response by partial fractions of (s+1)(s^2+2s+5)/(s^2
  // (s+2)(s^2+s+4)), evaluated here with residues computed from the factors directly.
  const TransferFunction g = Tf({1.0, 3.0, 7.0, 5.0}, {1.0, 3.0, 6.0, 8.0, 0.0});
  const auto d2 = detail::ZeroOrderHold(detail::Realize(g, "G"), dt);
  const auto y2 = StepSamples(d2, 200);
  // Y(s) = N(s) / (s^2 (s + 2)(s^2 + s + 4)): the double pole at 0 gives A t + B; pole -2 gives
  // R exp(-2t); the pair gives 2 Re(Q exp(p t)).
  auto n = [](C s) { return (s + 1.0) * (s * s + 2.0 * s + 5.0); };
  const C p(-0.5, std::sqrt(15.0) / 2.0);
  const double A = (n(0.0) / (2.0 * 4.0)).real();  // lim s^2 Y at 0
  // B = d/ds [N / ((s+2)(s^2+s+4))] at 0
  auto f = [&](C s) { return n(s) / ((s + 2.0) * (s * s + s + 4.0)); };
  const double hstep = 1e-5;
  const double B = ((f(hstep) - f(-hstep)) / (2 * hstep)).real();
  const double R = (n(-2.0) / (4.0 * (4.0 - 2.0 + 4.0))).real();
  const C Q = n(p) / (p * p * (p + 2.0) * (p - std::conj(p)));
  for (int k = 0; k < 200; ++k) {
    const double t = k * dt;
    const double exact = A * t + B + R * std::exp(-2.0 * t) + 2.0 * (Q * std::exp(p * t)).real();
    EXPECT_NEAR(y2[k], exact, 1e-8) << "k = " << k;
  }
}

TEST(SimZoh, DoubleIntegratorAndGain) {
  const double dt = 0.1;
  const auto y =
      StepSamples(detail::ZeroOrderHold(detail::Realize(Tf({2.0}, {1.0, 0.0, 0.0}), "G"), dt), 20);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(y[k], 2.0 * (k * dt) * (k * dt) / 2.0, 1e-13);
  const auto g = detail::ZeroOrderHold(detail::Realize(TransferFunction::Gain(3.5), "K"), dt);
  EXPECT_EQ(g.Order(), 0);
  EXPECT_EQ(g.D, 3.5);
  EXPECT_THROW(detail::Realize(Tf({1.0, 0.0}, {1.0}), "improper"), InputError);
}

TEST(SimZoh, StationaryVarianceOfFirstOrder) {
  // x+ = a x + g w, y = c x: var = c^2 g^2 / (1 - a^2).
  detail::DiscreteSystem d;
  d.Phi = Eigen::MatrixXd::Constant(1, 1, 0.97);
  d.Gamma = Eigen::VectorXd::Constant(1, 0.4);
  d.C = Eigen::RowVectorXd::Constant(1, 1.5);
  EXPECT_NEAR(detail::StationaryVariance(d), 1.5 * 1.5 * 0.16 / (1 - 0.97 * 0.97), 1e-12);
}

// --- Random numbers -------------------------------------------------------------------------

TEST(SimRandom, UniformFollowsTheStandardSequence) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489) is
  // 9981545732273789042.
  detail::Random r(5489);
  double u = 0.0;
  for (int i = 0; i < 10000; ++i) u = r.Uniform();
  EXPECT_EQ(u, static_cast<double>(9981545732273789042ULL >> 11) * 0x1.0p-53);
}

TEST(SimRandom, NormalMoments) {
  detail::Random r(7);
  const int n = 200000;
  double s1 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  // 5 sigma bounds: sd(mean) = 1/sqrt(n), sd(mean of x^2) = sqrt(2/n), sd(mean x^4) = sqrt(96/n).
  EXPECT_NEAR(s1 / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));
}

// --- The loop -------------------------------------------------------------------------------

pilot::PilotVehicleModel Row(const std::string& name, const Parameters& overrides = {}) {
  return pilot::FindBuiltinScenario(name)->Build(overrides);
}

// Row 2 of Table 1 typed from NOTES.md: k = 1, K2 = 2, T1 = 5, K1 = 1, tau0 = 0.14, zeta_n =
// 0.707, omega_n = 10; the inner closed loop Y_pn / (1 + Y_pn Y_f Y_m) written out. The vehicle
// gain K = 0.5 (the scenario default K = 1 is just unstable: locus margins, GM -0.49 dB at P1 = 0).
C Row2Inner(C s) {
  const double wn = 10.0, zn = 0.707;
  const C ypn = wn * wn / (s * s + 2.0 * zn * wn * s + wn * wn);
  const C yfym = 1.0 * s / (s + 1.0 / 5.0) * 2.0;
  return ypn / (1.0 + ypn * yfym);
}

TEST(SimMeasure, NoSwitchNoRemnantEqualsAnalyticToDiscretizationError) {
  const double K_e = 22.2, tau0 = 0.14, dt = 0.002;
  const auto model = Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}});
  SimulationOptions o;
  o.step_s = dt;
  o.warmup_s = 300.0;  // the inner loop's slow pole (about -0.066/s) has decayed by exp(-20)
  o.duration_s = 400.0;
  SumOfSinesDesign design;
  design.omega_max_rad_s = 20.0;
  Forcing f;
  f.sines = DesignSumOfSines(design, o.duration_s - o.warmup_s);
  const SimulationResult r = Simulate(model, f, o);
  ASSERT_FALSE(r.diverged);
  const int n0 = static_cast<int>(std::llround(tau0 / dt));
  const Measurement m = Measure(r, model);
  ASSERT_EQ(m.points.size(), 10u);
  for (const MeasuredPoint& p : m.points) {
    const double w = p.omega_rad_s;
    const C jw(0.0, w);
    // Sampled pilot with a zero-order hold on u_c (Poisson summation):
    //   Y_d = K_e z^-n0 sum_m G(j w_m) (1 - exp(-j w T)) / (j w_m T),  w_m = w + 2 pi m / T.
    C sum = 0.0;
    double alias_bound = 0.0;
    const double ws = 2 * kPi / dt;
    for (int mm = -4000; mm <= 4000; ++mm) {
      const double wm = w + mm * ws;
      const C term = Row2Inner(C(0.0, wm)) * (1.0 - std::exp(C(0.0, -w * dt))) / (C(0.0, wm) * dt);
      sum += term;
      if (mm != 0) alias_bound += std::abs(Row2Inner(C(0.0, wm))) * 2.0 / (std::abs(wm) * dt);
    }
    const C sampled = K_e * std::exp(C(0.0, -w * n0 * dt)) * sum;
    const C analytic = K_e * std::exp(-tau0 * jw) * Row2Inner(jw);
    // The run is the sampled system: agreement to rounding and the decayed transient.
    EXPECT_LT(std::abs(p.pilot_measured - sampled), 1e-6 * std::abs(sampled)) << "w = " << w;
    // Against the continuous Y_p: the hold's own response exp(-j x) sin(x)/x, x = w T/2,
    // differs from 1 by at most x; the aliases add at most alias_bound |G|-terms; n0 T = tau0
    // here (0.14 / 0.002 = 70 steps), so there is no delay-rounding term.
    const double bound = K_e * (std::abs(Row2Inner(jw)) * w * dt / 2.0 + alias_bound);
    EXPECT_LT(std::abs(p.pilot_measured - analytic), bound) << "w = " << w;
    EXPECT_NEAR(std::abs(p.pilot_analytic), std::abs(analytic), 1e-9 * std::abs(analytic));
    EXPECT_LT(p.remnant_share, 1e-10);
  }
}

TEST(SimMeasure, RemnantWithinTheStatisticalBound) {
  const double K_e = 22.2, dt = 0.002, rms = 0.3;
  const auto model = Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}});
  SimulationOptions o;
  o.step_s = dt;
  o.warmup_s = 300.0;
  o.duration_s = 400.0;
  o.remnant.rms = rms;  // default filter 1 / (0.1 s + 1)
  o.seed = 11;
  Forcing f;
  f.sines = DesignSumOfSines({}, o.duration_s - o.warmup_s);
  const SimulationResult r = Simulate(model, f, o);
  ASSERT_FALSE(r.diverged);
  const Measurement m = Measure(r, model);
  const double n = m.window_steps;
  const double a = std::exp(-10.0 * dt);  // ZOH of 1/(0.1 s + 1): (1 - a) / (z - a)
  // Remnant: n_u = g H_d w scaled to variance rms^2, spectral density S(theta) = rms^2 (1 - a^2)
  // / |exp(j theta) - a|^2; its DFT amplitude N_i = (2/N) sum n_k exp(-j theta k) has
  // E|N_i|^2 = 4 S / N and is complex normal: P(|N_i| > c sqrt(E|N_i|^2)) = exp(-c^2). With ten
  // frequencies and a false-alarm probability 1e-4, c^2 = ln(1e5).
  const double c = std::sqrt(std::log(1e5));
  double largest_error = 0.0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const MeasuredPoint& p = m.points[i];
    const double w = p.omega_rad_s;
    const C jw(0.0, w);
    const double theta = w * dt;
    const double S = rms * rms * (1 - a * a) / std::norm(std::exp(C(0.0, theta)) - a);
    const double noise = c * std::sqrt(4.0 * S / n);
    // U = Y_p E + N and E = R - Y_c U give Y_meas - Y_p = N (1 + L) / (R - Y_c N); R_i is the
    // forcing amplitude of that bin. 10 % covers the sampled |1 + L| and |Y_c| (w T <= 0.03).
    double amp = 0.0;
    for (const SineComponent& s : f.sines) {
      if (std::abs(2 * kPi * s.cycles / r.window_s - w) < 1e-9) amp = s.amplitude;
    }
    ASSERT_GT(amp, 0.0);
    const C yc = 0.5 / jw;
    const C analytic = K_e * std::exp(-0.14 * jw) * Row2Inner(jw);
    const double one_plus_l = 1.1 * std::abs(1.0 + analytic * yc);
    const double stat = noise * one_plus_l / (amp - 1.1 * std::abs(yc) * noise);
    const double discretization = K_e * std::abs(Row2Inner(jw)) * w * dt;  // twice the bound above
    const double err = std::abs(p.pilot_measured - analytic);
    EXPECT_LT(err, stat + discretization) << "w = " << w;
    largest_error = std::max(largest_error, err / (stat + discretization));
  }
  // The remnant is there: the errors are not all at the noise-free level.
  EXPECT_GT(largest_error, 0.05);
}

TEST(SimLoop, DivergesExactlyWhenMarginsSayUnstable) {
  // Row 2 with P1 = 0: L = K_e Y_p' Y_c with one exact delay; the gain margin g from
  // locus::Margins is the critical factor on K_e.
  const auto nominal = Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}});
  const MarginReport report = Margins(nominal.pilot.OuterLoopExact(nominal.vehicle));
  ASSERT_TRUE(std::isfinite(report.gain_margin));
  ASSERT_EQ(report.closed_loop_stable, std::optional<bool>(true));
  for (double factor : {0.9, 1.1}) {
    const auto model =
        Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}, {"K_e", 22.2 * report.gain_margin * factor}});
    SimulationOptions o;
    o.step_s = 0.001;
    o.warmup_s = 0.0;
    o.duration_s = 150.0;
    Forcing f;
    f.sines = {{7, 1.0, 0.0}};
    const SimulationResult r = Simulate(model, f, o);
    const auto& y = r.history.output;
    auto rms = [&](std::size_t from, std::size_t to) {
      double s = 0;
      for (std::size_t i = from; i < to; ++i) s += y[i] * y[i];
      return std::sqrt(s / static_cast<double>(to - from));
    };
    if (factor < 1.0) {
      EXPECT_FALSE(r.diverged) << "factor " << factor;
      // Bounded: the last 30 s are no larger than 30-60 s in.
      EXPECT_LT(rms(120000, 150000), 1.5 * rms(30000, 60000));
    } else {
      EXPECT_TRUE(r.diverged) << "factor " << factor;
    }
  }
}

TEST(SimLoop, SameSeedSameBytes) {
  const auto model = Row("hess-row1");  // 0 < P1 < 1: random switching
  SimulationOptions o;
  o.duration_s = 8.0;
  o.warmup_s = 2.0;
  o.remnant.rms = 0.2;
  o.seed = 42;
  Forcing f;
  f.sines =
      DesignSumOfSines({.components = 4, .omega_min_rad_s = 2.0, .omega_max_rad_s = 12.0}, 6.0);
  const std::string a = HistoryCsv(Simulate(model, f, o));
  const std::string b = HistoryCsv(Simulate(model, f, o));
  EXPECT_EQ(a, b);
  o.seed = 43;
  EXPECT_NE(a, HistoryCsv(Simulate(model, f, o)));
}

TEST(SimLoop, SwitchSpendsP1OfTheTimeInPosition1) {
  const auto model = Row("hess-row3");  // P1 = 0.2
  SimulationOptions o;
  o.duration_s = 2000.0;
  o.warmup_s = 0.0;
  o.step_s = 0.005;
  o.switch_dwell_s = 0.5;
  Forcing f;
  f.sines = {{13, 0.1, 0.0}};
  const SimulationResult r = Simulate(model, f, o);
  ASSERT_FALSE(r.diverged);
  // Two-state Markov process, correlation time tc = 1/(1/D1 + 1/D2): the time average of the
  // indicator has variance about 2 P1 (1 - P1) tc / T; 5 sigma.
  const double d1 = 0.5, d2 = d1 * 0.8 / 0.2;
  const double tc = 1.0 / (1.0 / d1 + 1.0 / d2);
  EXPECT_NEAR(r.fraction_position1, 0.2, 5.0 * std::sqrt(2 * 0.2 * 0.8 * tc / o.duration_s));
  // Mean dwell in position 1: visits = changes / 2, time in 1 = fraction * T.
  const double dwell = r.fraction_position1 * o.duration_s / (r.switch_changes / 2.0);
  const double visits = r.switch_changes / 2.0;
  EXPECT_NEAR(dwell, d1, 5.0 * d1 / std::sqrt(visits));  // exponential dwell: sd = mean
}

TEST(SimLoop, RemnantHasTheGivenPower) {
  const auto model = Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}});
  SimulationOptions o;
  o.duration_s = 400.0;
  o.warmup_s = 1.0;
  o.remnant.rms = 0.7;
  Forcing f;
  f.sines = {{3, 0.1, 0.0}};
  const SimulationResult r = Simulate(model, f, o);
  double s = 0;
  const auto& x = r.history.remnant;
  for (double v : x) s += v * v;
  const double var = s / static_cast<double>(x.size());
  // AR(1) with a = exp(-10 dt): sd of the sample variance about sigma^2 sqrt(2 (1 + a^2) /
  // ((1 - a^2) N)). The start from rest lowers the first 0.5 s slightly. 5 sigma.
  const double a = std::exp(-10.0 * o.step_s);
  const double sd =
      0.49 * std::sqrt(2 * (1 + a * a) / ((1 - a * a) * static_cast<double>(x.size())));
  EXPECT_NEAR(var, 0.49, 5 * sd + 0.49 * 0.5 / 400.0);
}

TEST(SimLoop, ManipulatorLimitsHold) {
  const auto model = Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}});
  SimulationOptions o;
  o.duration_s = 20.0;
  o.warmup_s = 1.0;
  o.limits.saturation = 0.5;
  o.limits.rate_limit_per_s = 4.0;
  Forcing f;
  f.sines = DesignSumOfSines({.components = 5}, 19.0);
  const SimulationResult r = Simulate(model, f, o);
  const auto& u = r.history.vehicle_input;
  double prev = 0.0;
  bool limited = false;
  for (std::size_t i = 0; i < u.size(); ++i) {
    EXPECT_LE(std::abs(u[i]), 0.5);
    EXPECT_LE(std::abs(u[i] - prev), 4.0 * o.step_s * (1 + 1e-12));
    limited = limited || u[i] != r.history.pilot_output[i];
    prev = u[i];
  }
  EXPECT_TRUE(limited);
}

TEST(SimLoop, StepCheckedAgainstTheFastestMode) {
  const auto model = Row("hess-row2");
  SimulationOptions o;
  o.step_s = 0.05;
  o.duration_s = 10.0;
  o.warmup_s = 0.0;
  Forcing f;
  f.sines = {{3, 1.0, 0.0}};
  try {
    Simulate(model, f, o);
    FAIL() << "a step of 0.05 s must be refused";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fastest mode"), std::string::npos) << what;
    EXPECT_NE(what.find("0.05"), std::string::npos) << what;
  }
}

TEST(SimForcing, DesignAndCsv) {
  const auto s = DesignSumOfSines({}, 100.0);
  ASSERT_EQ(s.size(), 10u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int d = 2; d * d <= s[i].cycles; ++d) EXPECT_NE(s[i].cycles % d, 0);  // prime
    if (i > 0) {
      EXPECT_LT(s[i - 1].cycles, s[i].cycles);
    }
  }
  const Forcing f = ParseForcingCsv("time_s,value\n0,1\n1,2\n", "x.csv");
  EXPECT_EQ(f.signal_value.size(), 2u);
  EXPECT_THROW(ParseForcingCsv("time_s,value\n0,1\n0,2\n", "x.csv"), InputError);
  EXPECT_THROW(ParseForcingCsv("time_s,value\n0,abc\n", "x.csv"), InputError);
}

TEST(SimForcing, CsvSignalDrivesTheLoop) {
  // With the vehicle K/s and P1 = 0 a constant command gives zero error in steady state.
  const auto model = Row("hess-row2", {{"P1", 0.0}, {"K", 0.5}});
  SimulationOptions o;
  o.duration_s = 200.0;
  o.warmup_s = 0.0;
  o.step_s = 0.01;
  const Forcing f = ParseForcingCsv("time_s,value\n0,1\n1000,1\n", "step.csv");
  const SimulationResult r = Simulate(model, f, o);
  EXPECT_NEAR(r.history.output.back(), 1.0, 1e-3);
  EXPECT_THROW(Measure(r, model), InputError);
}

}  // namespace
}  // namespace locus::sim
