// The accuracy statement of the margins (issue 24): every crossover carries a bound on its
// relative error (GainCrossover::rel_error_bound, from the rounding of the coefficients and of
// their evaluation, crossover_accuracy.hpp), the bound holds against values of the exact model,
// and crossover_accuracy_met is false exactly when some bound exceeds the stated
// tol::kCrossoverRelTol. Also: the delay's truncated list of phase crossovers, and the order
// limit of the frequency analyses.
//
// Reference values were computed with mpmath at 50 digits (python3, mpmath 1.3.0):
//   python3 -c "import mpmath as mp; mp.mp.dps=50; print(mp.sqrt(mp.power(10,mp.mpf(2)/12)-1))"
//     -> 0.683958527706226893360860672412   (10/(s+1)^12: |L(jw)| = 1)
//   python3 -c "import mpmath as mp; mp.mp.dps=50; print(mp.sqrt(mp.power(10,mp.mpf(6)/20)-1))"
//     -> 0.99762834511098350274928187754    (1e6/(s+1)^40)
//   python3 -c "import mpmath as mp; mp.mp.dps=50; c=[1,8,28,56,70,56,28,8,1];
//     print(mp.findroot(lambda w: abs(100/mp.polyval(c, mp.mpc(0,w)))-1, 1.47))"
//     -> 1.47046851723128684330254176416    (100/(s+1)^8, the expanded coefficients)
// and in closed form: 2^30/(s+1)^60 crosses |L| = 1 at w = 1; (s+1)^-n crosses
// arg L = -180 (2k+1) deg at w = tan(pi (2k+1) / n).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"

namespace {

using locus::Polynomial;
using locus::TransferFunction;

// k / (s + 1)^n with the expanded coefficients (no factors kept), highest power first built
// from the binomials in ascending order.
TransferFunction PowerLoop(double k, int n) {
  Polynomial d = Polynomial::Constant(1.0);
  for (int i = 0; i < n; ++i) d *= Polynomial::FromAscending({1.0, 1.0});
  return TransferFunction(Polynomial::Constant(k), Polynomial::FromAscending(d.Ascending()));
}

double Rel(double got, long double want) {
  return static_cast<double>(std::abs(static_cast<long double>(got) - want) / want);
}

// Every phase crossover of k/(s+1)^n against tan(pi (2k+1)/n): the bound holds.
void ExpectPhaseBoundsHold(const locus::MarginReport& r, int n) {
  for (const locus::PhaseCrossover& p : r.phase_crossovers) {
    const long double turns = -p.phase_deg / 180.0L;  // 2k + 1
    const long double exact = std::tan(std::numbers::pi_v<long double> * turns / n);
    EXPECT_LE(Rel(p.omega_rad_s, exact), p.rel_error_bound) << "phase crossover " << p.omega_rad_s;
  }
}

TEST(CrossoverAccuracy, WellConditionedLoopsMeetTheStatedAccuracy) {
  struct Case {
    TransferFunction loop;
    long double exact;
  };
  const Case cases[] = {
      {PowerLoop(10.0, 12), 0.683958527706226893360860672412L},
      {TransferFunction(Polynomial::Constant(100.0),
                        Polynomial::FromAscending({1, 8, 28, 56, 70, 56, 28, 8, 1})),
       1.47046851723128684330254176416L},
  };
  for (const Case& c : cases) {
    const locus::MarginReport r = locus::Margins(c.loop);
    ASSERT_EQ(r.gain_crossovers.size(), 1u);
    const locus::GainCrossover& g = r.gain_crossovers[0];
    EXPECT_LE(Rel(g.omega_rad_s, c.exact), locus::tol::kCrossoverRelTol);
    EXPECT_LE(Rel(g.omega_rad_s, c.exact), g.rel_error_bound);
    EXPECT_LE(g.rel_error_bound, 2.0 * locus::tol::kCrossoverRelTol);
    EXPECT_TRUE(r.crossover_accuracy_met);
  }
}

TEST(CrossoverAccuracy, RepeatedPoleOfHighOrderIsFlaggedAndBounded) {
  // 2^30/(s+1)^60: w_c = 1 exactly; the expanded coefficients (up to C(60,30) = 1.2e17) lose
  // about 9 digits at w = 1 (measured error 1.1e-9, far above 1e-12).
  const locus::MarginReport r = locus::Margins(PowerLoop(1073741824.0, 60));
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  const locus::GainCrossover& g = r.gain_crossovers[0];
  const double err = Rel(g.omega_rad_s, 1.0L);
  EXPECT_GT(err, 1e-11);               // the real error misses the stated accuracy ...
  EXPECT_LE(err, g.rel_error_bound);   // ... and the bound holds ...
  EXPECT_LT(g.rel_error_bound, 1e-5);  // ... without being vacuous
  EXPECT_FALSE(r.crossover_accuracy_met);
  EXPECT_GE(r.crossover_rel_error_bound, g.rel_error_bound);
  ExpectPhaseBoundsHold(r, 60);
  bool noted = false;
  for (const std::string& n : r.notes) noted = noted || n.rfind("ACCURACY:", 0) == 0;
  EXPECT_TRUE(noted);

  // 1e6/(s+1)^40: measured error 5.5e-13 when this test was written; flagged all the same,
  // since the bound (7e-10) cannot promise 1e-12.
  const locus::MarginReport r40 = locus::Margins(PowerLoop(1e6, 40));
  ASSERT_EQ(r40.gain_crossovers.size(), 1u);
  const locus::GainCrossover& g40 = r40.gain_crossovers[0];
  EXPECT_LE(Rel(g40.omega_rad_s, 0.99762834511098350274928187754L), g40.rel_error_bound);
  EXPECT_FALSE(r40.crossover_accuracy_met);
  ExpectPhaseBoundsHold(r40, 40);
}

TEST(CrossoverAccuracy, DelayOfOneMillionSecondsTruncatesThePhaseCrossoversExplicitly) {
  // exp(-1e6 s)/(s+1): a phase crossover every 2 pi / 1e6 rad/s; the range 1e-6 .. 2 rad/s
  // holds about (2e6 - 1) / (2 pi) = 318310 of them.
  locus::MarginOptions o;
  o.omega_min_rad_s = 1e-6;
  o.omega_max_rad_s = 2.0;
  o.closed_loop_poles = false;
  const locus::MarginReport r = locus::Margins(
      TransferFunction(Polynomial::Constant(1.0), Polynomial::FromAscending({1.0, 1.0}), 1e6), o);
  ASSERT_TRUE(std::isfinite(r.phase_crossovers_listed_to_rad_s));
  const double listed_to = 1e-6 + locus::tol::kSearchMaxDelayHalfTurns * std::numbers::pi / 1e6;
  EXPECT_NEAR(r.phase_crossovers_listed_to_rad_s, listed_to, 1e-15);
  const double in_range =
      (2.0 * 1e6 + std::atan(2.0) - (1.0 + std::atan(1e-6))) / (2 * std::numbers::pi);
  EXPECT_NEAR(r.phase_crossovers_in_range, in_range, 1.0);
  EXPECT_EQ(r.phase_crossovers.size(), 10000u);
  for (const locus::PhaseCrossover& p : r.phase_crossovers)
    EXPECT_LE(p.omega_rad_s, r.phase_crossovers_listed_to_rad_s);
  bool noted = false;
  for (const std::string& n : r.notes) noted = noted || n.rfind("TRUNCATED:", 0) == 0;
  EXPECT_TRUE(noted);
}

TEST(CrossoverAccuracy, FrequencyAnalysesRefuseOrdersAboveTheLimit) {
  const int limit = locus::tol::kFrequencyMaxOrder;
  const Polynomial high = Polynomial::FromAscending([&] {
    std::vector<double> a(static_cast<std::size_t>(limit) + 2, 0.0);
    a.front() = 1.0;
    a.back() = 1.0;
    return a;
  }());  // s^(limit+1) + 1
  try {
    locus::FrequencyEvaluator ev(TransferFunction(Polynomial::Constant(1.0), high));
    ADD_FAILURE() << "order " << limit + 1 << " was accepted";
  } catch (const locus::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("L has order " + std::to_string(limit + 1)), std::string::npos) << what;
    EXPECT_NE(what.find("up to order " + std::to_string(limit)), std::string::npos) << what;
  }
  EXPECT_NO_THROW(locus::FrequencyEvaluator(
      TransferFunction(Polynomial::Constant(1.0), PowerLoop(1.0, limit).Den())));
}

}  // namespace
