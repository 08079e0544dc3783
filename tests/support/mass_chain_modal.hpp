// The mass chains of the sparse refactorization tests and of tests/bench/sparse_bench.cpp, and
// two closed forms of the chain's response (independent of any factorization): the modal sum
// and the recurrence of the chain's equations, in one place.
//
// Modal form of the chain (locus/sparse/sparse_state_space.hpp): with orthonormal eigenvectors
// phi_j of the Laplacian (fixed ends: sqrt(2/(n+1)) sin(i j pi/(n+1)), j = 1..n; free ends:
// sqrt(1/n) for j = 0, else sqrt(2/n) cos((i - 1/2) j pi/n), j = 0..n-1), l_j = 4 sin^2(theta_j/2),
// m_j = m (1 - mu l_j), c_j = c l_j, k_j = k l_j:
//   G(s) = gain s^r sum_j phi_j(1) phi_j(n) / (m_j s^2 + c_j s + k_j)   (r = 1: velocity output),
// summed in long double.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "locus/sparse/matrix_market.hpp"
#include "locus/sparse/sparse_state_space.hpp"

namespace locus::testing {

/// The benchmark's chain: `masses` unit masses and springs between walls, light damping
/// (c = 0.02), consistent mass matrix (mu = 1/6); its band is 0 .. 2 sqrt(k/m) / sqrt(1 - 4 mu)
/// = 3.46 rad/s.
inline MassChainOptions BenchChain(int masses) {
  MassChainOptions o;
  o.masses = masses;
  o.mass_kg = 1.0;
  o.stiffness_n_m = 1.0;
  o.damping_n_s_m = 0.02;
  o.mass_coupling = 1.0 / 6.0;
  return o;
}

/// The README's 10,000-state chain (its `locus margins` example, without the pilot): a stiff
/// free chain, force at one end, velocity at the other. The spec is the text after
/// "mass-chain:".
inline constexpr const char* kReadmeChainSpec =
    "5000,m=0.0002,k=455945.4,c=607.9,ends=free,output=velocity";
inline MassChainOptions ReadmeChain() {
  return ParseMassChainSpec(kReadmeChainSpec, "README chain");
}

/// G(j w) of the chain from its modal form, in long double.
inline Complex MassChainModalResponse(const MassChainOptions& o, double w) {
  using LComplex = std::complex<long double>;
  const int n = o.masses;
  const long double pi = std::numbers::pi_v<long double>;
  const LComplex s(0.0L, w);
  LComplex sum = 0.0L;
  const int first = o.free_ends ? 0 : 1, last = o.free_ends ? n - 1 : n;
  for (int j = first; j <= last; ++j) {
    long double phi1 = 0.0L, phin = 0.0L, theta = 0.0L;
    if (o.free_ends) {
      theta = j * pi / n;
      const long double scale = std::sqrt((j == 0 ? 1.0L : 2.0L) / n);
      phi1 = scale * std::cos(0.5L * theta);
      phin = scale * std::cos((n - 0.5L) * theta);
    } else {
      theta = j * pi / (n + 1);
      const long double scale = std::sqrt(2.0L / (n + 1));
      phi1 = scale * std::sin(theta);
      phin = scale * std::sin(n * theta);
    }
    const long double sn = std::sin(theta / 2.0L);
    const long double l = 4.0L * sn * sn;
    const long double mj = o.mass_kg * (1.0L - o.mass_coupling * l);
    sum += phi1 * phin / (mj * s * s + o.damping_n_s_m * l * s + o.stiffness_n_m * l);
  }
  if (o.velocity_output) sum *= s;
  sum *= o.gain;
  return {static_cast<double>(sum.real()), static_cast<double>(sum.imag())};
}

/// G(j w) of the chain by the exact recurrence of its equations, in long double: an independent
/// closed form that stays accurate where the modal sum cancels (above the first modes, where
/// |G| is many orders below its terms: at 1000 rad/s the README chain's |G| is 2.9e-17 and its
/// modal sum in long double is off by 3.6e-5). With z = m s^2 and e = c s + k - mu m s^2 the
/// equations are z q_i + e (L q)_i = f delta_i1 (M s^2 + C s + K = z I + e L). Set q_n = 1 and
/// march towards the force in the differences d_i = q_i - q_(i+1) (no cancellation when the
/// masses move nearly together, at low frequency): (L q)_i = d_i - d_(i-1), so row i gives
/// d_(i-1) = d_i + (z / e) q_i and q_(i-1) = q_i + d_(i-1), from d_n = 0 (free end) or q_n (a
/// wall: q_(n+1) = 0); row 1 gives f = z q_1 + e (d_1 - d_0), d_0 = 0 (free) or -q_1 (wall).
/// Then G = gain s^r q_n / f. The marched solution is the one that grows towards the force, so
/// rounding errors do not grow (relative error about n * 1e-19). Rescaled as it goes (|q| can
/// pass 1e4932 above the band).
/// At any complex s (G(s), the same recurrence; MassChainRecurrenceResponse(o, w) is G(j w)).
inline Complex MassChainRecurrenceAt(const MassChainOptions& o, Complex s_double) {
  using LComplex = std::complex<long double>;
  const int n = o.masses;
  const LComplex s(s_double.real(), s_double.imag());
  const long double m = o.mass_kg;
  const LComplex z = m * s * s;
  const LComplex e = static_cast<long double>(o.damping_n_s_m) * s +
                     static_cast<long double>(o.stiffness_n_m) -
                     static_cast<long double>(o.mass_coupling) * m * s * s;
  const LComplex ratio = z / e;
  LComplex q = 1.0L;                              // q_i, from i = n down
  LComplex d = o.free_ends ? LComplex(0.0L) : q;  // d_i
  long double log_scale = 0.0L;                   // q_n = exp(-log_scale) after rescaling
  for (int i = n; i >= 2; --i) {
    d += ratio * q;  // d_(i-1)
    q += d;          // q_(i-1)
    const long double big = std::max(std::abs(q), std::abs(d));
    if (big > 1e100L) {
      q /= big;
      d /= big;
      log_scale += std::log(big);
    }
  }
  const LComplex d0 = o.free_ends ? LComplex(0.0L) : -q;
  const LComplex f = z * q + e * (d - d0);
  LComplex g = std::exp(-log_scale) / f;
  if (o.velocity_output) g *= s;
  g *= static_cast<long double>(o.gain);
  return {static_cast<double>(g.real()), static_cast<double>(g.imag())};
}

inline Complex MassChainRecurrenceResponse(const MassChainOptions& o, double w) {
  return MassChainRecurrenceAt(o, Complex(0.0, w));
}

}  // namespace locus::testing
