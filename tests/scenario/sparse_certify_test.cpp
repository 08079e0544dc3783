// Certified grids of the response-based margins (ResponseSearchGrid, SparseLoop::Resonances):
// a lightly damped resonance whose peak rises above |L| = 1 between the points of the log grid
// is missed by that grid (shown on the grid builder) and found with its points; the gain
// crossovers equal those of the roots-based transfer-function path (the chain's
// StateSpace -> TF conversion) and the closed form of the modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/sparse_loop.hpp"

namespace locus {
namespace {

TEST(ResponseSearchGrid, PointsAtAndAroundALightlyDampedPole) {
  const Complex p(-1e-6, 1.1111);
  const std::vector<double> plain = ResponseSearchGrid(0.1, 10.0, {});
  const std::vector<double> with = ResponseSearchGrid(0.1, 10.0, {p});
  ASSERT_EQ(plain.size(), 81u);  // 40 per decade, both ends
  EXPECT_TRUE(std::is_sorted(with.begin(), with.end()));
  EXPECT_NE(std::find(with.begin(), with.end(), p.imag()), with.end());
  const auto at = std::find(with.begin(), with.end(), p.imag());
  // Neighbours at |Im p| -+ kResonanceSpacing |Re p|.
  EXPECT_NEAR(*(at + 1) - p.imag(), tol::kResonanceSpacing * 1e-6, 1e-15);
  EXPECT_NEAR(p.imag() - *(at - 1), tol::kResonanceSpacing * 1e-6, 1e-15);
  // Every log point is kept; a well damped pole (|Re p| = |Im p|) adds nothing.
  for (double w : plain) EXPECT_NE(std::find(with.begin(), with.end(), w), with.end());
  EXPECT_EQ(ResponseSearchGrid(0.1, 10.0, {Complex(-1.0, 1.0)}), plain);
}

// Two masses between walls, m = 1, k = 1.2345, c = 1e-7: modes at w1 = sqrt(k) and
// w2 = sqrt(3k) (closed form l_j = 4 sin^2(j pi/6) = 1, 3), damping ratios c sqrt(l_j)/(2
// sqrt(k)) ~ 5e-8. Times 1e-4: |L| is below 0.01 except within ~1e-4 relative of each mode,
// where the peaks reach |L| ~ 450 and ~90.
TEST(SparseCertification, NarrowResonanceBetweenLogPointsIsFound) {
  MassChainOptions o;
  o.masses = 2;
  o.stiffness_n_m = 1.2345;
  o.damping_n_s_m = 1e-7;
  const double gain = 1e-4;
  const SparseLoop loop(MassChain(o), TransferFunction::Gain(gain));
  const MarginReport r = Margins(loop);
  EXPECT_EQ(r.grid_certification.rfind("certified: closed-form poles of the mass chain", 0), 0u)
      << r.grid_certification;

  // The log grid of the same search interval: at the points around each mode |L| is below
  // kResponseTrackMagnitude, so the old search (log grid, refined only where |L| >
  // kResponseTrackMagnitude at an end) never looks inside: it would report no gain crossover.
  const std::vector<double> plain = ResponseSearchGrid(r.search_lo_rad_s, r.search_hi_rad_s);
  const std::vector<Complex> l = loop.Evaluate(plain);
  for (const double w_mode : {std::sqrt(1.2345), std::sqrt(3.0 * 1.2345)}) {
    const auto above = std::upper_bound(plain.begin(), plain.end(), w_mode);
    ASSERT_TRUE(above != plain.begin() && above != plain.end());
    const auto i = static_cast<std::size_t>(above - plain.begin());
    EXPECT_LT(std::abs(l[i - 1]), tol::kResponseTrackMagnitude) << w_mode;
    EXPECT_LT(std::abs(l[i]), tol::kResponseTrackMagnitude) << w_mode;
  }
  for (const Complex& x : l) EXPECT_LT(std::abs(x), 1.0);

  // The certified grid finds the four gain crossovers (up and down at each mode); they equal
  // the roots-based transfer-function path's.
  const TransferFunction tf = MassChain(o).ToTransferFunction().Scaled(gain);
  const MarginReport ref = Margins(tf);
  ASSERT_EQ(ref.gain_crossovers.size(), 4u);
  ASSERT_EQ(r.gain_crossovers.size(), ref.gain_crossovers.size());
  for (std::size_t i = 0; i < ref.gain_crossovers.size(); ++i) {
    EXPECT_NEAR(r.gain_crossovers[i].omega_rad_s, ref.gain_crossovers[i].omega_rad_s,
                1e-10 * ref.gain_crossovers[i].omega_rad_s);
    EXPECT_NEAR(r.gain_crossovers[i].phase_margin_deg, ref.gain_crossovers[i].phase_margin_deg,
                1e-5);
  }
  // Closed form near each mode: |L| = 1 where |k l - m w^2| ~ gain |phi_j(1) phi_j(2)| = gain/2
  // (the damping term c l w ~ 1e-7 is negligible), w^2 = k l -+ gain/2.
  for (int j = 0; j < 2; ++j) {
    const double kl = 1.2345 * (j == 0 ? 1.0 : 3.0);
    EXPECT_NEAR(r.gain_crossovers[2 * j].omega_rad_s, std::sqrt(kl - gain / 2.0), 1e-6);
    EXPECT_NEAR(r.gain_crossovers[2 * j + 1].omega_rad_s, std::sqrt(kl + gain / 2.0), 1e-6);
  }
}

// Without a closed form or dense spectrum the report says it is not certified, and why.
TEST(SparseCertification, ResponseFunctionWithoutPolesIsNotCertified) {
  const SparseLoop loop(MassChain(MassChainOptions{}));
  struct Wrapped : ResponseFunction {
    explicit Wrapped(const SparseLoop& l) : inner(l) {}
    std::vector<Complex> Evaluate(const std::vector<double>& w) const override {
      return inner.Evaluate(w);
    }
    FrequencyRange DefaultRange() const override { return inner.DefaultRange(); }
    double MagnitudeBoundAbove(double w) const override { return inner.MagnitudeBoundAbove(w); }
    double HighFrequencyGain() const override { return inner.HighFrequencyGain(); }
    double Delay() const override { return inner.Delay(); }
    PoleFacts OpenLoopPoles() const override { return inner.OpenLoopPoles(); }
    std::string Description() const override { return inner.Description(); }
    const SparseLoop& inner;
  };
  const MarginReport r = Margins(Wrapped(loop));
  EXPECT_EQ(r.grid_certification.rfind("not certified: the loop gives no poles", 0), 0u)
      << r.grid_certification;
}

}  // namespace
}  // namespace locus
