// Sweeps of sparse state-space models (locus/study/study.hpp, "Sparse targets"): every row equals
// the single-point response-based margins of the same model built directly (spec text,
// PilotFactor), rows are identical for any number of jobs, a small chain swept through a scenario
// file equals the sweep of its transfer function (StateSpace -> TF path, the roots-based margins,
// JwCrossings and the quasi-polynomial dominant pole), and parameter names map as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "locus/core/error.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/study/study.hpp"

namespace locus::study {
namespace {

std::size_t Column(const SweepResult& r, const std::string& name) {
  for (std::size_t c = 0; c < r.measure_columns.size(); ++c) {
    if (r.measure_columns[c] == name) return c;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::string Number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// "(c0+c1*s+...)" of a polynomial, every coefficient round-trip.
std::string PolyText(const Polynomial& p) {
  std::string out = "(";
  for (int i = 0; i <= p.Degree(); ++i) {
    out += (i > 0 ? "+" : "") + Number(p[i]) + (i > 0 ? "*s^" + std::to_string(i) : "");
  }
  return out + ")";
}

const char* const kChain = "mass-chain:120,m=0.01,k=2000,c=0.4,ends=free,output=velocity";

// The task's pilot/vehicle sweep (smaller chain): k and gain swept with hess-row6 in series; each
// row equals Margins of the model written out as a spec, and --jobs does not change a bit.
TEST(SparseStudy, SweepEqualsSingleMarginsOfTheSameSpec) {
  const std::string base = std::string(kChain) + ",pilot=hess-row6";
  const StudyTarget target = StudyTarget::Load(base);
  EXPECT_TRUE(target.IsSparse());
  EXPECT_FALSE(target.IsPilot());
  const Grid grid =
      MakeGrid({ParseParameterAxis("k=1000:4000:2"), ParseParameterAxis("gain=0.5:2:2")});
  const std::vector<std::string> measures = ParseMeasureList(
      "gain_margin,phase_margin_deg,delay_margin_s,crossover_rad_s,"
      "closed_loop_stable,jw_crossing",
      target.IsPilot());
  SweepOptions one;
  one.jobs = 1;
  SweepOptions two;
  two.jobs = 2;
  const SweepResult a = RunSweep(target, grid, measures, one);
  const SweepResult b = RunSweep(target, grid, measures, two);
  ASSERT_EQ(a.rows.size(), 4u);
  ASSERT_EQ(b.rows.size(), 4u);
  // Not bit-identical: the same point evaluated after another one in the same process can
  // differ in the last digits (up to ~3e-12 relative, the Brent tolerance on a shifted bracket;
  // see the README). kRel bounds that.
  const double kRel = 1e-10;
  const auto near = [kRel](double x, double y) {
    return x == y || std::abs(x - y) <= kRel * std::max(std::abs(x), std::abs(y));
  };
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    for (std::size_t c = 0; c < a.measure_columns.size(); ++c) {
      EXPECT_TRUE(near(a.rows[i].values[c], b.rows[i].values[c]))
          << a.measure_columns[c] << " row " << i << ": " << a.rows[i].values[c] << " vs "
          << b.rows[i].values[c];
    }
  }
  for (const PointResult& row : a.rows) {
    EXPECT_EQ(row.error, "");
    // The same chain as a spec: the k and gain keys written into the text.
    const std::string spec = "mass-chain:120,m=0.01,k=" + Number(row.parameters[0]) +
                             ",c=0.4,ends=free,output=velocity,gain=" + Number(row.parameters[1]) +
                             ",pilot=hess-row6";
    const MarginReport m = Margins(LoadAnyModel(spec));
    EXPECT_TRUE(near(row.values[Column(a, "gain_margin")], m.gain_margin)) << spec;
    EXPECT_TRUE(near(row.values[Column(a, "phase_margin_deg")], m.phase_margin_deg)) << spec;
    EXPECT_TRUE(near(row.values[Column(a, "delay_margin_s")], m.delay_margin_s)) << spec;
    EXPECT_TRUE(near(row.values[Column(a, "crossover_rad_s")], m.phase_margin_omega_rad_s)) << spec;
    ASSERT_TRUE(m.closed_loop_stable.has_value()) << m.nyquist.reason;
    EXPECT_EQ(row.values[Column(a, "closed_loop_stable")], *m.closed_loop_stable ? 1.0 : 0.0);
    ASSERT_FALSE(m.phase_crossovers.empty());
    EXPECT_TRUE(near(row.values[Column(a, "jw_crossing_rad_s")], m.phase_crossovers[0].omega_rad_s))
        << spec;
    EXPECT_TRUE(near(row.values[Column(a, "jw_crossing_gain")], m.phase_crossovers[0].gain_margin))
        << spec;
  }
  // The gain scales L and not its phase: the lowest j omega crossing stays, its gain K = 1/|L|
  // at gain 2 is a quarter of that at gain 0.5.
  EXPECT_NEAR(a.rows[1].values[Column(a, "jw_crossing_gain")],
              a.rows[0].values[Column(a, "jw_crossing_gain")] / 4.0,
              1e-9 * a.rows[0].values[Column(a, "jw_crossing_gain")]);
}

// A pilot parameter (tau0 of hess-row6) swept on the chain: the row equals the loop built from
// PilotFactor with that override and the chain.
TEST(SparseStudy, PilotParameterRebuildsThePilot) {
  const StudyTarget target = StudyTarget::Load(std::string(kChain) + ",pilot=hess-row6");
  EXPECT_EQ(target.ParameterColumn("tau0"), "tau0_s");
  const Grid grid = MakeGrid({ParseParameterAxis("tau0=0.1:0.3:2")});
  const SweepResult r = RunSweep(target, grid, {"phase_margin_deg", "gain_margin"});
  ASSERT_EQ(r.rows.size(), 2u);
  for (const PointResult& row : r.rows) {
    ASSERT_EQ(row.error, "");
    std::vector<std::string> unused;
    const TransferFunction pilot =
        PilotFactor("hess-row6", "test", &unused, {{"tau0", row.parameters[0]}});
    EXPECT_EQ(pilot.Delay(), row.parameters[0]);
    std::string chain_pilot;
    const MassChainOptions o =
        ParseMassChainSpec(std::string(kChain).substr(11), "test", &chain_pilot);
    const MarginReport m = Margins(SparseLoop(MassChain(o), pilot));
    EXPECT_NEAR(row.values[0], m.phase_margin_deg, 1e-9);
    EXPECT_NEAR(row.values[1], m.gain_margin, 1e-10 * m.gain_margin);
  }
  EXPECT_NE(r.rows[0].values[0], r.rows[1].values[0]);
}

TEST(SparseStudy, ParameterNamesAndErrors) {
  const StudyTarget target = StudyTarget::Load(std::string(kChain) + ",pilot=hess-row6");
  EXPECT_EQ(target.NominalValue("k").value_or(0.0), 2000.0);
  EXPECT_EQ(target.NominalValue("n").value_or(0.0), 120.0);
  // The vehicle gain of hess-row6 is replaced by the chain: not a parameter here.
  EXPECT_THROW(RunSweep(target, MakeGrid({ParseParameterAxis("K_v=1:2:2")}), {"gain_margin"}),
               InputError);
  // The Pade option does not apply to a sparse model.
  SweepOptions pade;
  pade.measure.pade_order = 4;
  EXPECT_THROW(
      RunSweep(target, MakeGrid({ParseParameterAxis("k=1000:2000:2")}), {"gain_margin"}, pade),
      InputError);
  // inner_real_root needs a pilot scenario.
  EXPECT_THROW(ParseMeasureList("inner_real_root", target.IsPilot()), InputError);
  // A non-integer number of masses is a row error, the other row is computed.
  const SweepResult r =
      RunSweep(target, MakeGrid({ParseParameterAxis("n=100.5:100:2")}), {"gain_margin"});
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_NE(r.rows[0].error.find("integer"), std::string::npos) << r.rows[0].error;
  EXPECT_TRUE(std::isnan(r.rows[0].values[0]));
  EXPECT_EQ(r.rows[1].error, "");
  EXPECT_TRUE(std::isfinite(r.rows[1].values[0]));
}

// A 3-mass chain in a scenario file with a lead compensator and a delay in series, K swept:
// the sparse sweep equals the sweep of the expression K * lead * chain TF
// (chain.ToTransferFunction: the dense StateSpace -> TF path), every measure of the
// transfer-function path.
TEST(SparseStudy, SmallChainSweepEqualsTransferFunctionSweep) {
  const auto dir = std::filesystem::temp_directory_path() / "locus_sparse_study_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "chain3.toml").string();
  const std::string lead = "K*(4*s+8)/(0.05*s^2+s)*exp(-0.05*s)";
  {
    std::ofstream out(file);
    out << "[parameters]\nK = 1.0\n\n[model]\nmass_chain = \"3,c=0.2\"\nseries = \"" << lead
        << "\"\n";
  }
  MassChainOptions o;
  o.masses = 3;
  o.damping_n_s_m = 0.2;
  const TransferFunction chain = MassChain(o).ToTransferFunction();
  const std::string expression = lead + "*" + PolyText(chain.Num()) + "/" + PolyText(chain.Den());
  const StudyTarget sparse = StudyTarget::Load(file);
  const StudyTarget tf = StudyTarget::Load(expression);
  ASSERT_TRUE(sparse.IsSparse());
  const Grid grid = MakeGrid({ParseParameterAxis("K=0.2:1.2:3")});
  const std::vector<std::string> measures = ParseMeasureList(
      "gain_margin,phase_margin_deg,delay_margin_s,crossover_rad_s,phase_crossover_rad_s,"
      "closed_loop_stable,dominant_pole,dominant_damping,jw_crossing",
      false);
  const SweepResult a = RunSweep(sparse, grid, measures);
  const SweepResult b = RunSweep(tf, grid, measures);
  ASSERT_EQ(a.measure_columns, b.measure_columns);
  ASSERT_EQ(a.rows.size(), 3u);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].error, "") << "K = " << a.rows[i].parameters[0];
    ASSERT_EQ(b.rows[i].error, "") << "K = " << b.rows[i].parameters[0];
    for (std::size_t c = 0; c < a.measure_columns.size(); ++c) {
      const double x = a.rows[i].values[c], y = b.rows[i].values[c];
      const std::string& name = a.measure_columns[c];
      if (std::isinf(y)) {
        EXPECT_EQ(x, y) << name;
      } else {
        const double scale = name.find("_deg") != std::string::npos ? 1.0 : std::abs(y);
        EXPECT_NEAR(x, y, 1e-8 * std::max(scale, 1e-3))
            << name << " at K = " << a.rows[i].parameters[0];
      }
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace locus::study
