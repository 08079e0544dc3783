// The half-work (conjugate-symmetric) Aberth iteration from given starts
// (lib/core/src/polynomial_aberth.cpp): every count of real and upper members (the vectorised
// sums' padding to whole vectors), the result assembled in place with its Newton data.
#include "polynomial_aberth.hpp"
#include "root_distance.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <random>
#include <vector>

namespace {

using Complex = std::complex<double>;

using locus::testing::MonicFromRoots;

TEST(AberthSymmetric, EveryPaddingOfRealsAndPairsWithExactNewtonData) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> mod(0.5, 2.0);
  std::uniform_real_distribution<double> ang(0.2, 2.9);
  std::uniform_real_distribution<double> nudge(-0.02, 0.02);
  for (int reals = 0; reals <= 4; ++reals) {
    for (int pairs = 1; pairs <= 9; ++pairs) {
      std::vector<Complex> roots, starts;
      for (int k = 0; k < reals; ++k) {
        const double x = -(0.4 + 0.5 * k);
        roots.emplace_back(x, 0.0);
        starts.emplace_back(x * (1.0 + nudge(rng)), 0.0);
      }
      for (int k = 0; k < pairs; ++k) {
        const Complex z = std::polar(mod(rng), ang(rng));
        roots.push_back(z);
        roots.push_back(std::conj(z));
        const Complex s = z * Complex(1.0 + nudge(rng), nudge(rng));
        starts.push_back(s);
        starts.push_back(std::conj(s));
      }
      const std::vector<double> q = MonicFromRoots(roots);
      std::vector<Complex> got;
      std::vector<locus::detail::Newton> at;
      ASSERT_TRUE(locus::detail::AberthRoots(q, starts, &got, &at)) << reals << " " << pairs;
      ASSERT_EQ(got.size(), roots.size());
      ASSERT_EQ(at.size(), roots.size());
      EXPECT_LT(locus::testing::WorstRelativeDistance(roots, got), 1e-8) << reals << " " << pairs;
      // The reals first, then each upper member followed by its exact mirror image.
      for (int k = 0; k < reals; ++k) EXPECT_EQ(got[static_cast<std::size_t>(k)].imag(), 0.0);
      for (std::size_t k = static_cast<std::size_t>(reals); k < got.size(); k += 2) {
        EXPECT_GT(got[k].imag(), 0.0);
        EXPECT_EQ(got[k + 1], std::conj(got[k]));
      }
      // The data are those of a fresh evaluation at each returned value.
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_TRUE(at[k].ok) << k;
        const locus::detail::Newton fresh = locus::detail::NewtonRatio(q, 1.0, got[k]);
        EXPECT_EQ(at[k].backward, fresh.backward) << k;
        EXPECT_EQ(at[k].abs_sum, fresh.abs_sum) << k;
        EXPECT_EQ(at[k].deriv_norm, fresh.deriv_norm) << k;
        EXPECT_EQ(at[k].ratio, fresh.ratio) << k;
      }
    }
  }
}

}  // namespace
