// Continuation tracer of the root-locus branches; the method is described in root_locus.hpp.
//
// Parametrisation t = ln|K|, K = sign e^t. A node holds s, ds/dt and d2s/dt2. Steps are either
// a second-order Taylor predictor in t, or a leap predicted by a local power law
//   s(K) = c + (s0 - c) ((K - Kp) / (K0 - Kp))^e
// where the branch is known to follow one: next to its start pole (c = p, Kp = 0, e = 1/mu),
// approaching a breakaway point (c = s_b, Kp = K_b, e = 1/mu), next to its end zero (c = z,
// Kp = 0, e = -1/mu), on its asymptote (c = centroid, Kp = 0, e = 1/q), or escaping to infinity
// (c = 0, Kp = K*, e = -1). Every step, of either kind, passes the same acceptance tests.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

namespace {

// Locate's corrector: the root of D + K N near `guess`, without the tangent and curvature that
// Correct's nodes carry. Halley's step from one full evaluation, as CorrectWith's first; where
// CorrectWith would iterate again, value-only Newton steps with the derivative at the current
// point from that evaluation to first order (f1 - f2 u, u = guess - s) when they are expected to
// finish at once, with CorrectWith's stopping rule (the estimated error after a step below
// 1e-17 of the local scale) and acceptance. nullopt: not decided here, *resume set to the point
// CorrectWith's iteration continues from (the guess where the first step was not taken).
std::optional<Complex> PolishPoint(const LoopData& loop, double residual_tolerance, Complex guess,
                                   double gain, bool real, double max_move, CharValue* out,
                                   Complex* resume) {
  const Complex start = real ? Complex(guess.real(), 0.0) : guess;
  *resume = guess;
  CharValue& cv = *out;
  EvaluateCharacteristic(loop, start, gain, &cv);
  if (!cv.finite || cv.f1 == 0.0) return std::nullopt;
  const Complex f1 = cv.f1, f2 = cv.f2;
  const Complex inv = Reciprocal(f1);
  const Complex newton = cv.f * inv;
  const Complex half_curv = 0.5 * f2 * inv;
  const Complex corr = newton * half_curv;
  if (!(Norm2(corr) <= 0.0625)) return std::nullopt;  // |corr| > 1/4: Newton's step first
  Complex u = newton * Reciprocal(1.0 - corr);
  if (real) u = u.real();
  if (!std::isfinite(u.real()) || !std::isfinite(u.imag())) return std::nullopt;
  const double move2 = max_move * max_move;
  if (!(Norm2(u) <= move2)) return std::nullopt;
  Complex s = start - u;
  const double hc2 = Norm2(half_curv);
  // After Halley's step, CorrectWith's estimate: |f''/(2 f')|^2 |u|^3. A value-only step
  // multiplies the error by about the relative error of its derivative, |f'''/f'| |u|^2 / 2,
  // taken as 2 |f''/(2 f')|^2 |u|^2 (twice the size the derivatives' ratios have at a distance
  // like theirs), and adds Newton's |f''/(2 f')| e^2.
  // The value-only steps are taken where one is expected to finish with a factor 100 to spare
  // (on the order-30 peer loop a looser test sent points into them that then needed more).
  double d = Modulus(u);
  double error = hc2 * d * d * d;
  const double scale0 = loop.LocalScale(s);
  const bool done = error <= 1e-17 * scale0 || d <= 1e-15 * scale0;
  if (!done && !((4.0 * hc2 * d * d + std::sqrt(hc2) * error) * error <= 1e-19 * scale0)) {
    *resume = s;  // CorrectWith's second iteration, from its first iterate
    return std::nullopt;
  }
  for (int it = 0;; ++it) {
    EvaluateCharacteristicValue(loop, s, gain, &cv);
    if (!cv.finite) return std::nullopt;
    const double scale = loop.LocalScale(s);
    if (error <= 1e-17 * scale || d <= 1e-15 * scale) break;
    if (it == 3) {
      *resume = s;
      return std::nullopt;
    }
    Complex step = cv.f * Reciprocal(f1 - u * f2);
    if (real) step = step.real();
    if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) return std::nullopt;
    s -= step;
    u += step;
    if (!(Norm2(u) <= move2)) return std::nullopt;
    d = Modulus(step);
    error = (4.0 * hc2 * Norm2(u) + std::sqrt(hc2) * d) * d;
  }
  cv.f1 = f1 - u * f2;
  if (cv.f1 == 0.0) return std::nullopt;
  if (!(cv.Residual() <= residual_tolerance) &&
      !(Modulus(cv.f * Reciprocal(cv.f1)) <= 8.0 * tol::kEps * loop.LocalScale(s)))
    return std::nullopt;
  return s;
}

// The corrector's second acceptance rule: s a root of D + K N to within its own rounding (out of
// line: MakeNode asks only where the residual is above its tolerance).
[[gnu::cold, gnu::noinline]] bool RootToRounding(const LoopData& loop, Complex s,
                                                 const CharValue& cv) {
  return Modulus(cv.f * Reciprocal(cv.f1)) <= 8.0 * tol::kEps * loop.LocalScale(s);
}

}  // namespace

Node Tracer::MakeNode(Complex s, double t, double gain, bool real, const CharValue& cv) const {
  return MakeNode(s, t, gain, real, cv, cv.Residual());
}

Node Tracer::MakeNode(Complex s, double t, double gain, bool real, const CharValue& cv,
                      double residual) const {
  Node n;
  n.t = t;
  n.gain = gain;
  n.s = s;
  n.real = real;
  const Complex inv = Reciprocal(cv.f1);
  n.v = -cv.kn * inv;
  n.a = n.v - (cv.f2 * n.v * n.v + 2.0 * cv.kn1 * n.v) * inv;
  if (real) {
    n.s = s.real();
    n.v = n.v.real();
    n.a = n.a.real();
  }
  n.curvature = CurvatureOf(n.v, n.a);
  n.residual = residual;
  if (!(n.residual <= set_.residual)) [[unlikely]]
    n.rounding = RootToRounding(loop_, s, cv);
  return n;
}

std::optional<Node> Tracer::Correct(Complex guess, double t, double gain, bool real,
                                    double max_move) const {
  // Halley's iteration first (one evaluation fewer per point); where it fails (next to a
  // multiple root, where f''/f' is large), Newton's as before.
  if (std::optional<Node> n = CorrectWith(true, guess, t, gain, real, max_move)) return n;
  return CorrectWith(false, guess, t, gain, real, max_move);
}

std::optional<Node> Tracer::CorrectWith(bool halley, Complex guess, double t, double gain,
                                        bool real, double max_move) const {
  Complex s = real ? Complex(guess.real(), 0.0) : guess;
  const Complex start = s;
  CharValue last;
  for (int it = 0; it < kNewtonIterations; ++it) {
    EvaluateCharacteristic(loop_, s, gain, &last);
    const CharValue& cv = last;
    if (!cv.finite || cv.f1 == 0.0) return std::nullopt;
    // Halley's step (f'' is at hand): delta = (f/f') / (1 - (f/f') f''/(2 f')), cubically
    // convergent; Newton's step where the correction term is not small.
    const Complex inv = Reciprocal(cv.f1);
    const Complex newton = cv.f * inv;
    const Complex half_curv = 0.5 * cv.f2 * inv;
    const Complex corr = newton * half_curv;
    const bool cubic = halley && Norm2(corr) <= 0.0625;  // |corr| <= 1/4
    Complex delta = cubic ? newton * Reciprocal(1.0 - corr) : newton;
    if (real) delta = delta.real();
    if (!std::isfinite(delta.real()) || !std::isfinite(delta.imag())) return std::nullopt;
    s -= delta;
    if (Norm2(s - start) > max_move * max_move) return std::nullopt;
    // The error after this step: Newton's about |f''/(2 f')| |delta|^2, Halley's about
    // |f''/(2 f')|^2 |delta|^3 (the third-derivative term is of the same order; a factor 10 of
    // margin). Stop once that is below the rounding of s.
    const double d = Modulus(delta), scale = loop_.LocalScale(s);
    if (d <= 1e-15 * scale) break;
    if (cubic ? Norm2(half_curv) * d * d * d <= 1e-17 * scale
              : Modulus(half_curv) * d * d <= 1e-16 * scale)
      break;
  }
  // The residual at the final s, from the values of D and N there; the tangent and curvature
  // from the derivatives at the last iterate (one step away, a relative error of the order of
  // |f''/f'| times that step: far below anything the step control resolves).
  EvaluateCharacteristicValue(loop_, s, gain, &last);
  const CharValue& cv = last;
  if (!cv.finite || cv.f1 == 0.0) return std::nullopt;
  // Accepted on the residual, or when s is a root to within its own rounding (next to a zero at
  // a large gain |s - z| is tiny and the double grid of s limits the residual).
  const double residual = cv.Residual();
  if (!(residual <= set_.residual) &&
      !(Modulus(cv.f * Reciprocal(cv.f1)) <= 8.0 * tol::kEps * loop_.LocalScale(s)))
    return std::nullopt;
  // Field by field: a brace-initialised temporary is assembled on the stack with 8-byte stores
  // and copied with wider loads, which the processor cannot forward from them (a stall each).
  corrected_.d = cv.d;
  corrected_.kn = cv.kn;
  corrected_.exponent = cv.exponent;
  corrected_.known = true;
  return MakeNode(s, t, gain, real, cv, residual);
}

bool Tracer::Accept(const Node& n0, const Node& n1, Complex guess, double h, bool law, int tighten,
                    double* factor) const {
  // A repair (tighten > 0) starts from the defaults when the settings are looser.
  const double shrink = tighten == 0 ? 1.0 : std::ldexp(1.0, -tighten);
  const bool repair = tighten > 0;
  const double chord_tol =
      (repair ? std::min(set_.chord, tol::kLocusChord) : set_.chord) * shrink * shrink;
  const double turn_tol =
      (repair ? std::min(set_.turn_rad, tol::kLocusTurnDeg * kPi / 180.0) : set_.turn_rad) * shrink;
  const double pc_tol =
      (repair ? std::min(set_.pc, tol::kLocusPredictorCorrector) : set_.pc) * shrink;
  const double scale = std::max(loop_.LocalScale(n0.s), loop_.LocalScale(n1.s));
  const double ell = Modulus(n1.s - n0.s);
  const double pc = Modulus(n1.s - guess);
  double chord = std::max(Curvature(n0), Curvature(n1)) * ell * ell / 8.0;
  if (!law && ell > 0.0) {
    const Complex mid = h * (n0.v - n1.v) / 8.0;
    const Complex u = (n1.s - n0.s) / ell;
    chord = std::max(chord, std::abs((mid * std::conj(u)).imag()));
  }
  const double r_chord = chord / (chord_tol * scale);
  const double r_pc = pc / (pc_tol * ell + 1e-13 * scale);
  // The next step's length comes from the chord ratio that step is expected to have. The chord
  // of a step of length h is about curvature |v|^2 h^2 / 8; over the step just taken that grew
  // by g = (curvature1 / curvature0) (|v1| / |v0|)^2, and the next step is sized for the ratio
  // times g (g within [1/2, 4]): growing where the chord per h^2 grows (where a step sized on
  // the last ratio alone was rejected, then retried shorter), longer where it shrinks. A Taylor
  // step only (a leap's length is the law's), and only the step factor: the tests below take
  // this step's own ratios. On the 266 loci of the tracer's regression corpus: 52,401 corrected
  // steps (7,671 rejected) before, 47,977 (3,919 rejected) with it, and 1.6 % fewer points.
  double r_next = r_chord;
  if (!law && r_chord <= 1.0) {
    const double c0 = Curvature(n0), v0 = Norm2(n0.v);
    if (c0 > 0.0 && v0 > 0.0)
      r_next = r_chord * std::clamp(Curvature(n1) / c0 * (Norm2(n1.v) / v0), 0.5, 4.0);
  }
  // The step factor is 0.9 min(1 / sqrt(r_next), 1 / r_turn, 1 / sqrt(r_pc)) (each ratio at
  // least 1e-12), formed as 0.9 / max(...): the same double, a correctly rounded reciprocal being
  // monotone (min(fl(1/a), fl(1/b)) = fl(1/max(a, b))), with one division instead of three.
  // max(sqrt(a), sqrt(b)) = sqrt(max(a, b)) exactly (a correctly rounded square root is
  // monotone): one square root for both ratios, which enter only through their maximum.
  const double q_max = std::sqrt(std::max({r_next, r_pc, 1e-12}));
  // The turning angle |arg w|, w = v1 conj(v0). It is at most |Im w| / Re w where Re w > 0
  // (atan x <= x): when that bound (with 1e-12 of margin for the rounding of the bound and of
  // atan2) passes the turn test and is below the (expected) chord's and the predictor's
  // square-rooted ratios, the angle decides neither the test nor the factor (the maximum below) and
  // atan2 is not called.
  double r_turn = 0.0;
  if (n0.v != 0.0 && n1.v != 0.0) {
    const Complex w = n1.v * std::conj(n0.v);
    const double bound = w.real() > 0.0 ? std::abs(w.imag()) / w.real() / turn_tol * (1.0 + 1e-12)
                                        : std::numeric_limits<double>::infinity();
    r_turn =
        bound <= 1.0 && std::max(bound, 1e-12) < q_max ? 0.0 : std::abs(std::arg(w)) / turn_tol;
  }
  const double f = 0.9 * (1.0 / std::max(q_max, std::max(r_turn, 1e-12)));
  *factor = std::clamp(f, 0.2, 2.5);
  return r_chord <= 1.0 && r_turn <= 1.0 && r_pc <= 1.0;
}

bool Tracer::LeapRejected(const Node& n0, Complex guess, int tighten, double* factor) const {
  // Accept's tolerances (a repair starts from the defaults when the settings are looser).
  const double shrink = tighten == 0 ? 1.0 : std::ldexp(1.0, -tighten);
  const bool repair = tighten > 0;
  const double chord_tol =
      (repair ? std::min(set_.chord, tol::kLocusChord) : set_.chord) * shrink * shrink;
  const double pc_tol =
      (repair ? std::min(set_.pc, tol::kLocusPredictorCorrector) : set_.pc) * shrink;
  const double c0 = Curvature(n0);
  if (!(pc_tol < 1.0) || !(c0 > 0.0)) return false;
  // Any corrected n1 that passes the predictor-corrector test, |n1 - guess| <= pc_tol ell +
  // 1e-13 scale, is at ell = |n1 - n0| >= ell_lo from n0, and scale <= L0 + ell with L0 the
  // local scale at n0 (|n1| <= |n0| + ell); the leap's chord estimate is at least c0 ell^2 / 8,
  // so its chord ratio at least c0 ell^2 / (8 chord_tol (L0 + ell)), increasing in ell.
  const double l0 = loop_.LocalScale(n0.s);
  const double ell_lo = (Modulus(guess - n0.s) - 1e-13 * l0) / (1.0 + pc_tol + 1e-13);
  if (!(ell_lo > 0.0)) return false;
  const double r_lo = c0 * ell_lo * ell_lo / (8.0 * chord_tol * (l0 + ell_lo));
  if (!(r_lo > 1.01)) return false;  // a margin far above the rounding of these bounds
  *factor = std::clamp(0.9 / std::sqrt(r_lo), 0.2, 2.5);
  return true;
}

std::optional<double> Tracer::OnAsymptote(Complex s, double mag) const {
  const int q = loop_.n - loop_.m;
  if (q < 1 || !asym_.centroid) return std::nullopt;
  const Complex off = s - *asym_.centroid;
  const double rho = std::pow(mag * std::abs(loop_.fnum.lead / loop_.fden.lead), 1.0 / q);
  // The asymptotes' unit directions, formed once (std::polar(rho, angle) = rho times them).
  if (asym_unit_.size() != asym_.angles_deg.size()) {
    asym_unit_.clear();
    for (double a : asym_.angles_deg)
      asym_unit_.emplace_back(std::cos(a * kPi / 180.0), std::sin(a * kPi / 180.0));
  }
  // The nearest asymptote: |off - rho u|^2 = |off|^2 + rho^2 - 2 rho Re(off conj u) is least
  // where Re(off conj u) is largest (two products a direction); only its distance is formed. Two
  // directions within rounding of each other in that sum put off near the bisector of two
  // asymptotes, where it is within end_tolerance of neither whichever is taken (q < 300).
  double best_dot = -std::numeric_limits<double>::infinity();
  std::size_t nearest = 0;
  for (std::size_t k = 0; k < asym_unit_.size(); ++k) {
    const double dot = off.real() * asym_unit_[k].real() + off.imag() * asym_unit_[k].imag();
    if (dot > best_dot) {
      best_dot = dot;
      nearest = k;
    }
  }
  double best = std::numeric_limits<double>::infinity(), best_angle = 0.0;
  if (!asym_unit_.empty()) {
    const Complex on(rho * asym_unit_[nearest].real(), rho * asym_unit_[nearest].imag());
    best = Modulus(off - on);
    best_angle = asym_.angles_deg[nearest];
  }
  if (best <= set_.end * Modulus(off)) return best_angle;
  return std::nullopt;
}

std::optional<Law> Tracer::ZoneLaw(const Branch& b, double mag_target, double* leap_mag) const {
  const Node& n0 = b.Last();
  const double mag0 = std::abs(n0.gain);
  *leap_mag = mag_target;
  // Leaving the start pole or a breakaway point.
  if (b.leave && (b.leave_limit <= 0.0 || mag0 < b.leave_limit)) {
    const Law& law = *b.leave;
    const double dist = Modulus(n0.s - law.centre);
    if (dist > 0.0 && dist <= 0.5 * b.leave_reach) {
      const double ratio = b.leave_reach / dist;  // to the power mu = 1 / exponent
      const double dk = std::abs(n0.gain - law.pivot) *
                        (law.exponent == 1.0 ? ratio : std::pow(ratio, 1.0 / law.exponent));
      double target = std::abs(law.pivot) + dk;
      target = std::min(target, mag_target);
      if (b.leave_limit > 0.0) target = std::min(target, b.leave_limit);
      if (target > mag0 * (1.0 + 1e-9)) {
        *leap_mag = target;
        return law;
      }
    }
  }
  // Approaching the breakaway points or the escape of the pending event.
  if (pending_ && pending_->PreMag() == mag_target) {
    if (pending_->escape) {
      if (Modulus(n0.s) >= 0.1 * escape_radius_ && n0.real) {
        return Law{0.0, pending_->gain, -1.0};
      }
    } else {
      for (const EventPoint& p : pending_->points) {
        const double dist = Modulus(n0.s - p.s);
        if (dist == 0.0 || dist > p.reach) continue;
        const double w = Modulus(p.c) * std::abs(pending_->gain - n0.gain);
        const double expect = p.mu == 1 ? w : (p.mu == 2 ? std::sqrt(w) : std::pow(w, 1.0 / p.mu));
        if (expect >= 0.5 * dist && expect <= 2.0 * dist) {
          return Law{p.s, pending_->gain, 1.0 / p.mu};
        }
      }
    }
  }
  // Back from infinity (deg N = deg D): the escape law while |s| is large.
  if (b.pole < 0 && escape_gain_ != 0.0 && Modulus(n0.s) >= 0.1 * escape_radius_) {
    const double rest = Modulus(n0.s) / (0.05 * escape_radius_);
    *leap_mag =
        std::min(mag_target, std::abs(escape_gain_) + (mag0 - std::abs(escape_gain_)) * rest);
    if (*leap_mag > mag0 * (1.0 + 1e-12)) return Law{0.0, escape_gain_, -1.0};
    *leap_mag = mag_target;
  }
  // At the end: next to a zero, or on an asymptote, beyond every finite branch point.
  if (mag0 >= 2.0 * conv_hi_) {
    for (const Factor& z : loop_.fnum.factors) {
      if (Modulus(n0.s - z.root) <= set_.end * loop_.scale) {
        return Law{z.root, 0.0, -1.0 / z.multiplicity};
      }
    }
    if (OnAsymptote(n0.s, mag0)) {
      return Law{*asym_.centroid, 0.0, 1.0 / (loop_.n - loop_.m)};
    }
  }
  return std::nullopt;
}

void Tracer::Advance(Branch& b, double t_target, double mag_target) {
  while (b.active && b.Last().t < t_target) {
    if (Spend(1, b.Last().gain)) {
      b.active = false;
      break;
    }
    if (static_cast<int>(b.nodes.size()) >= set_.max_points) {
      Note("a branch reached the limit of " + std::to_string(set_.max_points) +
           " points at K = " + locus::Format(b.Last().gain) + " and was stopped there");
      b.active = false;
      break;
    }
    // A reference: b.nodes grows only where this iteration ends.
    const Node& n0 = b.Last();
    const double scale = loop_.LocalScale(n0.s);
    double factor = 0.25;
    if (b.nodes.size() - 1 != b.law_failed_at) {
      double leap_mag = mag_target;
      if (const std::optional<Law> law = ZoneLaw(b, mag_target, &leap_mag)) {
        // A rejected leap is retried shorter: halfway to the target in log |K - pivot|.
        bool done = false;
        for (int attempt = 0; attempt < kLawAttempts && !done; ++attempt) {
          const double t1 = leap_mag == mag_target ? t_target : std::log(leap_mag);
          const double gain1 = Gain(leap_mag);
          const Complex guess = law->Predict(n0.s, n0.gain, gain1);
          const double move = Modulus(guess - n0.s) + 1e-12 * scale;
          std::optional<Node> n1;
          if (!LeapRejected(n0, guess, b.tighten, &factor))
            n1 = Correct(guess, t1, gain1, n0.real, move);
          if (n1 && Accept(n0, *n1, guess, t1 - n0.t, true, b.tighten, &factor)) {
            n1->law = *law;
            b.nodes.push_back(*n1);
            ++diag_->steps_accepted;
            done = true;
            break;
          }
          const double d0 = std::abs(n0.gain - law->pivot), d1 = std::abs(gain1 - law->pivot);
          const double mid = law->pivot + (gain1 > law->pivot ? 1.0 : -1.0) * std::sqrt(d0 * d1);
          leap_mag = std::abs(mid);
          if (!(leap_mag > std::abs(n0.gain) * (1.0 + 1e-9))) break;
        }
        if (done) continue;
        b.law_failed_at = b.nodes.size() - 1;
      }
    }
    double h = std::min(b.h, kMaxStep);
    double t1 = n0.t + h, mag1 = 0.0;
    const bool clipped = t1 >= t_target;
    if (clipped) {
      t1 = t_target;
      mag1 = mag_target;
      h = t1 - n0.t;
    } else {
      mag1 = std::exp(t1);
    }
    const double gain1 = Gain(mag1);
    const Complex guess = n0.s + h * n0.v + 0.5 * h * h * n0.a;
    const double move = 2.0 * Modulus(guess - n0.s) + 1e-12 * scale;
    std::optional<Node> n1 = Correct(guess, t1, gain1, n0.real, move);
    if (n1 && Accept(n0, *n1, guess, h, false, b.tighten, &factor)) {
      b.nodes.push_back(*n1);
      ++diag_->steps_accepted;
      // No growth on the step that follows a rejection (the rejected length is known to be
      // too long; growing again at once is what made steps alternate between rejected and
      // half as long).
      if (b.rejected) factor = std::min(factor, 1.0);
      b.rejected = false;
      if (!clipped || factor < 1.0) b.h = h * factor;
      continue;
    }
    ++diag_->steps_rejected;
    // Retried at the length the failed tests allow (their factor, at most 0.9), not halved: a
    // test missed by a few percent costs one retry, not a step of half the length.
    b.h = h * std::min(factor, 0.9);
    b.rejected = true;
    if (b.h < kMinStep) Stall(b, t_target, mag_target);
  }
}

void Tracer::Stall(Branch& b, double t_target, double mag_target) {
  // The step controller cannot continue: take the root of a full re-solve nearest the
  // prediction a short step on; the checkpoints decide whether that was another branch's root.
  const Node n0 = b.Last();
  if (++b.stalls > kMaxStalls) {
    Note("the tracer gave up on a branch at K = " + locus::Format(n0.gain) +
         ", s = " + locus::Format(n0.s) + " after " + std::to_string(kMaxStalls) + " stalls");
    b.active = false;
    b.abandoned = true;
    return;
  }
  Note("the tracer stalled at K = " + locus::Format(n0.gain) + ", s = " + locus::Format(n0.s) +
       "; the branch continues from the nearest root of a full re-solve");
  const double h = std::min(kStallStep, t_target - n0.t);
  const double t1 = n0.t + h;
  const double mag1 = h == t_target - n0.t ? mag_target : std::exp(t1);
  const Complex guess = n0.s + h * n0.v + 0.5 * h * h * n0.a;
  const std::vector<Complex> roots = Resolve(mag1);
  if (roots.empty()) {
    b.active = false;
    return;
  }
  Complex best = roots.front();
  for (Complex r : roots)
    if (std::abs(r - guess) < std::abs(best - guess)) best = r;
  const bool real = n0.real && best.imag() == 0.0;
  std::optional<Node> n1 = Correct(best, t1, Gain(mag1), real, 1e-6 * loop_.LocalScale(best));
  if (!n1) {
    const CharValue cv = EvaluateCharacteristic(loop_, best, Gain(mag1));
    n1 = MakeNode(best, t1, Gain(mag1), real, cv);
  }
  n1->jump = true;
  b.nodes.push_back(*n1);
  b.h = kStallStep;
}

void Tracer::WorkBoundReached(double gain) {
  diag_->complete = false;
  diag_->why_incomplete = "the trace reached its work bound of " + std::to_string(set_.max_work) +
                          " units (RootLocusOptions::max_work) at K = " + locus::Format(gain) +
                          "; the branches end where they were";
  Note(diag_->why_incomplete);
}

std::vector<Complex> Tracer::Resolve(double mag, bool multiple) {
  Spend(loop_.n, Gain(mag));
  const Polynomial c = loop_.den + Gain(mag) * loop_.num;
  if (c.Degree() <= 0) return {};
  if (multiple) {
    // At a breakaway gain: a multiple root, which no inclusion disc isolates.
    RootsOptions o;
    o.leading_trim = 0.0;
    return c.Roots(o).All();
  }
  return LocusRoots(c).All();
}

std::optional<Complex> Tracer::Locate(const Branch& b, double t, double mag,
                                      PointValue* value) const {
  const std::optional<Interpolant> ip = Interpolate(b, t, mag);
  if (!ip) return std::nullopt;
  if (ip->exact) return ip->s;
  const Node& n0 = *ip->n0;
  const Node& n1 = *ip->n1;
  const double move = Modulus(n1.s - n0.s) + 1e-12 * loop_.LocalScale(n0.s);
  CharValue cv;
  Complex resume;
  const Complex start = Refine(*ip, t, mag);  // closer than ip->s (root_locus_interpolant.cpp)
  if (const std::optional<Complex> s = PolishPoint(loop_, set_.residual, start, Gain(mag),
                                                   n0.real && n1.real, move, &cv, &resume)) {
    if (value) *value = {cv.d, cv.kn, cv.exponent, true};
    return s;
  }
  // The full iteration, from where PolishPoint stopped (within `move` of the guess as before).
  const double left = move - Modulus(resume - start);
  const std::optional<Node> n = Correct(resume, t, Gain(mag), n0.real && n1.real, left);
  if (!n) return std::nullopt;
  if (value) *value = corrected_;
  return n->s;
}

std::optional<Tracer::Interpolant> Tracer::Interpolate(const Branch& b, double t,
                                                       double mag) const {
  // The first node after t (nodes are in ascending t): binary search.
  const auto& nodes = b.nodes;
  const auto after =
      static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), t,
                                                [](double x, const Node& n) { return x < n.t; }) -
                               nodes.begin());
  return InterpolateFrom(b, after, t, mag);
}

std::optional<Tracer::Interpolant> Tracer::InterpolateFrom(const Branch& b, std::size_t after,
                                                           double t, double mag) const {
  // The last node at or before t that is not special: back from `after` over special nodes.
  const auto& nodes = b.nodes;
  std::size_t i = after;
  while (i > 0 && nodes[i - 1].special) --i;
  if (i == 0) return std::nullopt;
  --i;
  if (nodes[i].t == t) return Interpolant{nodes[i].s, true, &nodes[i], &nodes[i]};
  if (i + 1 >= nodes.size()) return std::nullopt;
  const Node& n0 = nodes[i];
  const Node& n1 = nodes[i + 1];
  if (n1.special || n1.jump) return std::nullopt;
  Complex guess;
  double law_u = std::numeric_limits<double>::quiet_NaN();
  if (n1.law) {
    // Law::Predict, its factor kept for Refine.
    const Law& law = *n1.law;
    const double x = (Gain(mag) - law.pivot) / (n0.gain - law.pivot);
    law_u =
        law.exponent == 1.0 ? x : (law.exponent == 0.5 ? std::sqrt(x) : std::pow(x, law.exponent));
    guess = law.centre + (n0.s - law.centre) * law_u;
  } else {
    const double h = n1.t - n0.t, tau = (t - n0.t) / h;
    const double tau2 = tau * tau, tau3 = tau2 * tau;
    guess = (2 * tau3 - 3 * tau2 + 1) * n0.s + (tau3 - 2 * tau2 + tau) * h * n0.v +
            (-2 * tau3 + 3 * tau2) * n1.s + (tau3 - tau2) * h * n1.v;
  }
  return Interpolant{guess, false, &n0, &n1, law_u};
}

}  // namespace locus::detail::trace
