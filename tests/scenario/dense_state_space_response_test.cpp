// Inline dense state spaces that are not converted to a transfer function (above
// tol::kStateSpaceToTransferMaxStates states, or an ill-conditioned conversion): answered through
// the response function C (jwI - A)^-1 B + D, as a sparse model is.
//
// The chain of n first-order lags x_1' = a_1 (u - x_1), x_i' = a_i (x_(i-1) - x_i), y = K x_n has
// the closed form G(s) = K prod_i a_i / (s + a_i).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "locus/frequency/margins.hpp"
#include "locus/scenario/scenario.hpp"
#include "locus/scenario/sparse_model.hpp"

namespace locus {
namespace {

std::string ChainToml(int n, double k, bool distinct) {
  auto a = [&](int i) { return distinct ? 0.5 + 0.05 * (i + 1) : 1.0; };
  std::string rows, b, c;
  for (int i = 0; i < n; ++i) {
    std::string row;
    for (int j = 0; j < n; ++j) {
      double v = 0.0;
      if (j == i) v = -a(i);
      if (j == i - 1) v = a(i);
      row += (j ? ", " : "") + std::to_string(v);
    }
    rows += (i ? ",\n  [" : "[") + row + "]";
    b += (i ? ", " : "") + std::to_string(i == 0 ? a(0) : 0.0);
    c += (i ? ", " : "") + std::to_string(i == n - 1 ? k : 0.0);
  }
  return "[model]\nstate_space = { a = [" + rows + "], b = [" + b + "], c = [" + c + "] }\n";
}

Complex ChainResponse(int n, double k, double w) {
  Complex g = k;
  for (int i = 0; i < n; ++i) {
    const double a = 0.5 + 0.05 * (i + 1);
    g *= a / Complex(a, w);
  }
  return g;
}

TEST(DenseStateSpaceResponse, SixtyStatesAnsweredThroughTheResponse) {
  const Scenario sc = ParseScenario(ChainToml(60, 1.5, true), "chain60.toml");
  EXPECT_EQ(sc.model_kind, "state_space");
  ASSERT_TRUE(sc.sparse.dense != nullptr);
  EXPECT_NE(sc.sparse.dense_reason.find("60 states"), std::string::npos) << sc.sparse.dense_reason;
  const ModelSource m = sc.Build();
  ASSERT_TRUE(m.sparse != nullptr);
  ASSERT_FALSE(m.assumptions.empty());
  EXPECT_NE(m.assumptions[0].find("response function"), std::string::npos) << m.assumptions[0];
  for (double w : {0.01, 0.3, 1.0, 5.0}) {
    const Complex got = m.sparse->Evaluate({w})[0];
    const Complex want = ChainResponse(60, 1.5, w);
    EXPECT_LE(std::abs(got - want), 1e-12 * std::abs(want) + 1e-300) << w;
  }
  // Margins against the closed form: |G| = 1 and arg G = -180 deg solved by bisection.
  const MarginReport r = Margins(m);
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  double lo = 1e-3, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (std::abs(ChainResponse(60, 1.5, mid)) > 1.0 ? lo : hi) = mid;
  }
  const double wc = std::sqrt(lo * hi);
  EXPECT_NEAR(r.gain_crossovers[0].omega_rad_s / wc, 1.0, 1e-10);
  double phase = 0.0;  // unwrapped: sum of the lags' phases
  for (int i = 0; i < 60; ++i) phase -= std::atan(wc / (0.5 + 0.05 * (i + 1)));
  EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, 180.0 + phase * 180.0 / std::numbers::pi,
              1e-8);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_FALSE(r.phase_crossovers.empty());
}

TEST(DenseStateSpaceResponse, SmallWellConditionedChainStillConverted) {
  const Scenario sc = ParseScenario(ChainToml(8, 1.5, true), "chain8.toml");
  EXPECT_EQ(sc.model_kind, "zpk");
  const ModelSource m = sc.Build();
  EXPECT_LE(std::abs(m.loop.FrequencyResponse(0.7) - ChainResponse(8, 1.5, 0.7)),
            1e-12 * std::abs(ChainResponse(8, 1.5, 0.7)));
}

TEST(DenseStateSpaceResponse, IllConditionedConversionDetected) {
  // 40 lags (the limit of the conversion) with poles -0.55 .. -2.5 and y = x_40: the
  // characteristic-polynomial route computes the constant numerator as chi_(A - BC) - chi_A,
  // two degree-40 polynomials, and what is left of their cancelling coefficients puts spurious
  // zeros into the response (off by 38 % near 2 rad/s); the check sees it and the model goes
  // the response path.
  const Scenario sc = ParseScenario(ChainToml(40, 1.0, true), "chain40.toml");
  EXPECT_EQ(sc.model_kind, "state_space");
  EXPECT_NE(sc.sparse.dense_reason.find("ill-conditioned"), std::string::npos)
      << sc.sparse.dense_reason;
  const ModelSource m = sc.Build();
  for (double w : {0.1, 2.0}) {
    const Complex want = ChainResponse(40, 1.0, w);
    EXPECT_LE(std::abs(m.sparse->Evaluate({w})[0] - want), 1e-12 * std::abs(want)) << w;
  }
}

TEST(DenseStateSpaceResponse, EitherConvertedAccuratelyOrAnsweredByTheResponse) {
  // Whichever path a model takes, its response is the closed form: converted ones to the
  // check's 1e-8 (measured here at other frequencies than the check's), the others exactly.
  for (int n : {20, 30, 40}) {
    for (double k : {1.0, 1.5, 3.0}) {
      const Scenario sc = ParseScenario(ChainToml(n, k, true), "chain.toml");
      const ModelSource m = sc.Build();
      for (double w : {0.037, 0.8, 3.3}) {
        const Complex want = ChainResponse(n, k, w);
        const Complex got = m.sparse ? m.sparse->Evaluate({w})[0] : m.loop.FrequencyResponse(w);
        EXPECT_LE(std::abs(got - want), (m.sparse ? 1e-12 : 1e-7) * std::abs(want))
            << n << " " << k << " " << w << " " << sc.model_kind;
      }
    }
  }
}

}  // namespace
}  // namespace locus
