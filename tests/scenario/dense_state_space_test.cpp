// [model] state_space = { a = [[...]], b = [...], c = [...], d, delay_s } inline in a scenario:
// the transfer function (C (sI - A)^-1 B + D) e^(-s T) against hand-derived closed forms, and the
// bad entries named with their key and position.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "locus/core/error.hpp"
#include "locus/scenario/scenario.hpp"

namespace locus {
namespace {

// A = [[0, 1], [-2, -3]], B = [0, 1], C = [4, 1], D = 0.5: the controllable form of
// (s + 4)/(s^2 + 3 s + 2), plus 0.5: G(s) = (0.5 s^2 + 2.5 s + 5)/(s^2 + 3 s + 2), G(0) = 2.5,
// and the delay 0.2 s: G(j w) = that times e^(-0.2 j w).
TEST(DenseStateSpace, InlineMatricesGiveTheTransferFunction) {
  const Scenario sc = ParseScenario(R"(
[model]
state_space = { a = [[0, 1], [-2, -3]], b = [0, 1], c = [4, 1], d = 0.5, delay_s = 0.2 }
)",
                                    "dense.toml");
  const ModelSource m = sc.Build();
  EXPECT_EQ(m.loop.Delay(), 0.2);
  for (double w : {0.0, 0.3, 1.0, 7.0}) {
    const Complex s(0.0, w);
    const Complex expected =
        (0.5 * s * s + 2.5 * s + 5.0) / (s * s + 3.0 * s + 2.0) * std::exp(-0.2 * s);
    EXPECT_LE(std::abs(m.loop.FrequencyResponse(w) - expected), 1e-14 * std::abs(expected)) << w;
  }
  EXPECT_NEAR(m.loop.DcGain(), 2.5, 1e-14);
}

// B as rows [[b1], [b2]] and C as one row [[c1, c2]] (MATLAB's shapes) are the same model.
TEST(DenseStateSpace, RowShapesAccepted) {
  const Scenario sc = ParseScenario(R"(
[model]
state_space = { a = [[-1.0]], b = [[2.0]], c = [[3.0]] }
)",
                                    "dense.toml");
  const ModelSource m = sc.Build();
  EXPECT_NEAR(m.loop.DcGain(), 6.0, 1e-15);  // 6/(s + 1)
  EXPECT_EQ(m.loop.Delay(), 0.0);
}

void ExpectError(const std::string& text, const std::string& key, const std::string& what) {
  try {
    (void)ParseScenario(text, "bad.toml");
    ADD_FAILURE() << "no error for " << text;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_NE(m.find("bad.toml:3"), std::string::npos) << m;  // file and line
  }
}

TEST(DenseStateSpace, BadEntriesNamed) {
  ExpectError("[model]\n\nstate_space = { a = [[0, 1], [-2]], b = [0, 1], c = [1, 0] }\n",
              "model.state_space.a[1]", "a row of 2 numbers");
  ExpectError("[model]\n\nstate_space = { a = [[0, 1], [-2, -3]], b = [0, 1, 2], c = [1, 0] }\n",
              "model.state_space.b", "expected 2 numbers");
  ExpectError("[model]\n\nstate_space = { a = [[0, 1], [-2, 'x']], b = [0, 1], c = [1, 0] }\n",
              "model.state_space.a[1][1]", "expected a number");
  ExpectError("[model]\n\nstate_space = { a = [[-1]], b = [1], c = [1], delay_s = -1 }\n",
              "model.state_space.delay_s", ">= 0");
  ExpectError("[model]\n\nstate_space = { a = [[-1]], b = [1] }\n", "model.state_space.c",
              "missing");
  ExpectError("[model]\n\nstate_space = { a = [[-1]], b = [1], c = [1], e = 2 }\n",
              "model.state_space.e", "unknown key");
}

}  // namespace
}  // namespace locus
