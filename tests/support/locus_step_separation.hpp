// The separation guarantee of the root-locus tracer (root_locus_separate.cpp), checked from its
// output against an independent root finder: every step of a branch (consecutive points of a
// locus traced with keep_all_points) is shorter than kSeparation (0.8) times the distance from
// its first point to the nearest other root of D + K N at its gain (Polynomial::Roots on the
// expanded polynomial of an all-pole loop).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "peer_pole_loops.hpp"

namespace locus::testing {

/// Checks every `stride`-th step of every branch of `r` (the locus of `l`), skipping steps at
/// K = 0, at breakaway points and steps of zero length; returns the number of steps checked.
inline int ExpectStepsSeparated(const PolePairLoop& l, const RootLocusResult& r, int stride = 1) {
  const Polynomial den = Polynomial::FromRoots(l.poles);
  auto special = [&](std::complex<double> s) {
    return std::any_of(r.breakaway.begin(), r.breakaway.end(),
                       [&](const BreakawayPoint& b) { return b.s == s; });
  };
  int steps = 0;
  for (const auto& branch : r.branches) {
    for (std::size_t k = 1; k + 1 < branch.size(); k += static_cast<std::size_t>(stride)) {
      const LocusPoint& p0 = branch[k];
      const LocusPoint& p1 = branch[k + 1];
      if (p0.gain == 0.0 || special(p0.s) || special(p1.s) || p1.s == p0.s) continue;
      const std::vector<std::complex<double>> roots =
          (den + Polynomial::Constant(p0.gain * l.gain)).Roots().All();
      EXPECT_EQ(roots.size(), l.poles.size());
      // The root the branch is on (the nearest to p0), and the nearest other one.
      std::vector<double> dist;
      for (const std::complex<double> z : roots) dist.push_back(std::abs(z - p0.s));
      std::sort(dist.begin(), dist.end());
      if (dist.size() < 2) return steps;
      EXPECT_LT(dist[0], 1e-6 * std::max(1.0, std::abs(p0.s))) << "K = " << p0.gain;
      EXPECT_LE(std::abs(p1.s - p0.s), 0.8 * dist[1] * (1.0 + 1e-6))
          << "step from K = " << p0.gain << ", s = " << p0.s << " to " << p1.s;
      ++steps;
    }
  }
  return steps;
}

}  // namespace locus::testing
