// The response-based Margins with values that carry a stated error
// (ResponseFunction::EvaluateWithError): the Nyquist count is decided only when no branch of its
// winding depends on the errors, and says which value stops it otherwise.
//
// Loop: L(s) = 3/(s (s + 1)(s + 2)), stable in closed loop (the Routh bound is K < 6), phase
// crossover at w = sqrt(2) with gain margin 6/3 = 2 (closed forms).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/response_function.hpp"

namespace locus {
namespace {

constexpr double kK = 3.0;

TransferFunction Loop() {
  return TransferFunction(Polynomial::Constant(kK),
                          Polynomial::FromAscending({0.0, 2.0, 3.0, 1.0}));
}

// The loop's exact response, with the relative error `error(w)` stated for each value (the
// values themselves are exact: only the statement is tested).
class StatedErrorLoop : public ResponseFunction {
 public:
  explicit StatedErrorLoop(std::function<double(double)> error, double range_lo = 0.0)
      : loop_(Loop()), error_(std::move(error)), range_lo_(range_lo) {}
  std::vector<Complex> Evaluate(const std::vector<double>& w) const override {
    std::vector<Complex> out;
    for (double x : w) out.push_back(loop_.FrequencyResponse(x));
    return out;
  }
  std::vector<Complex> EvaluateWithError(const std::vector<double>& w,
                                         std::vector<double>* relative_error) const override {
    relative_error->clear();
    for (double x : w) {
      relative_error->push_back(error_(x));
      if (error_(x) > 1e-10) stated_large_ = true;
    }
    return Evaluate(w);
  }
  // The loop's default range, or one from range_lo (to 100 rad/s) when given.
  FrequencyRange DefaultRange() const override {
    FrequencyRange r = DefaultFrequencyRange(loop_);
    if (range_lo_ > 0.0) {
      r.lo_rad_s = range_lo_;
      r.hi_rad_s = 100.0;
      r.rule = "given by the test";
    }
    return r;
  }
  // |L(jw)| = K/(w sqrt(w^2 + 1) sqrt(w^2 + 4)) <= K/w^3, non-increasing.
  double MagnitudeBoundAbove(double w) const override { return kK / (w * w * w); }
  double HighFrequencyGain() const override { return 0.0; }
  double Delay() const override { return 0.0; }
  PoleFacts OpenLoopPoles() const override {
    PoleFacts f;
    f.rhp_poles = 0;
    f.nonzero_axis_poles = false;
    f.source = "poles 0, -1, -2";
    return f;
  }
  std::string Description() const override { return "3/(s (s+1)(s+2)) with stated errors"; }
  std::string AccuracyNote() const override {
    return stated_large_ ? "some values are stated above 1e-10" : std::string();
  }

 private:
  TransferFunction loop_;
  std::function<double(double)> error_;
  double range_lo_ = 0.0;
  mutable bool stated_large_ = false;
};

bool HasNote(const MarginReport& r, const std::string& text) {
  for (const std::string& n : r.notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ResponseMarginsError, SmallErrorsDecideAsTheClosedForm) {
  const MarginReport r = Margins(StatedErrorLoop([](double) { return 1e-12; }), {});
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  EXPECT_TRUE(*r.closed_loop_stable);
  EXPECT_EQ(r.nyquist.clockwise_encirclements, 0);
  ASSERT_FALSE(r.phase_crossovers.empty());
  EXPECT_NEAR(r.phase_crossovers.front().omega_rad_s, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.phase_crossovers.front().gain_margin, 2.0, 1e-9);
  EXPECT_FALSE(HasNote(r, "does not depend on those errors"));
}

// Near the gain crossover |1 + L| is about 0.3: a value that may be 90 % off may lie on the
// other side of -1, so the winding there is not known.
TEST(ResponseMarginsError, LargeErrorNearMinusOneLeavesTheCountUndecided) {
  const MarginReport r =
      Margins(StatedErrorLoop([](double w) { return w > 0.5 && w < 3.0 ? 0.9 : 1e-12; }), {});
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  EXPECT_NE(r.nyquist.reason.find("is not accurate enough to fix the winding of 1 + L"),
            std::string::npos)
      << r.nyquist.reason;
  // The crossovers are still listed (from the values as given).
  ASSERT_FALSE(r.phase_crossovers.empty());
  EXPECT_NEAR(r.phase_crossovers.front().gain_margin, 2.0, 1e-9);
}

// Far above the crossovers |L| <= 3e-6: even a value off by 5x its size cannot turn 1 + L by
// more than 1e-3 deg, and the count stands; the note says how far they turn it.
TEST(ResponseMarginsError, LargeErrorInTheTailKeepsTheCount) {
  const MarginReport r =
      Margins(StatedErrorLoop([](double w) { return w > 100.0 ? 5.0 : 1e-12; }), {});
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  EXPECT_TRUE(*r.closed_loop_stable);
  EXPECT_TRUE(HasNote(r,
                      "the Nyquist count does not depend on those errors: the largest on "
                      "its grid, 5 at"));
  // The worst turn: 5 |L| / |1 + L| at the lowest w above 100, asin of it, below 5 * 3/100^3.
  bool bounded = false;
  for (const std::string& n : r.notes) {
    const std::size_t at = n.find("by at most ");
    if (at == std::string::npos) continue;
    const double deg = std::stod(n.substr(at + 11));
    EXPECT_GT(deg, 0.0);
    EXPECT_LE(deg, std::asin(5.0 * kK / 1e6) * 180.0 / std::numbers::pi * 1.001);
    bounded = true;
  }
  EXPECT_TRUE(bounded);
}

// A value with no estimate (+inf: a refinement that could not start, as where a chain's response
// underflows) counts by the model's bound instead: above 100 rad/s |L| <= 3/w^3 < 3e-6, so the
// true 1 + L is within asin(3e-6) of the real axis, and the count stands.
TEST(ResponseMarginsError, UnknownErrorUnderTheMagnitudeBoundKeepsTheCount) {
  const double inf = std::numeric_limits<double>::infinity();
  const MarginReport r =
      Margins(StatedErrorLoop([inf](double w) { return w > 100.0 ? inf : 1e-12; }), {});
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  EXPECT_TRUE(*r.closed_loop_stable);
  EXPECT_TRUE(HasNote(r, "the largest on its grid, inf at"));
}

// At the bottom of the range the values may be 50 % off: they are left out, the search starts
// above them, and the count, decided there, is the closed form's.
TEST(ResponseMarginsError, LargeErrorAtTheBottomRaisesTheSearchStart) {
  const double bottom = DefaultFrequencyRange(Loop()).lo_rad_s;
  const MarginReport r =
      Margins(StatedErrorLoop([bottom](double w) { return w < 1.5 * bottom ? 0.5 : 1e-12; }), {});
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  EXPECT_TRUE(*r.closed_loop_stable);
  EXPECT_GE(r.search_lo_rad_s, 1.5 * bottom);
  EXPECT_LT(r.search_lo_rad_s, 1.7 * bottom);
  EXPECT_TRUE(HasNote(r, "have stated relative errors above 0.001 (up to 0.5)"));
  EXPECT_NEAR(r.gain_margin, 2.0, 1e-9);
}

// A range that starts at 0.155 rad/s, where the slope of ln|L| is -1.03 (-1 - w^2/(1 + w^2) -
// w^2/(4 + w^2)): within kResponseOriginSlope = 0.05 of -1 with exact values, decided; with
// values stated 9e-4 off (trusted, below 1e-3) the slope between the two lowest points is only
// known to 2 x 9e-4 / ln(10^(1/40)) = 0.031, and the count is undecided.
TEST(ResponseMarginsError, SlopeErrorLeavesTheOriginUnknown) {
  const double lo = 0.155;
  const MarginReport exact = Margins(StatedErrorLoop([](double) { return 0.0; }, lo), {});
  ASSERT_TRUE(exact.closed_loop_stable.has_value()) << exact.nyquist.reason;
  EXPECT_TRUE(*exact.closed_loop_stable);
  const MarginReport r = Margins(StatedErrorLoop([](double) { return 9e-4; }, lo), {});
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  EXPECT_NE(r.nyquist.reason.find("is not accurate enough to fix the low-frequency slope"),
            std::string::npos)
      << r.nyquist.reason;
}

// A response that states no errors (the default EvaluateWithError: NaN) is taken as exact.
TEST(ResponseMarginsError, UnstatedErrorsAreNaN) {
  class Plain : public StatedErrorLoop {
   public:
    Plain() : StatedErrorLoop([](double) { return 0.0; }) {}
    std::vector<Complex> EvaluateWithError(const std::vector<double>& w,
                                           std::vector<double>* e) const override {
      return ResponseFunction::EvaluateWithError(w, e);
    }
  };
  std::vector<double> e;
  const Plain plain;
  const std::vector<Complex> v = plain.EvaluateWithError({0.5, 2.0}, &e);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_TRUE(std::isnan(e[0]) && std::isnan(e[1]));
  EXPECT_EQ(v[1], Loop().FrequencyResponse(2.0));
  const MarginReport r = Margins(plain, {});
  ASSERT_TRUE(r.closed_loop_stable.has_value()) << r.nyquist.reason;
  EXPECT_TRUE(*r.closed_loop_stable);
}

}  // namespace
}  // namespace locus
