// Numerical stress (issue 10): coefficients over 16 decades, orders up to 60, poles 1e-9 apart,
// frequencies from 1e-6 to 1e6 rad/s. Each answer is compared with a value known by
// construction or a closed form evaluated here in long double; where double precision cannot
// give the answer, the result must say so.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "root_distance.hpp"

namespace {

using locus::Complex;
using locus::Polynomial;
using locus::TransferFunction;

// The expanded coefficients of p without its factors: what the coefficient root finder sees
// (FromRoots keeps its factors, and Roots() would root those instead).
Polynomial Expanded(const Polynomial& p) {
  return Polynomial::FromAscending(p.Ascending());
}

// Largest relative distance from each expected root to the nearest computed one.
TEST(StressRoots, SixteenDecadesOfRealRoots) {
  // Roots -1e-8 .. -1e8: the coefficients span 1 .. 1e16 and back.
  std::vector<Complex> roots;
  for (int e = -8; e <= 8; e += 2) roots.emplace_back(-std::pow(10.0, e), 0.0);
  const Polynomial p = Expanded(Polynomial::FromRoots(roots));
  const locus::RootsResult r = p.Roots();
  ASSERT_EQ(r.All().size(), roots.size());
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, r.All()), 1e-12);
}

TEST(StressRoots, SixteenDecadesOfComplexPairs) {
  std::vector<Complex> roots;
  for (int e = -8; e <= 8; e += 4) {
    const double w = std::pow(10.0, e);
    roots.emplace_back(-0.3 * w, 0.95 * w);
    roots.emplace_back(-0.3 * w, -0.95 * w);
  }
  const locus::RootsResult r = Expanded(Polynomial::FromRoots(roots)).Roots();
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, r.All()), 1e-11);
}

TEST(StressRoots, OrderSixtyCrowdedSectorIsRightOrFlagged) {
  // 30 conjugate pairs on two circles (radii 1 and 2) at irregular angles: a degree-60
  // polynomial whose roots are well conditioned.
  std::vector<Complex> roots;
  for (int k = 0; k < 30; ++k) {
    const double radius = (k % 2 == 0) ? 1.0 : 2.0;
    const double angle = std::numbers::pi * (0.52 + 0.45 * (k + 0.5) / 30.0);
    roots.push_back(std::polar(radius, angle));
    roots.push_back(std::conj(roots.back()));
  }
  const Polynomial p = Expanded(Polynomial::FromRoots(roots));
  ASSERT_EQ(p.Degree(), 60);
  const locus::RootsResult r = p.Roots();
  EXPECT_TRUE(r.converged) << r.message;
  // Roots crowded into one sector make the monomial coefficients an ill-conditioned
  // representation: each computed root is an exact root of a polynomial within eps of p
  // (backward stable), but can be far from the root of p. The answer is right to 1e-8, or
  // the result says it is not and its estimate covers the actual error.
  const double err = locus::testing::WorstRelativeDistance(roots, r.All());
  if (r.accurate) {
    EXPECT_LT(err, 1e-8);
  } else {
    EXPECT_NE(r.message.find("ill-conditioned"), std::string::npos) << r.message;
    EXPECT_GT(r.worst_forward_error_estimate, 0.1 * err) << r.message;
  }
}

TEST(StressRoots, OrderSixtyExactCoefficients) {
  // s^60 + 0.5 (exactly representable): roots 0.5^(1/60) e^(j pi (2k+1)/60), closed form.
  // (Roots built with FromRoots are not a ground truth at this degree: rounding the products
  // of 60 factors perturbs the small middle coefficients by far more than eps.)
  std::vector<double> a(61, 0.0);
  a[0] = 0.5;
  a[60] = 1.0;
  const Polynomial p = Polynomial::FromAscending(a);
  std::vector<Complex> roots;
  for (int k = 0; k < 60; ++k) {
    roots.push_back(std::polar(std::pow(0.5, 1.0 / 60.0), std::numbers::pi * (2 * k + 1) / 60.0));
  }
  const locus::RootsResult r = p.Roots();
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.accurate) << r.message;
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, r.All()), 1e-13);
}

TEST(StressRoots, WilkinsonIsFlaggedIllConditioned) {
  // (s+1)(s+2)...(s+20): the classic; roots 14..17 are known only to about 1e-3 relative in
  // double precision coefficients.
  std::vector<Complex> roots;
  for (int k = 1; k <= 20; ++k) roots.emplace_back(-k, 0.0);
  // The expanded coefficients only: FromRoots keeps its factors, which Roots() would use.
  const Polynomial expanded = Expanded(Polynomial::FromRoots(roots));
  ASSERT_EQ(expanded.FactorCount(), 0);
  const locus::RootsResult r = expanded.Roots();
  EXPECT_FALSE(r.accurate) << r.message;
  EXPECT_GT(r.worst_forward_error_estimate, 1e-6);
  EXPECT_GT(r.worst_forward_error_estimate,
            0.1 * locus::testing::WorstRelativeDistance(roots, r.All()));
}

TEST(StressRoots, PolesOneBillionthApart) {
  // -1 and -1 - 1e-9 (with -3): double precision separates them only to about sqrt(eps); the
  // result either reports a double root at -1 or two roots within 1e-7 of the true ones.
  const std::vector<Complex> roots = {{-1.0, 0.0}, {-1.0 - 1e-9, 0.0}, {-3.0, 0.0}};
  const locus::RootsResult r =
      Polynomial::FromAscending(Polynomial::FromRoots(roots).Ascending()).Roots();
  const std::vector<Complex> all = r.All();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, all), 1e-7);
  bool double_root = false;
  for (const locus::Root& root : r.roots) {
    if (root.multiplicity == 2 || root.clustered) double_root = true;
  }
  EXPECT_TRUE(double_root) << "the pair 1e-9 apart must be reported as a cluster or double root";
}

TEST(StressRoots, FactoredProductsKeepTheirRoots) {
  // The same two polynomials as above, formed as products: Roots() roots each factor, so the
  // Wilkinson roots are exact integers and the pair 1e-9 apart stays two simple roots.
  std::vector<Complex> wilkinson;
  for (int k = 1; k <= 20; ++k) wilkinson.emplace_back(-k, 0.0);
  const Polynomial w = Polynomial::FromRoots(wilkinson);
  EXPECT_EQ(w.FactorCount(), 20);
  const locus::RootsResult rw = w.Roots();
  EXPECT_TRUE(rw.accurate) << rw.message;
  EXPECT_EQ(locus::testing::WorstRelativeDistance(wilkinson, rw.All()), 0.0);
  const std::vector<Complex> pair = {{-1.0, 0.0}, {-1.0 - 1e-9, 0.0}, {-3.0, 0.0}};
  const locus::RootsResult rp = Polynomial::FromRoots(pair).Roots();
  ASSERT_EQ(rp.roots.size(), 3u);
  EXPECT_LT(locus::testing::WorstRelativeDistance(pair, rp.All()), 1e-15);
  // (s+1)^2 written out, times (s+1), times its own square: one root -1 of multiplicity 5.
  const Polynomial lin = Polynomial::FromAscending({1.0, 1.0});
  const Polynomial p = Polynomial::FromAscending({1.0, 2.0, 1.0}) * lin * lin.Pow(2);
  const locus::RootsResult rm = p.Roots();
  ASSERT_EQ(rm.roots.size(), 1u) << rm.message;
  EXPECT_EQ(rm.roots[0].multiplicity, 5);
  EXPECT_EQ(rm.roots[0].value, Complex(-1.0, 0.0));
  // Scaling keeps the factors; a sum has none.
  EXPECT_EQ((-2.5 * p).FactorCount(), p.FactorCount());
  EXPECT_EQ((p + lin).FactorCount(), 0);
}

TEST(StressFrequency, BodeFromOneMicroToOneMegaRadPerSecond) {
  // L = 1/((s/1e-6 + 1)(s/1e6 + 1)), closed form in long double.
  const TransferFunction g(Polynomial::Constant(1.0), Polynomial::FromAscending({1.0, 1e6}) *
                                                          Polynomial::FromAscending({1.0, 1e-6}));
  locus::BodeOptions o;
  o.omega_min_rad_s = 1e-7;
  o.omega_max_rad_s = 1e7;
  const locus::BodeData b = locus::Bode(g, o);
  ASSERT_GT(b.omega_rad_s.size(), 100u);
  for (std::size_t i = 0; i < b.omega_rad_s.size(); ++i) {
    const long double w = b.omega_rad_s[i];
    const long double m = 1.0L / (std::hypot(1.0L, w * 1e6L) * std::hypot(1.0L, w * 1e-6L));
    const long double ph =
        -(std::atan(w * 1e6L) + std::atan(w * 1e-6L)) * 180.0L / std::numbers::pi_v<long double>;
    EXPECT_NEAR(b.magnitude_db[i], static_cast<double>(20.0L * std::log10(m)), 1e-10) << w;
    EXPECT_NEAR(b.phase_deg[i], static_cast<double>(ph), 1e-10) << w;
  }
}

TEST(StressFrequency, CrossoversNearOneMicroAndOneMegaRadPerSecond) {
  // L = K/(s (s/p + 1)): |L| = 1 where w^2 (1 + w^2/p^2) = K^2, so
  // w^2 = p^2 (sqrt(1 + 4 K^2/p^2) - 1)/2, and PM = 90 deg - atan(w/p).
  for (const auto& [k, p] : std::vector<std::pair<double, double>>{{1e5, 1e6}, {3e-7, 1e-6}}) {
    const TransferFunction g(Polynomial::Constant(k * p), Polynomial::FromAscending({0.0, p, 1.0}));
    const locus::MarginReport r = locus::Margins(g);
    ASSERT_EQ(r.gain_crossovers.size(), 1u) << k;
    const long double kl = k, pl = p;
    const long double w2 = pl * pl * (std::sqrt(1.0L + 4.0L * kl * kl / (pl * pl)) - 1.0L) / 2.0L;
    const long double w = std::sqrt(w2);
    const long double pm = 90.0L - std::atan(w / pl) * 180.0L / std::numbers::pi_v<long double>;
    EXPECT_NEAR(r.gain_crossovers[0].omega_rad_s, static_cast<double>(w),
                1e-12 * static_cast<double>(w));
    EXPECT_NEAR(r.phase_margin_deg, static_cast<double>(pm), 1e-9);
    EXPECT_EQ(r.closed_loop_stable, std::optional<bool>(true));
  }
}

TEST(StressFrequency, DelayPhaseBeyondDoublePrecisionIsFlagged) {
  // K e^(-sT)/s with K T = 6.7e31: the gain crossover is at K, where the delay phase K T rad
  // is known only to ~1e16 rad. The report must keep its gain crossover, decline the Nyquist
  // count, and say why (found by analysis_fuzz, tests/fuzz/regressions/analysis).
  const TransferFunction g(Polynomial::Constant(2.2e31), Polynomial::S(), 3.0);
  const locus::MarginReport r = locus::Margins(g);
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  EXPECT_NEAR(r.gain_crossovers[0].omega_rad_s, 2.2e31, 1e-12 * 2.2e31);
  EXPECT_FALSE(r.nyquist.stable.has_value());
  bool flagged = false;
  for (const std::string& n : r.notes) {
    if (n.find("cannot be trusted") != std::string::npos) flagged = true;
  }
  EXPECT_TRUE(flagged);
}

}  // namespace

namespace {

TEST(StressFrequency, CrossoversOnBothSidesOfAnUndampedPole) {
  // 1/(s^2 + a), a = 2e11 + 1: |L| = 1 at w^2 = a - 1 (L = +1, PM 180 deg) and w^2 = a + 1
  // (L = -1, PM 0 deg), 2.5e-12 relative on either side of the pole (found by analysis_fuzz).
  const double a = 2e11 + 1.0;
  const TransferFunction g(Polynomial::Constant(1.0), Polynomial::FromAscending({a, 0.0, 1.0}));
  const locus::MarginReport r = locus::Margins(g);
  ASSERT_EQ(r.gain_crossovers.size(), 2u);
  const long double al = a;
  EXPECT_NEAR(r.gain_crossovers[0].omega_rad_s, static_cast<double>(std::sqrt(al - 1.0L)),
              1e-13 * std::sqrt(a));
  EXPECT_NEAR(r.gain_crossovers[1].omega_rad_s, static_cast<double>(std::sqrt(al + 1.0L)),
              1e-13 * std::sqrt(a));
  EXPECT_NEAR(r.gain_crossovers[1].phase_margin_deg, 0.0, 1e-6);
  EXPECT_NEAR(r.phase_margin_deg, 0.0, 1e-6);
}

TEST(StressFrequency, InaccurateClosedLoopPolesDecideNothing) {
  // ((s+1)/(s+2))^150: |L(jw)| < 1 at every frequency and L is stable, so the closed loop is
  // stable (small-gain theorem). Expanded, the coefficients reach 1e45 and the 150 roots of
  // D + N are garbage (the root finder does not converge; before this check the report said
  // "42 poles in the right half-plane", unstable). The verdict must not be "unstable".
  Polynomial n = Polynomial::Constant(1.0), d = Polynomial::Constant(1.0);
  for (int k = 0; k < 150; ++k) {
    n *= Polynomial::FromAscending({1.0, 1.0});
    d *= Polynomial::FromAscending({2.0, 1.0});
  }
  const locus::MarginReport r = locus::Margins(TransferFunction(n, d));
  EXPECT_TRUE(r.gain_crossovers.empty());
  EXPECT_FALSE(r.closed_loop_poles.stable.has_value()) << r.closed_loop_poles.reason;
  EXPECT_NE(r.closed_loop_poles.reason.find("not known accurately"), std::string::npos)
      << r.closed_loop_poles.reason;
  EXPECT_NE(r.closed_loop_stable, std::optional<bool>(false));
}

}  // namespace
