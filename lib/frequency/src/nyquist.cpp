#include "nyquist.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "locus/core/format.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::detail {

using namespace std::string_view_literals;  // append("..."sv): no strlen

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool IsLevel(int quarter_turns) {
  return ((quarter_turns % 4) + 4) % 4 == 2;
}

// std::to_string(v) appended to *s (without the temporary).
void AppendInt(std::string* s, int v) {
  char buf[16];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  s->append(buf, r.ptr);
}

// Integers l == 2 (mod 4) with a < l < b.
int LevelsStrictlyBetween(int a, int b) {
  int n = 0;
  for (int l = a + 1; l < b; ++l) n += IsLevel(l) ? 1 : 0;
  return n;
}

// L = k / s^m: the closed-loop poles are the m-th roots of -k, known in closed form.
NyquistCount Monomial(const LoopFactors& f) {
  NyquistCount out;
  out.applied = true;
  const int m = -f.OriginOrder();
  const double radius = std::pow(std::abs(f.gain), 1.0 / m);
  const double base = f.gain > 0.0 ? kPi : 0.0;  // arg(-k)
  int rhp = 0;
  int axis = 0;
  for (int j = 0; j < m; ++j) {
    const double re = radius * std::cos((base + kTwoPi * j) / m);
    if (std::abs(re) <= tol::kClosedLoopAxisPole * std::max(radius, 1.0)) {
      ++axis;
    } else if (re > 0.0) {
      ++rhp;
    }
  }
  out.closed_loop_rhp_poles = rhp;
  out.clockwise_encirclements = rhp;  // P = 0: the poles at s = 0 are indented around
  out.detail = "L = k/s^" + std::to_string(m) +
               ": arg L is constant, so the closed-loop poles are taken in closed form as the " +
               std::to_string(m) + "th roots of -k";
  if (axis > 0) {
    out.stable = false;
    out.reason = std::to_string(axis) + " closed-loop pole(s) on the j omega axis (marginal)";
  } else {
    out.stable = rhp == 0;
    if (rhp > 0) out.reason = std::to_string(rhp) + " closed-loop pole(s) in the right half-plane";
  }
  return out;
}

}  // namespace

double RayFreeBelow(const LowTail& low) {
  double below = 0.0;
  if (low.gain_certified && low.gain_side < 0) below = low.gain_eps_rad_s;
  if (low.phase_certified) below = std::max(below, low.phase_eps_rad_s);
  return below;
}

double RayFreeAbove(const LoopFactors& f, const HighTail& high) {
  double above = kInf;
  if (high.gain_certified && high.gain_side < 0) above = high.gain_w_rad_s;
  if (f.delay_s == 0.0 && high.phase_certified) above = std::min(above, high.phase_w_rad_s);
  return above;
}

NyquistCount CountEncirclements(const NyquistInput& in) {
  const LoopFactors& f = *in.factors;
  NyquistCount out;
  out.open_loop_rhp_poles = f.rhp_poles;
  const double boundary = tol::kStabilityBoundary;
  auto undecided = [&](const std::string& why) {
    out.applied = true;
    out.stable.reset();
    out.clockwise_encirclements.reset();
    out.closed_loop_rhp_poles.reset();
    out.reason = why;
    return out;
  };
  if (f.zero_loop) {
    out.applied = true;
    out.clockwise_encirclements = 0;
    out.closed_loop_rhp_poles = f.rhp_poles;
    out.detail = "L = 0: the closed loop has the open-loop poles";
    out.stable = f.rhp_poles == 0 && f.axis_poles == 0;
    if (!*out.stable) out.reason = "the open loop is not stable";
    return out;
  }
  if (f.RelativeDegree() < 0) {
    out.reason =
        "improper loop (more zeros than poles): the Nyquist contour's large arc is "
        "not bounded; the criterion is not applied";
    return out;
  }
  const double lnk = f.log_abs_gain;
  if (f.delay_s > 0.0 && f.RelativeDegree() == 0) {
    if (lnk >= -boundary) {
      out.applied = true;
      out.stable = false;
      out.reason =
          lnk > boundary
              ? "biproper loop with delay and |L(j inf)| = " + locus::Format(std::abs(f.gain)) +
                    " > 1: a neutral delay system with infinitely many closed-loop poles "
                    "in the right half-plane (Re s -> ln|k|/T = " +
                    locus::Format(lnk / f.delay_s) + ")"
              : "biproper loop with delay and |L(j inf)| = 1: infinitely many closed-loop "
                "poles approach the j omega axis (not asymptotically stable)";
      return out;
    }
  }
  if (f.IsStatic()) {
    out.applied = true;
    out.detail = "static loop L = " + locus::Format(f.gain) + ": no dynamics";
    out.clockwise_encirclements = 0;
    out.closed_loop_rhp_poles = 0;
    if (std::abs(f.gain + 1.0) <= boundary) return undecided("1 + L = 0 identically");
    out.stable = true;
    return out;
  }
  if (f.terms.empty() && f.delay_s == 0.0 && f.OriginOrder() < 0) return Monomial(f);

  const double below = RayFreeBelow(in.low);
  const double above = RayFreeAbove(f, in.high);
  if (!(below > 0.0) || in.lo_rad_s > below * (1.0 + 1e-12)) {
    return undecided("crossings of the negative real axis beyond -1 below " +
                     locus::Format(in.lo_rad_s) + " rad/s could not be excluded");
  }
  if (!std::isfinite(above) || in.hi_rad_s < above * (1.0 - 1e-12)) {
    return undecided("crossings of the negative real axis beyond -1 above " +
                     locus::Format(in.hi_rad_s) + " rad/s could not be excluded");
  }
  if (!in.search_incomplete.empty()) return undecided(in.search_incomplete);
  if (!in.phase_on_level.empty()) {
    return undecided("arg L = -180 deg identically on [" +
                     locus::Format(in.phase_on_level[0].first) + ", " +
                     locus::Format(in.phase_on_level[0].second) + "] rad/s");
  }

  int ccw = 0;
  // The detail, "P = <P>" and the count's terms, each "; <term>", built in place; an undecided
  // count below has none (count_undecided).
  std::string& parts = out.detail;
  parts.reserve(320);
  parts.append("P = "sv);
  AppendInt(&parts, f.rhp_poles);
  auto count_undecided = [&](const std::string& why) {
    out.detail.clear();
    return undecided(why);
  };
  std::vector<std::string> marginal;
  int interior = 0;
  int tangent = 0;
  for (const Crossing& c : in.phase) {
    if (std::abs(c.log_magnitude) <= boundary) {
      marginal.push_back("L(j w) passes through -1 at w = " + locus::Format(c.omega_rad_s) +
                         " rad/s");
    } else if (c.log_magnitude > 0.0) {
      if (c.direction == 0) ++tangent;
      interior += c.direction;
    }
  }
  ccw += 2 * interior;
  parts.append("; interior crossings of (-inf,-1): net "sv);
  AppendInt(&parts, interior);
  parts.append(" counterclockwise (x2 for w < 0)"sv);
  if (tangent > 0) {
    parts.append("; "sv);
    AppendInt(&parts, tangent);
    parts.append(" tangent touch(es) of the negative real axis"sv);
  }
  int arcs = 0;
  for (const AxisMode& m : f.axis_modes) {
    if (m.poles <= 0) continue;
    const double below_phase = RootPhase(f, m.omega_rad_s, -1);
    const double above_phase = RootPhase(f, m.omega_rad_s, 1);
    const double kmin = std::ceil((above_phase + kPi) / kTwoPi);
    const double kmax = std::floor((below_phase + kPi) / kTwoPi);
    for (double k = kmin; k <= kmax; k += 1.0) {
      const double level = -kPi + kTwoPi * k;
      if (std::abs(level - above_phase) <= 1e-9 || std::abs(level - below_phase) <= 1e-9) {
        return count_undecided("the phase is -180 deg at the edge of the j omega axis pole at " +
                               locus::Format(m.omega_rad_s) + " rad/s");
      }
      ++arcs;
    }
  }
  if (arcs > 0) {
    ccw -= 2 * arcs;
    parts.append("; indentation arcs at j omega axis poles: "sv);
    AppendInt(&parts, arcs);
    parts.append(" clockwise crossing(s) (x2)"sv);
  }
  const int q0 = f.DcQuarterTurns();
  const int sigma0 = in.low.phase_side;
  if (f.OriginOrder() < 0) {
    const int m0 = -f.OriginOrder();
    int n = LevelsStrictlyBetween(q0, q0 + 2 * m0);
    const int ends = (IsLevel(q0) ? 1 : 0) + (IsLevel(q0 + 2 * m0) ? 1 : 0);
    if (ends > 0) {
      if (!in.low.phase_certified || sigma0 == 0) {
        return count_undecided(
            "arg L tends to -180 deg as w -> 0 and the side it approaches from is "
            "not certified");
      }
      if (sigma0 < 0) n += ends;
    }
    if (n > 0) {
      ccw -= n;
      parts.append("; indentation arc at the "sv);
      AppendInt(&parts, m0);
      parts.append(" pole(s) at s = 0: "sv);
      AppendInt(&parts, n);
      parts.append(" clockwise crossing(s)"sv);
    }
  } else if (f.OriginOrder() == 0 && IsLevel(q0)) {
    if (std::abs(in.reduced_dc_log_gain) <= boundary) {
      marginal.push_back("L(0) = -1: a closed-loop pole at s = 0");
    } else if (in.reduced_dc_log_gain > 0.0) {
      if (!in.low.phase_certified || sigma0 == 0) {
        return count_undecided(
            "L(0) < -1 and the side arg L leaves -180 deg from is not certified");
      }
      ccw += sigma0;
      parts.append("; crossing at w = 0 (L(0) < -1): "sv).append(sigma0 > 0 ? "+1" : "-1");
    }
  }
  if (f.delay_s == 0.0 && f.RelativeDegree() == 0 && IsLevel(f.HfQuarterTurns())) {
    if (std::abs(lnk) <= boundary) {
      return count_undecided("L(j inf) = -1: the closed loop is improper");
    }
    if (lnk > 0.0) {
      if (!in.high.phase_certified || in.high.phase_side == 0) {
        return count_undecided(
            "L(inf) < -1 and the side arg L approaches -180 deg from is not "
            "certified");
      }
      ccw -= in.high.phase_side;
      parts.append("; crossing at w = inf (L(inf) < -1): "sv)
          .append(in.high.phase_side > 0 ? "-1" : "+1");
    }
  }
  out.applied = true;
  out.clockwise_encirclements = -ccw;
  out.closed_loop_rhp_poles = f.rhp_poles - ccw;
  std::string& detail = out.detail;
  detail.append("; N = "sv);
  AppendInt(&detail, -ccw);
  detail.append(" clockwise; Z = N + P = "sv);
  AppendInt(&detail, f.rhp_poles - ccw);
  if (f.rhp_poles - ccw < 0) {
    return undecided("inconsistent count (Z < 0): " + out.detail);
  }
  if (!marginal.empty()) {
    out.stable = false;
    out.reason = marginal.front() + " (marginal)";
    return out;
  }
  if (!f.hidden_axis_modes_rad_s.empty()) {
    out.stable = false;
    out.reason = "a pole/zero pair on the j omega axis at " +
                 locus::Format(f.hidden_axis_modes_rad_s.front()) +
                 " rad/s cancels in L but stays a closed-loop pole (marginal)";
    return out;
  }
  const int z = f.rhp_poles - ccw;
  out.stable = z == 0;
  if (!*out.stable) out.reason = std::to_string(z) + " closed-loop pole(s) in the right half-plane";
  return out;
}

}  // namespace locus::detail
