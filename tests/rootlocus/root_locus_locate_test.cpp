// The tracer's located points (Tracer::Locate, root_locus_tracer.cpp): the gain marks at |K| =
// 10^n are the checkpoints' points, found from the Hermite interpolant by Halley's step and,
// where one more step is needed, value-only Newton steps (PolishPoint). On the peer benchmark's
// order-10 loop (three lightly damped pairs) and order-30 loop (14 pairs over three decades,
// where the interpolants are up to 1e-2 off), every mark is compared with the root of
// prod (s - p_i) + K k that long-double Newton on the exact factors reaches from it. And the
// local laws' power (Law::Predict): exponent 1 and 1/2 without pow, as pow gives them.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "peer_pole_loops.hpp"
#include "root_locus_tracer.hpp"

namespace locus {
namespace {

using LComplex = std::complex<long double>;

using Loop = testing::PolePairLoop;
using testing::PeerOrder10;
using testing::PeerOrder30;

// Newton on F(s) = prod (s - p_i) + K gain in long double from s.
LComplex PolishLong(const Loop& l, double gain, Complex s) {
  LComplex z(s.real(), s.imag());
  for (int it = 0; it < 8; ++it) {
    LComplex prod = 1.0L, deriv = 0.0L;  // the product and its derivative (no division: a
                                         // mark may sit exactly on its start pole)
    for (Complex p : l.poles) {
      const LComplex d = z - LComplex(p.real(), p.imag());
      deriv = deriv * d + prod;
      prod *= d;
    }
    const LComplex f = prod + static_cast<long double>(gain) * static_cast<long double>(l.gain);
    const LComplex step = f / deriv;
    z -= step;
    if (std::abs(step) <= 1e-19L * std::abs(z)) break;
  }
  return z;
}

void ExpectMarksAreRoots(const Loop& l, const char* name) {
  const TransferFunction g = TransferFunction::FromZpk({}, l.poles, l.gain);
  const RootLocusResult r = RootLocus(g);
  ASSERT_TRUE(r.diagnostics.complete) << name;
  int marks = 0;
  for (std::size_t b = 0; b < r.gain_marks.size(); ++b) {
    for (const LocusPoint& mk : r.gain_marks[b]) {
      const LComplex root = PolishLong(l, mk.gain, mk.s);
      // Relative to max(|s|, smallest non-zero pole modulus): the checkpoints' local scale.
      const double scale = std::max(std::abs(mk.s), 0.5);
      const double off = static_cast<double>(std::abs(LComplex(mk.s.real(), mk.s.imag()) - root));
      EXPECT_LE(off, 1e-13 * scale) << name << " branch " << b << " K = " << mk.gain;
      ++marks;
    }
  }
  EXPECT_GT(marks, static_cast<int>(l.poles.size())) << name;
}

TEST(RootLocusLocate, GainMarksOfTheOrderTenPeerLoopAreItsRoots) {
  ExpectMarksAreRoots(PeerOrder10(), "order10");
}

TEST(RootLocusLocate, GainMarksOfTheOrderThirtyPeerLoopAreItsRoots) {
  ExpectMarksAreRoots(PeerOrder30(), "order30");
}

TEST(RootLocusLocate, LawPowerWithoutPowAsPowGivesIt) {
  const Complex centre(-1.5, 0.25), s0(-1.0, 0.75);
  for (double x : {1e-9, 0.3, 1.0, 2.0, 7.5e3, 1e12}) {
    const double k0 = 2.0, k1 = 2.0 + 3.0 * x;  // (k1 - pivot) / (k0 - pivot) = x, pivot -1
    for (double e : {1.0, 0.5, -1.0, 1.0 / 3.0}) {
      const detail::trace::Law law{centre, -1.0, e};
      const double ratio = (k1 + 1.0) / (k0 + 1.0);
      const Complex want = centre + (s0 - centre) * std::pow(ratio, e);
      const Complex got = law.Predict(s0, k0, k1);
      if (e == 0.5) {
        // sqrt and pow are both within half an ulp here: at most one ulp apart.
        const double size = std::abs(centre) + std::abs(s0 - centre) * std::sqrt(ratio);
        EXPECT_LE(std::abs(got - want), 1e-15 * size) << x << " " << e;
      } else {
        EXPECT_EQ(got, want) << x << " " << e;
      }
    }
  }
}

}  // namespace
}  // namespace locus
