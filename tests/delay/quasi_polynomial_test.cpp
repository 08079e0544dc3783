// Newton on the quasi-polynomial F(s, K) = D(s) + K N(s) e^(-sT) against independent values:
// for D = s + a, N = 1 the roots are s = W_k(-K T e^(aT))/T - a (Lambert W, branch k), and at a
// fixed Im s = omega the root and gain are sigma = -a - omega cot(omega T),
// K = e^(sigma T) omega / sin(omega T) (Im of K = -(s + a) e^(sT) set to 0); F and its
// derivatives at a point are checked against mpmath. Reference values: python3-mpmath 1.3 at
// mp.dps = 30 (the commands are quoted by each test). Plus the cases where Newton must say that
// it did not converge.
#include "locus/delay/quasi_polynomial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "locus/core/error.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// D = s + a, N = 1.
QuasiPolynomial FirstOrder(double a, double delay_s) {
  return QuasiPolynomial(Polynomial::FromAscending({a, 1.0}), Polynomial::Constant(1.0), delay_s);
}

void ExpectNear(Complex got, Complex want, double rel) {
  EXPECT_LE(std::abs(got - want), rel * std::abs(want)) << "got " << got << ", want " << want;
}

TEST(QuasiPolynomialTest, EvaluateMatchesMpmath) {
  // from mpmath import mp, mpc, mpf, exp, diff; mp.dps = 30
  // T = mpf('0.3'); K = mpf('1.7'); s0 = mpc('0.4', '1.1')
  // F = lambda s: s**2 + 2*s + 5 + K*(s + 3)*exp(-s*T)
  // F(s0); diff(F, s0); (s0 + 3)*exp(-s0*T)
  const QuasiPolynomial q(Polynomial::FromAscending({5.0, 2.0, 1.0}),
                          Polynomial::FromAscending({3.0, 1.0}), 0.3);
  const QuasiPolynomialValue v = q.Evaluate(Complex(0.4, 1.1), 1.7);
  constexpr double kRel = 16 * kEps;
  ExpectNear(v.f, Complex(10.1372303059507616556932514818, 2.98787599843072111436116510014), kRel);
  ExpectNear(v.f_s, Complex(2.6102401986224757206102968067, 1.73905654723026792313608153578), kRel);
  ExpectNear(v.f_k, Complex(3.16895900350044803276073616574, -0.0541905891583993444934322940351),
             kRel);
  // |F| / (|D| + |K N e^(-sT)|), D and K N e^(-sT) from the values above.
  const Complex d = Complex(0.4, 1.1) * Complex(0.4, 1.1) + 2.0 * Complex(0.4, 1.1) + 5.0;
  EXPECT_NEAR(q.Residual(Complex(0.4, 1.1), 1.7),
              std::abs(v.f) / (std::abs(d) + 1.7 * std::abs(v.f_k)), 1e-14);
}

TEST(QuasiPolynomialTest, NewtonInSFindsLambertWRoots) {
  // s + 1 + 2 e^(-s/2) = 0:
  // [lambertw(-2*mpf('0.5')*exp(mpf('0.5')), k)/mpf('0.5') - 1 for k in (0, 1)]
  const QuasiPolynomial q = FirstOrder(1.0, 0.5);
  const Complex w0(-0.931018662228839307602102119646, 3.18490357504758917268653256656);
  const Complex w1(-4.11079336440790724543933180285, 15.3069697684343074192562040051);
  for (const Complex want : {w0, w1}) {
    const QuasiPolynomialRootResult r = QuasiPolynomialRoot(q, 2.0, want * Complex(1.05, 0.03));
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.step_converged);
    EXPECT_GE(r.iterations, 2);
    EXPECT_LE(r.iterations, 10);
    EXPECT_LE(r.residual, tol::kQuasiPolynomialResidual);
    EXPECT_EQ(r.gain, 2.0);
    ExpectNear(r.s, want, 1e-14);
  }
}

TEST(QuasiPolynomialTest, NewtonInSFindsRealLambertWRoots) {
  // s + 1 + 0.2 e^(-s/2) = 0 has two real roots (-K T e^(aT) > -1/e):
  // [lambertw(-mpf('0.2')*mpf('0.5')*exp(mpf('0.5')), k)/mpf('0.5') - 1 for k in (0, -1)]
  const QuasiPolynomial q = FirstOrder(1.0, 0.5);
  for (const double want : {-1.4034448460769823574858765193, -6.69970448097531105113847393357}) {
    const QuasiPolynomialRootResult r = QuasiPolynomialRoot(q, 0.2, Complex(0.9 * want, 0.0));
    ASSERT_TRUE(r.converged);
    EXPECT_EQ(r.s.imag(), 0.0);  // a real start stays real
    EXPECT_NEAR(r.s.real(), want, 4 * kEps * std::abs(want));
  }
}

TEST(QuasiPolynomialTest, NewtonAtFrequencyFindsGainAndDamping) {
  // s + 1 + K e^(-s/2) = 0 with Im s = 2:
  // w = mpf(2); T = mpf('0.5'); sigma = -1 - w*cot(w*T); K = exp(sigma*T)*w/sin(w*T)
  // (and lambertw(-K*T*exp(T), 0)/T - 1 == sigma + 2j: the root is on the principal branch)
  const QuasiPolynomial q = FirstOrder(1.0, 0.5);
  const double sigma = -2.28418523186866140601283997319;
  const double gain = 0.758553696941052499937982904078;
  const QuasiPolynomialRootResult r = QuasiPolynomialRootAtFrequency(q, 2.0, -2.0, 0.9);
  ASSERT_TRUE(r.converged);
  EXPECT_TRUE(r.step_converged);
  EXPECT_LE(r.iterations, 10);
  EXPECT_EQ(r.s.imag(), 2.0);
  EXPECT_NEAR(r.s.real(), sigma, 1e-14 * std::abs(sigma));
  EXPECT_NEAR(r.gain, gain, 1e-14 * gain);
  EXPECT_LE(r.residual, tol::kQuasiPolynomialResidual);
}

TEST(QuasiPolynomialTest, NoRealRootIsNotConverged) {
  // f(sigma) = sigma + 1 + 2 e^(-sigma/2) >= f(0) = 3 on the real axis (its minimum, where
  // K T e^(-sigma T) = 1): no real root, and Newton from a real start stays real, so it must
  // report that it did not converge (never a root with a silent NaN).
  const QuasiPolynomial q = FirstOrder(1.0, 0.5);
  const QuasiPolynomialRootResult r = QuasiPolynomialRoot(q, 2.0, Complex(0.7, 0.0));
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.step_converged);
  EXPECT_EQ(r.s.imag(), 0.0);
  EXPECT_LE(r.iterations, tol::kQuasiPolynomialNewtonMaxIterations);
  EXPECT_FALSE(r.residual <= tol::kQuasiPolynomialResidual);
}

TEST(QuasiPolynomialTest, ResidualAboveTheAcceptanceIsNotConverged) {
  // The step rule is met at the Lambert W root, but no double-precision residual is below 1e-300.
  QuasiPolynomialNewtonOptions o;
  o.residual = 1e-300;
  const QuasiPolynomialRootResult r =
      QuasiPolynomialRoot(FirstOrder(1.0, 0.5), 2.0, Complex(-0.9, 3.2), o);
  EXPECT_TRUE(r.step_converged);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.residual, 1e-300);
  EXPECT_LE(r.residual, tol::kQuasiPolynomialResidual);
}

TEST(QuasiPolynomialTest, DegenerateCasesAreNotConverged) {
  // F = 1 + K: dF/ds = 0, the 2x2 system in (sigma, K) is singular, and Newton in s has no step.
  const QuasiPolynomial constant(Polynomial::Constant(1.0), Polynomial::Constant(1.0), 0.0);
  const QuasiPolynomialRootResult at_w = QuasiPolynomialRootAtFrequency(constant, 1.0, 0.0, 0.5);
  EXPECT_FALSE(at_w.converged);
  EXPECT_EQ(at_w.iterations, 0);
  const QuasiPolynomialRootResult in_s = QuasiPolynomialRoot(constant, 0.5, Complex(0.0, 1.0));
  EXPECT_FALSE(in_s.converged);
  EXPECT_EQ(in_s.iterations, 0);
  // A non-finite start.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const QuasiPolynomialRootResult r = QuasiPolynomialRoot(FirstOrder(1.0, 0.5), 2.0, {nan, 0.0});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  // Too few iterations from a far start.
  QuasiPolynomialNewtonOptions o;
  o.max_iterations = 2;
  EXPECT_FALSE(QuasiPolynomialRoot(FirstOrder(1.0, 0.5), 2.0, Complex(3.0, 8.0), o).converged);
}

TEST(QuasiPolynomialTest, OptionsAndDelayAreChecked) {
  QuasiPolynomialNewtonOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  EXPECT_EQ(o.step_rel, tol::kQuasiPolynomialNewtonStepRel);
  EXPECT_EQ(o.residual, tol::kQuasiPolynomialResidual);
  EXPECT_EQ(o.max_iterations, tol::kQuasiPolynomialNewtonMaxIterations);
  o.step_rel = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(QuasiPolynomialRoot(FirstOrder(1.0, 0.5), 2.0, Complex(-0.9, 3.2), o), InputError);
  // Fields <= 0 take the defaults.
  QuasiPolynomialNewtonOptions defaults;
  defaults.step_rel = 0.0;
  defaults.residual = -1.0;
  defaults.max_iterations = 0;
  EXPECT_TRUE(
      QuasiPolynomialRoot(FirstOrder(1.0, 0.5), 2.0, Complex(-0.9, 3.2), defaults).converged);
  EXPECT_THROW(FirstOrder(1.0, -0.1), InputError);
  EXPECT_THROW(FirstOrder(1.0, std::numeric_limits<double>::infinity()), InputError);
}

TEST(QuasiPolynomialTest, SharedStopRuleAndResidual) {
  EXPECT_TRUE(NewtonStepConverged(Complex(1e-15, 0.0), Complex(0.5, 0.0), 1e-14));  // |s| < 1
  EXPECT_FALSE(NewtonStepConverged(Complex(2e-14, 0.0), Complex(0.5, 0.0), 1e-14));
  EXPECT_TRUE(NewtonStepConverged(Complex(0.0, 1.5e-13), Complex(20.0, 0.0), 1e-14));
  EXPECT_EQ(RelativeResidual(1.0, -1.0), 0.0);
  EXPECT_EQ(RelativeResidual(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(RelativeResidual(1.0, Complex(0.0, 1.0)), std::sqrt(2.0) / 2.0);
  EXPECT_TRUE(std::isnan(RelativeResidual(1.0, std::numeric_limits<double>::infinity())));
}

}  // namespace
}  // namespace locus
