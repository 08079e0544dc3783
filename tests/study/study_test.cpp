// Design studies (locus/study/study.hpp): grid specs, sweep values against the single-point
// analyses and against closed forms, determinism across --jobs, shards merged against the unsharded
// run, and `solve` against the closed-form gain of K/(s(s+1)(s+2)) for a phase margin.
#include "locus/study/study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus::study {
namespace {

constexpr double kPi = std::numbers::pi;
const char* const kCubic = "K/(s*(s+1)*(s+2))";

std::size_t Column(const SweepResult& r, const std::string& name) {
  for (std::size_t c = 0; c < r.measure_columns.size(); ++c) {
    if (r.measure_columns[c] == name) return c;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

SweepOptions Jobs(int jobs) {
  SweepOptions o;
  o.jobs = jobs;
  return o;
}

Grid OneAxis(const std::string& spec) {
  return MakeGrid({ParseParameterAxis(spec)});
}

TEST(StudyGrid, LinearAndLogAxes) {
  const ParameterAxis lin = ParseParameterAxis("T1=5:0.2:5");
  EXPECT_EQ(lin.name, "T1");
  const std::vector<double> v = lin.Values();
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v.front(), 5.0);
  EXPECT_EQ(v.back(), 0.2);
  EXPECT_NEAR(v[2], 2.6, 1e-15);
  const std::vector<double> g = ParseParameterAxis("K=0.01:100:5:log").Values();
  ASSERT_EQ(g.size(), 5u);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g[i], std::pow(10.0, -2.0 + static_cast<double>(i)), 1e-13 * g[i]);
  }
  EXPECT_EQ(g.back(), 100.0);
  EXPECT_EQ(ParseParameterAxis("x=3:4:1").Values(), std::vector<double>{3.0});
}

TEST(StudyGrid, RowMajorFirstAxisSlowest) {
  const Grid grid = MakeGrid({ParseParameterAxis("a=0:1:2"), ParseParameterAxis("b=10:30:3")});
  ASSERT_EQ(grid.Size(), 6u);
  EXPECT_EQ(grid.Point(0), (std::vector<double>{0.0, 10.0}));
  EXPECT_EQ(grid.Point(2), (std::vector<double>{0.0, 30.0}));
  EXPECT_EQ(grid.Point(3), (std::vector<double>{1.0, 10.0}));
  EXPECT_THROW(MakeGrid({ParseParameterAxis("a=0:1:2"), ParseParameterAxis("a=0:1:2")}),
               InputError);
}

TEST(StudyGrid, BadSpecsAreInputErrors) {
  for (const char* bad :
       {"T1", "=1:2:3", "T1=1:2", "T1=1:2:3:4:5", "T1=a:2:3", "T1=1:2:0", "T1=1:2:2.5",
        "T1=-1:2:3:log", "T1=1:2:3:cubic", "T1=1:1:3", "T1=inf:2:3", "T 1=1:2:3"}) {
    EXPECT_THROW(ParseParameterAxis(bad), InputError) << bad;
  }
}

TEST(StudyGrid, ShardsPartitionThePoints) {
  for (std::size_t total : {0u, 1u, 7u, 100u}) {
    for (int n : {1, 3, 8}) {
      std::size_t expect = 0;
      for (int i = 1; i <= n; ++i) {
        const auto [first, end] = ShardRange(total, i, n);
        EXPECT_EQ(first, expect);
        EXPECT_LE(first, end);
        expect = end;
      }
      EXPECT_EQ(expect, total);
    }
  }
  EXPECT_EQ(ParseShard("2/5"), (std::pair<int, int>{2, 5}));
  for (const char* bad : {"0/3", "4/3", "1", "a/b", "1/0", "-1/2"}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
}

TEST(StudyMeasures, ListsAndRejects) {
  EXPECT_EQ(ParseMeasureList("phase_margin_deg, dominant_pole_im_rad_s,phase_margin_deg", false),
            (std::vector<std::string>{"phase_margin_deg", "dominant_pole"}));
  EXPECT_THROW(ParseMeasureList("phase_margin", false), InputError);
  EXPECT_THROW(ParseMeasureList("inner_real_root", false), InputError);
  EXPECT_NO_THROW(ParseMeasureList("inner_real_root", true));
}

// G = K/(s(s+1)(s+2)): phase -180 deg at w = sqrt(2), |G| = K/6 there, so GM = 6/K, the locus
// crosses at w = sqrt(2) for K = 6; characteristic polynomial s^3 + 3 s^2 + 2 s + K.
TEST(StudySweep, CubicLoopAgainstClosedForms) {
  const StudyTarget target = StudyTarget::Load(kCubic);
  const SweepResult r = RunSweep(target, OneAxis("K=1:8:8"), DefaultMeasures(false), Jobs(2));
  ASSERT_EQ(r.rows.size(), 8u);
  for (const auto& row : r.rows) {
    const double k = row.parameters[0];
    EXPECT_TRUE(row.error.empty()) << row.error;
    EXPECT_NEAR(row.values[Column(r, "gain_margin")], 6.0 / k, 1e-10 * 6.0 / k);
    EXPECT_NEAR(row.values[Column(r, "gain_margin_db")], 20.0 * std::log10(6.0 / k), 1e-9);
    EXPECT_NEAR(row.values[Column(r, "phase_crossover_rad_s")], std::sqrt(2.0), 1e-11);
    EXPECT_NEAR(row.values[Column(r, "jw_crossing_rad_s")], std::sqrt(2.0), 1e-11);
    EXPECT_NEAR(row.values[Column(r, "jw_crossing_gain")], 6.0 / k, 1e-10 * 6.0 / k);
    if (k != 6.0) {
      EXPECT_EQ(row.values[Column(r, "closed_loop_stable")], k < 6.0 ? 1.0 : 0.0);
    }
    // The gain crossover w_c: w sqrt(w^2 + 1) sqrt(w^2 + 4) = K; PM = 180 - 90 - atan w - atan w/2.
    const double wc = row.values[Column(r, "crossover_rad_s")];
    EXPECT_NEAR(wc * std::sqrt(wc * wc + 1) * std::sqrt(wc * wc + 4), k, 1e-10 * k);
    const double pm = 90.0 - (std::atan(wc) + std::atan(wc / 2)) * 180.0 / kPi;
    EXPECT_NEAR(row.values[Column(r, "phase_margin_deg")], pm, 1e-9);
    // DM = (PM wrapped to [0, 360) deg) / w_c (margins.hpp: MATLAB's DelayMargin). At K = 6 the
    // PM is 0 (marginal): the computed one is +-1e-14, and DM is 0 or 360 deg / w_c by its sign.
    const double reported_pm = row.values[Column(r, "phase_margin_deg")];
    const double pm_wrapped = (k == 6.0 ? reported_pm : pm) < 0.0 ? pm + 360.0 : pm;
    EXPECT_NEAR(row.values[Column(r, "delay_margin_s")], pm_wrapped * kPi / 180.0 / wc, 1e-9);
    if (k == 6.0) {  // poles -3 and +-j sqrt(2)
      EXPECT_NEAR(row.values[Column(r, "dominant_pole_re_1_s")], 0.0, 1e-12);
      EXPECT_NEAR(row.values[Column(r, "dominant_pole_im_rad_s")], std::sqrt(2.0), 1e-12);
      EXPECT_NEAR(row.values[Column(r, "dominant_damping")], 0.0, 1e-12);
    }
  }
}

TEST(StudySweep, ValuesEqualSinglePointAnalyses) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const SweepResult r =
      RunSweep(target, OneAxis("T1=5:0.2:4"),
               {"phase_margin_deg", "crossover_rad_s", "gain_margin", "delay_margin_s"}, Jobs(3));
  EXPECT_EQ(r.parameter_columns, std::vector<std::string>{"T1_s"});
  for (const auto& row : r.rows) {
    const MarginReport m =
        Margins(LoadModel("hess-row6", "MODEL", {{"T1", row.parameters[0]}}).loop);
    EXPECT_EQ(row.values[Column(r, "phase_margin_deg")], m.phase_margin_deg);
    EXPECT_EQ(row.values[Column(r, "crossover_rad_s")], m.phase_margin_omega_rad_s);
    EXPECT_EQ(row.values[Column(r, "gain_margin")], m.gain_margin);
    EXPECT_EQ(row.values[Column(r, "delay_margin_s")], m.delay_margin_s);
  }
}

// Row 6 inner loop: (s^2 + 2 zeta_n omega_n s + omega_n^2)(s + 1/T1) + K1 K2 omega_n^2 s with
// zeta_n = 0.707, omega_n = 10, K1 = 1, K2 = 10 (Table 1); its real root by bisection here.
TEST(StudySweep, InnerRealRootAgainstTheCubic) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const SweepResult r = RunSweep(target, OneAxis("T1=5:0.2:3"), {"inner_real_root"}, {});
  for (const auto& row : r.rows) {
    const double t1 = row.parameters[0];
    const auto c = [t1](double s) {
      return (s * s + 14.14 * s + 100.0) * (s + 1.0 / t1) + 1000.0 * s;
    };
    double lo = -1.0 / t1, hi = 0.0;  // c(lo) = -1000/T1 < 0 < c(0) = 100/T1
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (c(mid) < 0.0 ? lo : hi) = mid;
    }
    EXPECT_NEAR(row.values[0], 0.5 * (lo + hi), 1e-12) << "T1 = " << t1;
  }
  EXPECT_NEAR(r.rows.back().values[0], -0.430, 5e-4);  // issue 6 / Fig. 11 at T1 = 0.2
}

// With the exact delay the dominant pole (Pade estimate, Newton on the quasi-polynomial) must sit
// on the j omega axis at the crossing frequency when K_e is the crossing gain (phase condition).
TEST(StudySweep, DominantPoleOnTheAxisAtTheCrossingGain) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const PointResult c = EvaluatePoint(target, {"jw_crossing"}, {});
  ASSERT_TRUE(c.error.empty()) << c.error;
  const PointResult p = EvaluatePoint(target, {"dominant_pole"}, {{"K_e", c.values[1]}});
  ASSERT_TRUE(p.error.empty()) << p.error;
  EXPECT_NEAR(p.values[0], 0.0, 1e-9);
  EXPECT_NEAR(p.values[1], c.values[0], 1e-9 * c.values[0]);
}

TEST(StudySweep, IdenticalOutputForAnyJobs) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const Grid grid = MakeGrid({ParseParameterAxis("T1=5:0.2:7"), ParseParameterAxis("K_v=0.5:2:3")});
  const auto measures = DefaultMeasures(true);
  const SweepResult one = RunSweep(target, grid, measures, Jobs(1));
  const SweepResult four = RunSweep(target, grid, measures, Jobs(4));
  ASSERT_EQ(one.rows.size(), four.rows.size());
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    const PointResult& a = one.rows[i];
    const PointResult& b = four.rows[i];
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.parameters, b.parameters);
    EXPECT_EQ(a.error, b.error);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t c = 0; c < a.values.size(); ++c) {
      // Bit for bit (NaN, an empty cell, equals NaN here).
      EXPECT_TRUE(a.values[c] == b.values[c] ||
                  (std::isnan(a.values[c]) && std::isnan(b.values[c])))
          << "point " << a.point << " column " << one.measure_columns[c];
    }
  }
}

// Shards cover the grid: their rows, in shard order, are the rows of the unsharded run (the
// merge of their outputs is tested with the writers, tests/io/study_io_test.cpp).
TEST(StudySweep, ShardsPartitionTheGrid) {
  const StudyTarget target = StudyTarget::Load(kCubic);
  const Grid grid = MakeGrid({ParseParameterAxis("K=0.5:9:10")});
  const std::vector<std::string> measures = {"phase_margin_deg", "closed_loop_stable"};
  const SweepResult all = RunSweep(target, grid, measures, {});
  std::size_t next = 0;
  for (int i = 1; i <= 3; ++i) {
    SweepOptions o;
    o.shard_index = i;
    o.shard_count = 3;
    const SweepResult part = RunSweep(target, grid, measures, o);
    EXPECT_EQ(part.first_point, next);
    for (const PointResult& row : part.rows) {
      ASSERT_LT(next, all.rows.size());
      EXPECT_EQ(row.point, all.rows[next].point);
      EXPECT_EQ(row.parameters, all.rows[next].parameters);
      EXPECT_EQ(row.values, all.rows[next].values);
      ++next;
    }
    EXPECT_EQ(part.end_point, next);
  }
  EXPECT_EQ(next, grid.Size());
}

TEST(StudySweep, FailingPointIsARowWithItsError) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const SweepResult r = RunSweep(target, OneAxis("T1=-1:1:3"), {"phase_margin_deg"}, {});
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_NE(r.rows[0].error.find("T1"), std::string::npos) << r.rows[0].error;
  EXPECT_TRUE(std::isnan(r.rows[0].values[0]));
  EXPECT_FALSE(r.rows[1].error.empty());  // T1 = 0
  EXPECT_TRUE(r.rows[2].error.empty()) << r.rows[2].error;
  EXPECT_TRUE(std::isfinite(r.rows[2].values[0]));
  EXPECT_EQ(r.rows[0].parameters, std::vector<double>{-1.0});
  EXPECT_EQ(r.rows[0].point, 0u);
}

TEST(StudySweep, NamesThatAreNotParametersAreInputErrors) {
  EXPECT_THROW(RunSweep(StudyTarget::Load("hess-row6"), OneAxis("T9=1:2:2"), {"phase_margin_deg"}),
               InputError);
  EXPECT_THROW(RunSweep(StudyTarget::Load(kCubic), OneAxis("T=1:2:2"), {"phase_margin_deg"}),
               InputError);
}

// PM = 180 - 90 - atan w - atan(w/2) = 45 deg: tan(atan w + atan w/2) = 1 gives
// w^2 + 3 w - 2 = 0, w = (sqrt(17) - 3)/2, and K = w sqrt(w^2 + 1) sqrt(w^2 + 4).
TEST(StudySolve, GainForPhaseMarginAgainstClosedForm) {
  const double w = (std::sqrt(17.0) - 3.0) / 2.0;
  const double k = w * std::sqrt(w * w + 1.0) * std::sqrt(w * w + 4.0);
  const StudyTarget target = StudyTarget::Load(kCubic);
  const SolveResult r = Solve(target, "K", "phase_margin_deg", 45.0, std::pair{0.1, 5.0});
  EXPECT_NEAR(r.value, k, r.tolerance + 4e-16 * k);
  EXPECT_LE(std::abs(r.residual), r.residual_tolerance);
  EXPECT_NEAR(r.measure_value, 45.0, 1e-9);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.tolerance, 1e-12 * 5.0);
  // 30 deg as well, through its own closed form: tan(atan w + atan w/2) = tan 60 deg.
  const double t = std::sqrt(3.0);  // (1.5 w)/(1 - w^2/2) = t  ->  t w^2/2 + 1.5 w - t = 0
  const double w30 = (-1.5 + std::sqrt(2.25 + 2.0 * t * t)) / t;
  const SolveResult r30 = Solve(target, "K", "phase_margin_deg", 30.0, std::pair{0.1, 5.0});
  const double k30 = w30 * std::sqrt(w30 * w30 + 1.0) * std::sqrt(w30 * w30 + 4.0);
  EXPECT_NEAR(r30.value, k30, r30.tolerance + 4e-16 * k30);
}

TEST(StudySolve, BracketWithoutSignChangeAndNonConvergence) {
  const StudyTarget target = StudyTarget::Load(kCubic);
  EXPECT_THROW(Solve(target, "K", "phase_margin_deg", 45.0, std::pair{2.0, 5.0}), InputError);
  SolveOptions o;
  o.max_evaluations = 2;
  EXPECT_THROW(Solve(target, "K", "phase_margin_deg", 45.0, std::pair{0.1, 5.0}, {}, o),
               NumericalError);
  EXPECT_THROW(Solve(target, "K", "closed_loop_stable", 1.0, std::pair{0.1, 5.0}), InputError);
  EXPECT_THROW(Solve(target, "K", "phase_margin_deg", 45.0, std::nullopt), InputError);
}

// Without --bracket the search starts at the nominal value. The row-6 loop is proportional to
// K_e K_v, so the crossing gain in K_e is g1 / K_v (g1 at K_v = 1): the K_v that makes it equal
// Table 1's K_e = 0.77 is g1 / 0.77.
TEST(StudySolve, AutomaticBracketAroundTheNominalValue) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const PointResult at1 = EvaluatePoint(target, {"jw_crossing"}, {});
  ASSERT_TRUE(at1.error.empty()) << at1.error;
  const SolveResult r = Solve(target, "K_v", "jw_crossing_gain", 0.77, std::nullopt);
  EXPECT_TRUE(r.bracket_automatic);
  EXPECT_NEAR(r.value, at1.values[1] / 0.77, 1e-9 * r.value);
  // T_lag has nominal 0: nothing to search around.
  EXPECT_THROW(Solve(target, "T_lag", "jw_crossing_rad_s", 0.83, std::nullopt), InputError);
}

}  // namespace
}  // namespace locus::study
