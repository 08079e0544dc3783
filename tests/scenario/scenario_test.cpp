// Scenario files: the forms of [model], analysis options, plots, and an error with file, line
// and key for every kind of bad input.
#include "locus/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include "locus/core/error.hpp"

namespace locus {
namespace {

// Runs ParseScenario and returns the InputError it throws (fails the test when none is thrown).
InputError ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "bad.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("none");
}

TEST(Scenario, ExpressionWithParameters) {
  const Scenario sc = ParseScenario(R"(
description = "integrator with delay"
[parameters]
K = 0.77
tau = 0.5
[model]
expression = "K*exp(-tau*s)/s"
gain_name = "K"
[analysis]
delay = "pade:4"
range_rad_s = [0.01, 100.0]
gains = [1e-3, 1e3]
[[plot]]
type = "bode"
file = "out.svg"
)",
                                    "good.toml", "/tmp/x");
  EXPECT_EQ(sc.description, "integrator with delay");
  EXPECT_EQ(sc.analysis.delay, "pade:4");
  ASSERT_TRUE(sc.analysis.range_rad_s.has_value());
  EXPECT_EQ(sc.analysis.range_rad_s->second, 100.0);
  ASSERT_EQ(sc.plots.size(), 1u);
  EXPECT_EQ(sc.plots[0].file, "/tmp/x/out.svg");
  const ModelSource m = sc.Build();
  EXPECT_DOUBLE_EQ(m.loop.Delay(), 0.5);
  EXPECT_DOUBLE_EQ(m.loop.ZpkGain(), 0.77);
  EXPECT_EQ(m.gain_name, "K");
  EXPECT_DOUBLE_EQ(m.nominal_gain, 0.77);
  // Overrides, as sweeps use them.
  const ModelSource m2 = sc.Build({{"tau", 0.25}});
  EXPECT_DOUBLE_EQ(m2.loop.Delay(), 0.25);
  EXPECT_THROW(sc.Build({{"nope", 1.0}}), InputError);
}

TEST(Scenario, PolesZerosGainWithPairs) {
  const Scenario sc = ParseScenario(R"(
[model]
zeros = [-2]
poles = [0.0, [-1.0, 2.0]]
gain = 3
delay_s = 0.1
)",
                                    "zpk.toml");
  const ModelSource m = sc.Build();
  // 3 (s + 2) / (s (s^2 + 2 s + 5))
  EXPECT_EQ(m.loop.Den(), Polynomial::FromAscending({0.0, 5.0, 2.0, 1.0}));
  EXPECT_EQ(m.loop.Num(), Polynomial::FromAscending({6.0, 3.0}));
  EXPECT_DOUBLE_EQ(m.loop.Delay(), 0.1);
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  {
    const InputError e = ErrorOf("[model]\nexpression = \"1/s\"\ncolour = 3\n");
    EXPECT_EQ(e.where().input, "bad.toml");
    EXPECT_EQ(e.where().line, 3u);
    EXPECT_EQ(e.where().key, "model.colour");
  }
  {
    const InputError e = ErrorOf("[model]\nexpression = 12\n");
    EXPECT_EQ(e.where().line, 2u);
    EXPECT_EQ(e.where().key, "model.expression");
    EXPECT_NE(std::string(e.what()).find("expected a string"), std::string::npos);
  }
  {
    const InputError e = ErrorOf("[model\nexpression = \"1/s\"\n");
    EXPECT_EQ(e.where().line, 1u);
    EXPECT_NE(std::string(e.what()).find("TOML syntax"), std::string::npos);
  }
  {
    const InputError e = ErrorOf("description = \"no model\"\n");
    EXPECT_EQ(e.where().key, "model");
  }
  {
    const InputError e = ErrorOf("[model]\nexpression = \"1/s\"\npoles = [1]\n");
    EXPECT_EQ(e.where().key, "model");
  }
  {
    const InputError e =
        ErrorOf("[model]\nexpression = \"1/s\"\n[analysis]\nrange_rad_s = [10.0, 1.0]\n");
    EXPECT_EQ(e.where().line, 4u);
    EXPECT_EQ(e.where().key, "analysis.range_rad_s");
  }
  {
    const InputError e = ErrorOf("[model]\nexpression = \"1/s\"\n[analysis]\ndelay = \"pade:x\"\n");
    EXPECT_EQ(e.where().key, "analysis.delay");
  }
  {
    const InputError e = ErrorOf("[parameters]\nK = nan\n[model]\nexpression = \"K/s\"\n");
    EXPECT_EQ(e.where().line, 2u);
    EXPECT_EQ(e.where().key, "parameters.K");
  }
  {
    const InputError e =
        ErrorOf("[model]\nexpression = \"1/s\"\n[[plot]]\ntype = \"pie\"\nfile = \"a.png\"\n");
    EXPECT_EQ(e.where().line, 4u);
    EXPECT_EQ(e.where().key, "plot[0].type");
  }
  {
    const InputError e = ErrorOf("[model]\npoles = [[1.0, 2.0, 3.0]]\n");
    EXPECT_EQ(e.where().key, "model.poles[0]");
  }
  {
    const InputError e = ErrorOf("[model]\nzeros = [1]\ngain = 2\n");
    EXPECT_EQ(e.where().key, "model.poles");
  }
}

TEST(Scenario, BadExpressionIsReportedAtLoad) {
  EXPECT_THROW(ParseScenario("[model]\nexpression = \"1/(s+\"\n", "bad.toml"), InputError);
  EXPECT_THROW(LoadScenarioFile("/nonexistent/file.toml"), InputError);
}

}  // namespace
}  // namespace locus
