// The closed-loop poles of a loop with an exact delay (closed_loop_poles.hpp).
#include "locus/delay/closed_loop_poles.hpp"

#include <algorithm>
#include <cmath>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/quasi_polynomial.hpp"

namespace locus {
namespace {

std::vector<Complex> PolynomialRoots(const Polynomial& p, const std::string& what) {
  if (p.IsZero()) {
    throw InputError({.input = "MODEL"}, what + " is identically zero (an algebraic loop)");
  }
  if (p.Degree() <= 0) return {};
  const RootsResult r = p.Roots();
  if (!r.converged) {
    throw NumericalError("the roots of " + what + " did not meet the backward-error test (" +
                         r.message + ")");
  }
  return r.All();
}

void SortPoles(std::vector<Complex>* poles) {
  std::stable_sort(poles->begin(), poles->end(), [](Complex a, Complex b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) < std::abs(b);
    return a.imag() > b.imag();
  });
}

}  // namespace

ClosedLoopPoleList ClosedLoopPoles(const TransferFunction& loop, int pade_order) {
  ClosedLoopPoleList out;
  if (!loop.HasDelay()) {
    out.poles = PolynomialRoots(loop.Den() + loop.Num(), "D + N");
    SortPoles(&out.poles);
    return out;
  }
  const PadeApproximant pade = Pade(loop.Delay(), pade_order);
  out.pade_order = pade_order;
  out.band_rad_s = pade.band_rad_s;
  const Polynomial approx = loop.Den() * pade.den + loop.Num() * pade.num;
  const std::vector<Complex> seeds = PolynomialRoots(approx, "the Pade closed loop D Q + N P");
  const QuasiPolynomial q(loop);
  int lost = 0;
  // The seeds in the closed upper half plane; each complex root is listed with its conjugate.
  for (const Complex& seed : seeds) {
    if (std::abs(seed) > pade.band_rad_s || seed.imag() < 0.0) continue;
    const QuasiPolynomialRootResult r = QuasiPolynomialRoot(q, 1.0, seed);
    if (!r.converged || std::abs(r.s) > pade.band_rad_s) {
      ++lost;
      continue;
    }
    Complex s = r.s;
    if (std::abs(s.imag()) <= 1e-12 * std::max(1.0, std::abs(s))) s = {s.real(), 0.0};
    if (s.imag() < 0.0) s = std::conj(s);
    const bool duplicate = std::any_of(out.poles.begin(), out.poles.end(), [&](Complex p) {
      return std::abs(p - s) <= 1e-8 * std::max(1.0, std::abs(s));
    });
    if (duplicate) continue;
    out.poles.push_back(s);
    if (s.imag() != 0.0) out.poles.push_back(std::conj(s));
  }
  SortPoles(&out.poles);
  out.notes.push_back(
      "a delay loop has infinitely many closed-loop poles: listed are the exact "
      "roots of D + N e^(-sT) with |s| <= " +
      locus::Format(pade.band_rad_s, 6) + " rad/s, found by Newton from the Pade [" +
      std::to_string(pade_order) + "/" + std::to_string(pade_order) +
      "] closed loop's poles in its accurate band");
  if (lost > 0) {
    out.notes.push_back(std::to_string(lost) +
                        " Pade pole(s) in the band led Newton to no root "
                        "inside it and are not listed");
  }
  return out;
}

}  // namespace locus
