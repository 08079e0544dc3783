// Closed-loop poles of a delay loop (locus/delay/closed_loop_poles.hpp) against Lambert W:
// s + K e^(-sT) = 0 has the roots s = W_k(-K T)/T (tests/data/delay/closed_loop_poles_lambertw.py,
// mpmath.lambertw at 30 digits).
#include "locus/delay/closed_loop_poles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "locus/core/polynomial.hpp"

namespace locus {
namespace {

TEST(ClosedLoopPoles, IntegratorDelayLoopMatchesLambertW) {
  // 0.77 e^(-0.5 s)/s
  const TransferFunction loop(Polynomial::Constant(0.77), Polynomial::FromAscending({0.0, 1.0}),
                              0.5);
  const ClosedLoopPoleList cl = ClosedLoopPoles(loop);
  EXPECT_EQ(cl.pade_order, 12);
  EXPECT_FALSE(cl.notes.empty());
  const Complex expected[] = {{-1.9392878631939047249, 0.60172162593826447812},
                              {-1.9392878631939047249, -0.60172162593826447812},
                              {-6.0835774088135014735, 14.934299929417922425},
                              {-6.0835774088135014735, -14.934299929417922425}};
  ASSERT_GE(cl.poles.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(cl.poles[i].real(), expected[i].real(), 1e-12) << i;
    EXPECT_NEAR(cl.poles[i].imag(), expected[i].imag(), 1e-12) << i;
  }
  for (const Complex& p : cl.poles) {
    EXPECT_LE(std::abs(p), cl.band_rad_s);
    EXPECT_LT(std::abs(p + 0.77 * std::exp(-0.5 * p)), 1e-12 * std::max(1.0, std::abs(p)));
  }
}

TEST(ClosedLoopPoles, RationalLoopIsEveryRootOfDPlusN) {
  // 2/(s (s + 3)): s^2 + 3 s + 2 = (s + 1)(s + 2).
  const TransferFunction loop(Polynomial::Constant(2.0),
                              Polynomial::FromAscending({0.0, 3.0, 1.0}));
  const ClosedLoopPoleList cl = ClosedLoopPoles(loop);
  ASSERT_EQ(cl.poles.size(), 2u);
  EXPECT_NEAR(cl.poles[0].real(), -1.0, 1e-14);
  EXPECT_NEAR(cl.poles[1].real(), -2.0, 1e-14);
  EXPECT_EQ(cl.pade_order, 0);
}

}  // namespace
}  // namespace locus
