// The all-pole loops of the peer benchmark (tests/bench/peers_bench.cpp: order 10 with three
// lightly damped pairs, order 30 with 14 pairs over three decades, damping 0.05-0.31), as poles
// and a gain, for the root-locus tests that check the tracer's output against independent roots.
#pragma once

#include <cmath>
#include <complex>
#include <utility>
#include <vector>

namespace locus::testing {

struct PolePairLoop {
  std::vector<std::complex<double>> poles;
  double gain = 1.0;  ///< G = gain / prod (s - p)
};

/// The pair of natural frequency w and damping zeta, upper root first.
inline std::vector<std::complex<double>> DampedPair(double w, double zeta) {
  const std::complex<double> p(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
  return {p, std::conj(p)};
}

inline PolePairLoop PeerOrder10() {
  PolePairLoop l{{0.0, -0.5, -2.0, -5.0}, 864.0};
  for (const auto& [w, z] : {std::pair{1.0, 0.05}, {3.0, 0.08}, {8.0, 0.1}}) {
    for (const auto& p : DampedPair(w, z)) l.poles.push_back(p);
    l.gain *= w * w;
  }
  return l;
}

inline PolePairLoop PeerOrder30() {
  PolePairLoop l{{0.0, -20.0}, 1.5 * 20.0};
  for (int i = 0; i < 14; ++i) {
    const double w = 0.5 * std::pow(1000.0, i / 13.0);
    for (const auto& p : DampedPair(w, 0.05 + 0.02 * i)) l.poles.push_back(p);
    l.gain *= w * w;
  }
  return l;
}

// D + K N of a pole loop (D = prod (s - p), N = gain) at the double point s, in long double:
// the residual |D + K N| / (|D| + |K N|) and the Newton step |f / f'| (f' = D' = D sum 1/(s - p),
// or the product of the other factors when s is a pole itself), about the distance from s to the
// root of f nearest it, also next to a pole, where the residual says little (D has lost its
// digits to s - p; at the pole itself it is 1 whatever the root).
struct LongDoubleCheck {
  long double residual = 0.0L;
  long double step = 0.0L;
};

inline LongDoubleCheck EvaluateLongDouble(const PolePairLoop& l, double k, std::complex<double> s) {
  using C = std::complex<long double>;
  const C z(s.real(), s.imag());
  const long double kn = static_cast<long double>(k) * l.gain;
  C d = 1.0L, log_derivative = 0.0L, others = 1.0L;
  bool at_pole = false;
  for (const std::complex<double>& p : l.poles) {
    const C u = z - C(p.real(), p.imag());
    if (u == 0.0L) {
      at_pole = true;
      d = 0.0L;
      continue;
    }
    d *= u;
    others *= u;
    log_derivative += 1.0L / u;
  }
  LongDoubleCheck c;
  c.residual = std::abs(d + kn) / (std::abs(d) + std::abs(kn));
  c.step = at_pole ? std::abs(kn / others) : std::abs((d + kn) / (d * log_derivative));
  return c;
}

}  // namespace locus::testing
