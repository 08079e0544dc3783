// The default window of the exact-delay root locus and the closed-loop poles inside a window
// (delay_root_locus.hpp).
#include <algorithm>
#include <cmath>

#include "locus/core/error.hpp"
#include "locus/delay/quasi_polynomial.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"

namespace locus {
namespace {

/// x rounded away from zero to 2 significant digits of `unit`'s decade.
double RoundOut(double x, double unit) {
  const double step = std::pow(10.0, std::floor(std::log10(unit))) / 10.0;
  return x < 0.0 ? -std::ceil(-x / step) * step : std::ceil(x / step) * step;
}

}  // namespace

SPlaneWindow DefaultDelayLocusWindow(const TransferFunction& g, double reference_gain,
                                     bool negative) {
  const std::vector<Complex> poles = g.Den().Roots().All();
  const std::vector<Complex> zeros =
      g.Num().Degree() > 0 ? g.Num().Roots().All() : std::vector<Complex>{};
  RootLocusOptions o;
  o.negative = negative;
  std::vector<JwCrossing> crossings = JwCrossings(g, o);
  double omega_c = 0.0;
  if (!crossings.empty()) {
    double k_low = std::abs(crossings.front().gain);
    for (const JwCrossing& c : crossings) k_low = std::min(k_low, std::abs(c.gain));
    int taken = 0;
    for (const JwCrossing& c : crossings) {
      if (std::abs(c.gain) <= 3.0 * k_low && taken < 3) {
        omega_c = std::max(omega_c, c.omega_rad_s);
        ++taken;
      }
    }
  }
  if (omega_c <= 0.0) {
    for (Complex p : poles) omega_c = std::max(omega_c, std::abs(p));
    for (Complex z : zeros) omega_c = std::max(omega_c, std::abs(z));
    if (g.Delay() > 0.0) omega_c = std::max(omega_c, 1.0 / g.Delay());
    if (omega_c <= 0.0) omega_c = 1.0;
  }
  const double reach = 3.0 * omega_c;
  double re_lo = 0.0, re_hi = 0.0, im_hi = omega_c;
  auto take = [&](Complex s) {
    if (std::abs(s) > reach) return;
    re_lo = std::min(re_lo, s.real());
    re_hi = std::max(re_hi, s.real());
    im_hi = std::max(im_hi, std::abs(s.imag()));
  };
  for (Complex p : poles) take(p);
  for (Complex z : zeros) take(z);
  RootLocusOptions special;
  special.negative = negative;
  special.trace = false;
  for (const BreakawayPoint& b : RootLocus(g, special).breakaway) take(b.s);
  const double near = 1.5 * omega_c;
  const SPlaneWindow box{-near, near, -near, near};
  for (Complex s : ClosedLoopPolesInWindow(g, reference_gain, box).poles) take(s);
  const double margin = 0.25 * im_hi;
  SPlaneWindow w;
  w.im_max = RoundOut(im_hi + margin, im_hi);
  w.im_min = -w.im_max;
  w.re_min = RoundOut(std::min(re_lo - margin, -margin), im_hi);
  w.re_max = RoundOut(std::max(re_hi + margin, margin), im_hi);
  // Off every pole and zero (the boundary scan needs F's phase defined on the edges).
  const double nudge = 0.05 * (w.im_max - w.im_min);
  for (int pass = 0; pass < 8; ++pass) {
    bool moved = false;
    for (const std::vector<Complex>* v : {&poles, &zeros}) {
      for (Complex z : *v) {
        const double tiny = 1e-9 * std::max(std::abs(z), w.Size());
        const bool in_im = z.imag() >= w.im_min - tiny && z.imag() <= w.im_max + tiny;
        const bool in_re = z.real() >= w.re_min - tiny && z.real() <= w.re_max + tiny;
        if (in_im && std::abs(z.real() - w.re_min) <= tiny) w.re_min -= nudge, moved = true;
        if (in_im && std::abs(z.real() - w.re_max) <= tiny) w.re_max += nudge, moved = true;
        if (in_re &&
            (std::abs(z.imag() - w.im_max) <= tiny || std::abs(z.imag() - w.im_min) <= tiny)) {
          w.im_max += nudge;
          w.im_min -= nudge;
          moved = true;
        }
      }
    }
    if (!moved) break;
  }
  return w;
}

ClosedLoopPolesAtGain ClosedLoopPolesInWindow(const TransferFunction& g, double gain,
                                              const SPlaneWindow& window) {
  if (!std::isfinite(gain)) throw InputError({.input = "gain"}, "the gain must be finite");
  const QuasiPolynomial q(g);
  const WindowRoots roots = QuasiPolynomialRootsInWindow(q, gain, window);
  ClosedLoopPolesAtGain out;
  out.gain = gain;
  out.poles = roots.roots;
  out.converged = roots.certified;
  if (!roots.certified) out.message = roots.why;
  return out;
}

}  // namespace locus
