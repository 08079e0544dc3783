// Built-in scenarios (locus/pilot/scenarios.hpp) and their loading through LoadModel: the
// Table 1 values against the paper's table typed again here, overrides, errors, and the loops
// against the model equations written out by hand.
#include "locus/pilot/scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "locus/core/error.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus::pilot {
namespace {

using C = std::complex<double>;
double RelErr(C got, C want) {
  return std::abs(got - want) / std::abs(want);
}

bool Mentions(const std::vector<std::string>& lines, const std::string& text) {
  for (const auto& l : lines) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(PilotScenarios, ListAndFind) {
  const std::vector<std::string> names = {"hess-row1", "hess-row2", "hess-row3", "hess-row4",
                                          "hess-row5", "hess-row6", "hess-fig13"};
  const auto& list = ListBuiltinScenarios();
  ASSERT_EQ(list.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(list[i].name, names[i]);
    EXPECT_FALSE(list[i].description.empty());
    EXPECT_EQ(list[i].description.find('\n'), std::string::npos);
    EXPECT_FALSE(list[i].assumptions.empty());
    EXPECT_EQ(FindBuiltinScenario(names[i]), &list[i]);
  }
  EXPECT_EQ(FindBuiltinScenario("hess-row7"), nullptr);
  EXPECT_EQ(FindBuiltinScenario("HESS-ROW1"), nullptr);
}

TEST(PilotScenarios, DefaultsAreTable1) {
  // Table 1 (NOTES.md), typed again; NAN for "—".
  const double d = NAN;
  const double table[6][12] = {
      // k, K_e, K_edot, K2, P1, T1, T2, K1, tau0, tau1, zeta_n, omega_n
      {0, 11.1, 2.13, 2.0, 0.05, 5.0, 5.0, 1.0, 0.14, 0.2, 0.707, 10.0},
      {1, 22.2, 3.42, 2.0, 0.05, 5.0, d, 1.0, 0.14, 0.2, 0.707, 10.0},
      {2, 26.2, 10.50, 10.0, 0.20, 2.5, 2.5, 1.0, 0.14, 0.2, 0.707, 10.0},
      {0, 0.0, 87.50, 50.0, 1.00, 2.0, 0.5, 1.0, 0.20, 0.0, 0.707, 10.0},
      {0, 0.0, 87.50, 50.0, 1.00, 2.0, 0.5, 1.0, 0.50, 0.2, 0.707, 10.0},
      {1, 0.77, 0.0, 10.0, 0.00, 0.2, d, 1.0, 0.50, d, 0.707, 10.0},
  };
  const std::vector<std::string> keys = {"k",  "K_e", "K_edot", "K2",   "P1",     "T1",
                                         "T2", "K1",  "tau0",   "tau1", "zeta_n", "omega_n"};
  EXPECT_EQ(StructuralModelParameterNames(), keys);
  for (int row = 1; row <= 6; ++row) {
    const BuiltinScenario* s = FindBuiltinScenario("hess-row" + std::to_string(row));
    ASSERT_NE(s, nullptr);
    const Parameters defaults = s->Defaults();
    for (std::size_t j = 0; j < keys.size(); ++j) {
      const double want = table[row - 1][j];
      const auto it = defaults.find(keys[j]);
      if (std::isnan(want)) {
        EXPECT_EQ(it, defaults.end()) << "row " << row << " " << keys[j];
      } else {
        ASSERT_NE(it, defaults.end()) << "row " << row << " " << keys[j];
        EXPECT_EQ(it->second, want) << "row " << row << " " << keys[j];
      }
    }
  }
  // Vehicle parameters and their stated defaults.
  EXPECT_EQ(FindBuiltinScenario("hess-row1")->Defaults().at("K"), 1.0);
  EXPECT_EQ(FindBuiltinScenario("hess-row6")->Defaults().at("K_v"), 1.0);
  EXPECT_EQ(FindBuiltinScenario("hess-row6")->Defaults().at("T_lag"), 0.0);
  EXPECT_EQ(FindBuiltinScenario("hess-fig13")->Defaults().at("omega_rolloff"), 5.0);
  EXPECT_EQ(FindBuiltinScenario("hess-row4")->Defaults().count("K"), 0u);
}

TEST(PilotScenarios, OverridesAndErrors) {
  const BuiltinScenario& row6 = *FindBuiltinScenario("hess-row6");
  const PilotVehicleModel m = row6.Build({{"K_v", 2.0}, {"T_lag", 0.3}, {"tau0", 0.4}});
  EXPECT_EQ(m.pilot.tau0, 0.4);
  const C s(0.0, 0.9);
  EXPECT_LT(RelErr(m.vehicle.Evaluate(s), 2.0 / (s * (0.3 * s + 1.0))), 1e-15);
  EXPECT_TRUE(Mentions(m.assumptions, "K_v = 2 (default 1)"));
  EXPECT_TRUE(Mentions(m.assumptions, "tau0 = 0.4 (default 0.5)"));
  EXPECT_TRUE(Mentions({m.vehicle_description}, "T_lag = 0.3"));

  try {
    row6.Build({{"K_x", 1.0}}, "MODEL");
    FAIL() << "no error for an unknown parameter";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "K_x");
    EXPECT_EQ(e.where().input, "MODEL");
    const std::string what = e.what();
    for (const char* valid : {"K_e", "K2", "omega_n", "K_v", "T_lag"}) {
      EXPECT_NE(what.find(valid), std::string::npos) << what;
    }
  }
  EXPECT_THROW(row6.Build({{"k", 1.5}}), InputError);
  EXPECT_THROW(row6.Build({{"P1", NAN}}), InputError);
  EXPECT_THROW(row6.Build({{"K_v", -1.0}}), InputError);
  // k = 2 needs T2, which row 6 leaves "—":
  try {
    row6.Build({{"k", 2.0}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "T2");
  }
  EXPECT_NO_THROW(row6.Build({{"k", 2.0}, {"T2", 1.0}}));
}

TEST(PilotScenarios, LoadModelRow6) {
  const ModelSource src = LoadModel("hess-row6");
  EXPECT_EQ(src.kind, "builtin");
  EXPECT_EQ(src.name, "hess-row6");
  EXPECT_EQ(src.gain_name, "K_e");
  EXPECT_EQ(src.nominal_gain, 0.77);
  EXPECT_EQ(src.loop.Delay(), 0.5);
  EXPECT_TRUE(Mentions(src.assumptions, "K_v = 1"));
  EXPECT_TRUE(Mentions(src.assumptions, "delay exact"));
  // L = 0.77 exp(-0.5 s) 100 (s + 5)/((s^3 + 19.14 s^2 + 1170.7 s + 500) s).
  for (double w : {0.3, 0.8, 1.13}) {
    const C s(0.0, w);
    const C want = 0.77 * std::exp(-0.5 * s) * 100.0 * (s + 5.0) /
                   ((((s + 19.14) * s + 1170.7) * s + 500.0) * s);
    EXPECT_LT(RelErr(src.loop.FrequencyResponse(w), want), 1e-13);
  }
  // Overrides through the Parameters argument.
  const ModelSource lag = LoadModel("hess-row6", "MODEL", {{"T_lag", 0.5}, {"K_e", 1.5}});
  EXPECT_EQ(lag.nominal_gain, 1.5);
  const C s(0.0, 0.8);
  const C want = 1.5 * std::exp(-0.5 * s) * 100.0 * (s + 5.0) /
                 ((((s + 19.14) * s + 1170.7) * s + 500.0) * s * (0.5 * s + 1.0));
  EXPECT_LT(RelErr(lag.loop.FrequencyResponse(0.8), want), 1e-13);
  EXPECT_THROW(LoadModel("hess-row6", "MODEL", {{"nope", 1.0}}), InputError);
  // A zero outer-loop gain makes the loop zero: refused.
  EXPECT_THROW(LoadModel("hess-row6", "MODEL", {{"K_e", 0.0}}), InputError);
}

TEST(PilotScenarios, LoadModelTwoDelaysUsesPadeForTau1) {
  const ModelSource src = LoadModel("hess-row1");
  EXPECT_EQ(src.gain_name, "visual_gain_scale");
  EXPECT_EQ(src.nominal_gain, 1.0);
  EXPECT_EQ(src.loop.Delay(), 0.14);  // tau0 exact
  EXPECT_TRUE(Mentions(src.assumptions, "Pade"));
  // Against the exact two-delay loop (Y_c = K = 1), at w = 0.8 and 5 rad/s: the [6/6] Pade of
  // exp(-0.2 s) has error ~ (w tau1)^13 / 5e12: below 1e-12 at 0.8, below 1e-6 at 5.
  for (double w : {0.8, 5.0}) {
    const C s(0.0, w);
    const C yv = 0.95 * 11.1 + 0.05 * 2.13 * s * std::exp(-0.2 * s);
    const C ypn = 100.0 / (s * s + 14.14 * s + 100.0);
    const C h = ypn * 2.0 * s * (s + 0.2) / (s + 0.2);
    const C want = yv * std::exp(-0.14 * s) * ypn / (1.0 + h);
    EXPECT_LT(RelErr(src.loop.FrequencyResponse(w), want), w < 1.0 ? 1e-12 : 1e-6) << w;
  }
}

TEST(PilotScenarios, LoadModelRow4AndFig13) {
  const ModelSource row4 = LoadModel("hess-row4");
  EXPECT_EQ(row4.gain_name, "K_edot");
  EXPECT_EQ(row4.nominal_gain, 87.5);
  EXPECT_EQ(row4.loop.Delay(), 0.2);
  EXPECT_NE(row4.loop.Den()[0], 0.0);  // AP1's 1/s cancelled against the rate path's s
  EXPECT_TRUE(Mentions(row4.assumptions, "cancelled"));
  const ModelSource fig13 = LoadModel("hess-fig13");
  EXPECT_EQ(fig13.loop.Delay(), 0.14);
  EXPECT_TRUE(Mentions(fig13.assumptions, "Table 1 row 1"));
  EXPECT_TRUE(Mentions(fig13.assumptions, "omega_rolloff = 5"));
}

TEST(PilotScenarios, ExpressionsStillParse) {
  // A name that is not a scenario goes to the expression parser (its errors are its own).
  EXPECT_THROW(LoadModel("hess-row9"), InputError);
}

}  // namespace
}  // namespace locus::pilot
