// The factored view of a loop (lib/frequency/src/loop_factors): the bound on the root sums' error
// that lets the crossing search's nodes skip the coefficient-based evaluation
// (LoopFactors::root_sum_error, tol::kRootSumTrust), against an independent long-double evaluation
// of the factors.
#include "loop_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/frequency/tolerances.hpp"

namespace {

using locus::Polynomial;
using locus::TransferFunction;
using LComplex = std::complex<long double>;

constexpr int kModes = 4;

double ModeOmega(int i) {
  return 2.0 * std::pow(100.0, static_cast<double>(i) / (kModes - 1));
}

// 1.5/s * prod w_i^2 / (s^2 + 0.6 w_i s + w_i^2), built as a product (its roots are the factors').
TransferFunction ModeLoop() {
  Polynomial num = Polynomial::Constant(1.5);
  Polynomial den = Polynomial::S();
  for (int i = 0; i < kModes; ++i) {
    const double w = ModeOmega(i);
    num = (w * w) * num;
    den *= Polynomial::FromAscending({w * w, 0.6 * w, 1.0});
  }
  return TransferFunction(num, den);
}

TEST(LoopFactors, RootSumErrorBoundsTheRootSums) {
  const locus::detail::LoopFactors f = locus::detail::Factorize(ModeLoop());
  EXPECT_GT(f.root_sum_error, 0.0);
  EXPECT_LE(f.root_sum_error, locus::tol::kRootSumTrust);
  // Reference: ln L(jw) factor by factor in long double (no roots), the phase continuous: each
  // mode's -atan2(0.6 w_i w, w_i^2 - w^2) in (-pi, 0], the integrator's -pi/2.
  double worst_lm = 0.0;
  double worst_ph = 0.0;
  for (int k = 0; k <= 60; ++k) {
    const double w = 0.02 * std::pow(1e6, k / 60.0);
    long double lm = std::log(1.5L) - std::log(static_cast<long double>(w));
    long double ph = -std::numbers::pi_v<long double> / 2;
    for (int i = 0; i < kModes; ++i) {
      const long double wi = ModeOmega(i);
      const LComplex d(wi * wi - static_cast<long double>(w) * w, 0.6L * wi * w);
      lm += std::log(wi * wi) - std::log(std::abs(d));
      ph -= std::atan2(d.imag(), d.real());
    }
    worst_lm = std::max(worst_lm,
                        std::abs(locus::detail::RootLogMagnitude(f, w) - static_cast<double>(lm)));
    worst_ph =
        std::max(worst_ph, std::abs(locus::detail::RootPhase(f, w) - static_cast<double>(ph)));
  }
  // The bound covers the roots' errors; the sums' own rounding adds a few eps per term.
  const double rounding = 64.0 * std::numeric_limits<double>::epsilon() * 10.0;
  EXPECT_LE(worst_lm, f.root_sum_error + rounding);
  EXPECT_LE(worst_ph, f.root_sum_error + rounding);
}

TEST(LoopFactors, RootSumErrorIsNotTrustedForAxisOrMultipleRoots) {
  // An undamped mode: its root is on the j omega axis, the root sums step there.
  const TransferFunction axis(Polynomial::Constant(1.0),
                              Polynomial::S() * Polynomial::FromAscending({1.0, 0.0, 1.0}));
  EXPECT_TRUE(std::isinf(locus::detail::Factorize(axis).root_sum_error));
  // (s + 1)^4 from its expanded coefficients: a 4-fold root whose copies each move by about
  // (eps kappa)^(1/4) under the coefficients' rounding, far above the trust level.
  const TransferFunction multiple(Polynomial::Constant(1.0),
                                  Polynomial::FromAscending({1.0, 4.0, 6.0, 4.0, 1.0}));
  const locus::detail::LoopFactors f = locus::detail::Factorize(multiple);
  EXPECT_GT(f.root_sum_error, locus::tol::kRootSumTrust);
  EXPECT_TRUE(std::isfinite(f.root_sum_error));
}

}  // namespace
