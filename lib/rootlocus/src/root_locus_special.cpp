// Exact special points of the root locus: breakaway points, asymptotes, departure and arrival
// angles, crossings of a ray from the origin (the j omega axis, a damping-ratio line), for
// delay-free loops from real polynomials and for loops with delay from the phase condition.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/tolerances.hpp"
#include "root_locus_breakaway_roots.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// Is s (within a tiny tolerance) a pole or zero of the loop?
bool AtPoleOrZero(const LoopData& loop, Complex s) {
  const double tolerance = 1e-9 * loop.LocalScale(s);
  for (const Factored* f : {&loop.fden, &loop.fnum}) {
    for (const Factor& r : f->factors)
      if (ModulusAtMost(s - r.root, tolerance)) return true;
  }
  return false;
}

// The same doubles (the signs of zeros too).
bool SameDoubles(Complex a, Complex b) {
  return std::bit_cast<std::uint64_t>(a.real()) == std::bit_cast<std::uint64_t>(b.real()) &&
         std::bit_cast<std::uint64_t>(a.imag()) == std::bit_cast<std::uint64_t>(b.imag());
}

// IsMultipleRoot(loop, s) of a delay-free loop is true where the certificate's L at s (v) is at
// most kLocusMultipleRoot / 1000 of its bound of the terms' moduli: IsMultipleRoot forms the
// same sum L term by term (each term with a relative error of a few eps, as the certificate's: a
// conjugate pair's q = (s - r)(s - conj r) as accurately as the product of the two differences)
// and compares |L| with kLocusMultipleRoot times the sum S of the terms' moduli. The bound is at
// most 2 S (up to rounding: |Re x| + |Im x| <= sqrt(2) |x|, and a pair's 2|a| + |b| + |c| <=
// sqrt(2) (|s - r| + |s - conj r|)), so IsMultipleRoot's |L| is at most 2e-3 kLocusMultipleRoot S
// plus rounding errors of order deg eps S: true. Where this is false IsMultipleRoot decides.
bool IsSurelyMultipleRoot(const BreakawayRootValue* v) {
  return v && std::isfinite(v->abs_sum) &&
         Modulus(v->l) <= 1e-3 * tol::kLocusMultipleRoot * v->abs_sum;
}

RootsOptions NoTrim() {
  RootsOptions o;
  o.leading_trim = 0.0;
  return o;
}

// Newton on a real polynomial at a real point, kept only while |p| decreases (dp = p'). Each
// iteration evaluates p once: the value at the point kept is the one its step was tested with.
double PolishReal(const Polynomial& p, const Polynomial& dp, double x) {
  double px = p.Evaluate(x);
  for (int it = 0; it < 6 && std::abs(px) > 0.0; ++it) {
    const double d = dp.Evaluate(x);
    if (d == 0.0) break;
    const double next = x - px / d;
    const double pn = p.Evaluate(next);
    if (!(std::abs(pn) < std::abs(px))) break;
    x = next;
    px = pn;
  }
  return x;
}

// sin(j psi) with exact values on the j omega axis (psi = pi/2).
double SinMultiple(int j, double psi, bool jw_axis) {
  if (jw_axis) {
    const int r = ((j % 4) + 4) % 4;
    return r == 1 ? 1.0 : (r == 3 ? -1.0 : 0.0);
  }
  return std::sin(j * psi);
}

// Continuous angle of (r e^(j psi) - x) as r > 0 moves along the ray: psi + atan2(-b, r - a)
// with x e^(-j psi) = a + j b (b != 0 keeps it continuous; b == 0, a > 0 is a break point).
struct RayFactor {
  double a = 0.0;
  double b = 0.0;
  double weight = 0.0;  // +multiplicity for zeros, -multiplicity for poles
};

struct RayPhase {
  std::vector<RayFactor> factors;
  double offset = 0.0;      // arg of the lead ratio + psi (q times)
  double delay_rate = 0.0;  // T sin psi
  double cos_psi = 0.0;
  double log_lead = 0.0;
  double delay_s = 0.0;
  double Phase(double r) const {
    double phi = offset - delay_rate * r;
    for (const RayFactor& f : factors) phi += f.weight * std::atan2(-f.b, r - f.a);
    return phi;
  }
  // Upper bound of the total variation of the phase over [r0, r1].
  double Variation(double r0, double r1) const {
    double v = delay_rate * (r1 - r0);
    for (const RayFactor& f : factors)
      v += std::abs(f.weight) * std::abs(std::atan2(-f.b, r1 - f.a) - std::atan2(-f.b, r0 - f.a));
    return v;
  }
  double LogMagnitude(double r) const {
    double lm = log_lead - delay_s * r * cos_psi;
    for (const RayFactor& f : factors)
      lm += f.weight * 0.5 * std::log((r - f.a) * (r - f.a) + f.b * f.b);
    return lm;
  }
};

RayPhase MakeRayPhase(const LoopData& loop, double psi, bool jw_axis) {
  RayPhase ph;
  const Complex rot = jw_axis ? Complex(0.0, -1.0) : std::polar(1.0, -psi);
  auto add = [&](const Factored& f, double sign) {
    for (const Factor& r : f.factors) {
      const Complex w = jw_axis ? Complex(r.root.imag(), -r.root.real()) : r.root * rot;
      ph.factors.push_back({w.real(), w.imag(), sign * r.multiplicity});
    }
  };
  add(loop.fnum, 1.0);
  add(loop.fden, -1.0);
  const double lead = loop.fnum.lead / loop.fden.lead;
  ph.offset = (lead < 0.0 ? kPi : 0.0) + psi * (loop.m - loop.n);
  ph.delay_rate = loop.delay_s * (jw_axis ? 1.0 : std::sin(psi));
  ph.cos_psi = jw_axis ? 0.0 : std::cos(psi);
  ph.log_lead = std::log(std::abs(lead));
  ph.delay_s = loop.delay_s;
  return ph;
}

// With D(jw) = De(u) + j w Do(u), u = w^2 (De = sum d_2k (-u)^k, Do = sum d_2k+1 (-u)^k) and N
// likewise: -Re(D conj N) / |N|^2 = -(De Ne + u Do No) / (Ne^2 + u No^2), in long double.
long double JwGainInU(const LoopData& loop, double u) {
  auto parts = [&](const Polynomial& p, long double* even, long double* odd) {
    long double e = 0.0L, o = 0.0L;
    const long double mu = -static_cast<long double>(u);
    const std::vector<double>& a = p.Ascending();
    const int n = p.Degree();  // -1 for the zero polynomial: both parts 0
    for (int k = n / 2; n >= 0 && k >= 0; --k) e = e * mu + a[static_cast<std::size_t>(2 * k)];
    for (int k = (n - 1) / 2; n >= 1 && k >= 0; --k)
      o = o * mu + a[static_cast<std::size_t>(2 * k + 1)];
    *even = e;
    *odd = o;
  };
  long double de, dodd, ne, nodd;
  parts(loop.den, &de, &dodd);
  parts(loop.num, &ne, &nodd);
  const long double uu = u;
  return -(de * ne + uu * dodd * nodd) / (ne * ne + uu * nodd * nodd);
}

}  // namespace

std::vector<BreakawayCandidate> FindBreakawayCandidates(const LoopData& loop) {
  std::vector<BreakawayCandidate> out;
  if (loop.n <= 0) return out;
  Polynomial b = loop.num * loop.den.Derivative() - loop.num.Derivative() * loop.den;
  if (loop.delay_s > 0.0) b = b + loop.delay_s * (loop.num * loop.den);
  if (b.Degree() <= 0) return out;
  // Roots of N D' - N' D, with the members of a multiple root that the eigenvalues left apart
  // merged back (their multiplicities add). source[k]: the certified root merged[k] is (-1: none
  // or a merged one).
  std::vector<Root> roots;
  std::optional<BreakawayRoots> certified = CertifiedBreakawayRootValues(loop, b);
  if (certified) {
    roots.reserve(certified->roots.size());
    for (Complex r : certified->roots) roots.push_back({r, 1, 0.0, false});
  } else {
    roots = b.Roots(NoTrim()).roots;
  }
  std::vector<Root> merged;
  std::vector<int> source;
  merged.reserve(roots.size());
  if (certified) source.reserve(roots.size());
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const Root& r = roots[k];
    bool joined = false;
    for (std::size_t i = 0; i < merged.size(); ++i) {
      Root& m = merged[i];
      if (ModulusAtMost(m.value - r.value, tol::kRootCluster * loop.LocalScale(m.value)) &&
          IsMultipleRoot(loop, 0.5 * (m.value + r.value))) {
        const double wm = m.multiplicity, wr = r.multiplicity;
        m.value = (wm * m.value + wr * r.value) / (wm + wr);
        m.multiplicity += r.multiplicity;
        if (certified) source[i] = -1;
        joined = true;
        break;
      }
    }
    if (!joined) {
      merged.push_back(r);
      if (certified) source.push_back(static_cast<int>(k));
    }
  }
  out.reserve(merged.size());
  for (std::size_t k = 0; k < merged.size(); ++k) {
    const Root& r = merged[k];
    BreakawayCandidate c;
    c.s = r.value;
    if (std::abs(c.s.imag()) <= tol::kRealRoot * std::abs(c.s) ||
        (r.multiplicity > 1 && std::abs(c.s.imag()) <= tol::kRootCluster * std::abs(c.s) &&
         IsMultipleRoot(loop, c.s.real()))) {
      c.s = c.s.real();
    }
    c.multiplicity = r.multiplicity;
    c.at_pole_or_zero = AtPoleOrZero(loop, c.s);
    // At a certified root kept as it is, D(s), N(s) and L(s) from its certificate (the same
    // doubles as Factored::Value's D and N: GainAt's gain -D/N of a delay-free loop).
    const BreakawayRootValue* v = nullptr;
    if (certified && source[k] >= 0) {
      const std::size_t i = static_cast<std::size_t>(source[k]);
      if (certified->values[i].known && SameDoubles(c.s, certified->roots[i]))
        v = &certified->values[i];
    }
    if (c.at_pole_or_zero) {
      c.gain = Complex(0.0);
    } else if (v) {
      c.gain = v->n.mantissa == 0.0 ? Complex(std::numeric_limits<double>::infinity(), 0.0)
                                    : -v->d.Ratio(v->n);
    } else {
      c.gain = loop.GainAt(c.s);
    }
    c.multiple_root = !c.at_pole_or_zero && (IsSurelyMultipleRoot(v) || IsMultipleRoot(loop, c.s));
    out.push_back(c);
  }
  return out;
}

std::vector<BreakawayPoint> FindBreakaways(const LoopData& loop,
                                           const std::vector<BreakawayCandidate>& candidates,
                                           const GainRange& range, double real_gain_tolerance) {
  std::vector<BreakawayPoint> out;
  for (const BreakawayCandidate& c : candidates) {
    const Complex k = c.gain;
    if (c.at_pole_or_zero || !c.multiple_root) continue;
    if (!std::isfinite(k.real()) || k == 0.0) continue;
    if (std::abs(k.imag()) > real_gain_tolerance * std::abs(k)) continue;
    if (k.real() * loop.sign <= 0.0) continue;
    if (!range.Contains(std::abs(k.real()))) continue;
    out.push_back({c.s, k.real(), c.multiplicity + 1});
  }
  std::sort(out.begin(), out.end(), [](const BreakawayPoint& x, const BreakawayPoint& y) {
    if (std::abs(x.gain) != std::abs(y.gain)) return std::abs(x.gain) < std::abs(y.gain);
    if (x.s.real() != y.s.real()) return x.s.real() > y.s.real();
    return x.s.imag() > y.s.imag();
  });
  return out;
}

LocusAsymptotes FindAsymptotes(const LoopData& loop) {
  LocusAsymptotes out;
  const int q = loop.n - loop.m;
  if (loop.delay_s > 0.0 || q <= 0) return out;
  const double sum_p = -loop.den[loop.n - 1] / loop.den[loop.n];
  const double sum_z = loop.m >= 1 ? -loop.num[loop.m - 1] / loop.num[loop.m] : 0.0;
  out.centroid = (sum_p - sum_z) / q;
  // s^q ~ -K lead(N)/lead(D): the angle of -sign(K) sign(lead ratio), divided by q.
  const double lead_sign = (loop.fnum.lead / loop.fden.lead) > 0.0 ? 1.0 : -1.0;
  const double base = (-loop.sign * lead_sign) > 0.0 ? 0.0 : 180.0;
  for (int k = 0; k < q; ++k) out.angles_deg.push_back(NormalizeDeg((base + 360.0 * k) / q));
  std::sort(out.angles_deg.begin(), out.angles_deg.end());
  return out;
}

std::vector<DepartureAngle> FindDepartures(const LoopData& loop) {
  std::vector<DepartureAngle> out;
  const auto& f = loop.fden.factors;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Complex p = f[i].root;
    const int mu = f[i].multiplicity;
    if (p.imag() == 0.0 && mu < 2) continue;
    // (s - p)^mu ~ -K N(p) e^(-pT) / D_1(p)
    const ScaledComplex d1 = loop.fden.ValueWithout(p, i);
    const ScaledComplex nv = loop.fnum.Value(p);
    if (nv.mantissa == 0.0) continue;
    const double phi = std::arg(-loop.sign * nv.mantissa / d1.mantissa) - p.imag() * loop.delay_s;
    for (int l = 0; l < mu; ++l) {
      out.push_back({p, NormalizeDeg((phi + 2.0 * kPi * l) / mu * 180.0 / kPi), mu});
    }
  }
  return out;
}

std::vector<ArrivalAngle> FindArrivals(const LoopData& loop) {
  std::vector<ArrivalAngle> out;
  const auto& f = loop.fnum.factors;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Complex z = f[i].root;
    const int mu = f[i].multiplicity;
    if (z.imag() == 0.0 && mu < 2) continue;
    // (s - z)^mu ~ -D(z) e^(zT) / (K N_1(z)); arg(1/K) = arg(K).
    const ScaledComplex n1 = loop.fnum.ValueWithout(z, i);
    const ScaledComplex dv = loop.fden.Value(z);
    const double phi = std::arg(-loop.sign * dv.mantissa / n1.mantissa) + z.imag() * loop.delay_s;
    for (int l = 0; l < mu; ++l) {
      out.push_back({z, NormalizeDeg((phi + 2.0 * kPi * l) / mu * 180.0 / kPi), mu});
    }
  }
  return out;
}

std::vector<DampingPoint> RationalRayCrossings(const LoopData& loop, double psi,
                                               const GainRange& range, bool jw_axis) {
  std::vector<DampingPoint> out;
  // Im(D(s) conj N(s)), s = r e^(j psi): sum_{k,l} d_k n_l r^(k+l) sin((k - l) psi). On the
  // j omega axis only odd powers occur: p = w Q(w^2), solved in u = w^2 at half the degree. Q is
  // formed directly from the pairs with k - l odd, in the same order as in the full sum: the
  // pairs left out have sin((k - l) pi/2) = 0 and fall on the even powers only, so Q is the odd
  // part of p exactly (the same coefficients, hence the same roots and checks below).
  const std::vector<double>& den = loop.den.Ascending();
  const std::vector<double>& num = loop.num.Ascending();
  const int nd = std::min(loop.n, loop.den.Degree()), nn = std::min(loop.m, loop.num.Degree());
  std::vector<double> c(static_cast<std::size_t>(loop.n + loop.m + 1), 0.0);
  for (int k = 0; k <= nd; ++k) {
    for (int l = jw_axis ? ((k + 1) & 1) : 0; l <= nn; l += jw_axis ? 2 : 1) {
      c[static_cast<std::size_t>(k + l)] += den[static_cast<std::size_t>(k)] *
                                            num[static_cast<std::size_t>(l)] *
                                            SinMultiple(k - l, psi, jw_axis);
    }
  }
  Polynomial q;
  if (jw_axis) {
    std::vector<double> odd;
    odd.reserve(c.size() / 2);
    for (std::size_t j = 1; j < c.size(); j += 2) odd.push_back(c[j]);
    q = Polynomial::FromAscending(std::move(odd));
  } else {
    q = Polynomial::FromAscending(std::move(c));
  }
  if (q.Degree() <= 0) return out;
  const Polynomial dq = q.Derivative();
  // Companion eigenvalues: Q is often ill-conditioned (crossings crowded near lightly damped
  // poles), where inclusion discs cannot separate its complex roots; only the real positive
  // ones are kept, polished below.
  const RootsResult roots = q.Roots(NoTrim());
  const double zeta = jw_axis ? 0.0 : -std::cos(psi);
  for (const Root& root : roots.roots) {
    const Complex r = root.value;
    if (!(r.real() > 0.0)) continue;
    if (std::abs(r.imag()) > tol::kRealRoot * std::abs(r) &&
        !(root.multiplicity > 1 && std::abs(r.imag()) <= 1e-6 * std::abs(r))) {
      continue;
    }
    // Polished in the variable it was solved in; sqrt is correctly rounded (a further Newton step
    // in w would only wander by an ulp on rounding noise).
    double rr = r.real();
    if (root.multiplicity == 1) rr = PolishReal(q, dq, rr);
    const double u = rr;
    if (jw_axis) rr = std::sqrt(rr);
    const Complex s = jw_axis ? Complex(0.0, rr) : std::polar(rr, psi);
    if (AtPoleOrZero(loop, s)) continue;
    Complex k = loop.GainAt(s);
    if (!std::isfinite(k.real()) || k == 0.0) continue;
    // K is real by construction; a large imaginary part means the root was not refined enough.
    if (std::abs(k.imag()) > 1e-6 * std::abs(k)) continue;
    if (jw_axis) {
      // On the axis K = -Re(D conj N) / |N|^2 is a real function of u = w^2, exact at the
      // root u itself (no rounding of w): kept when it agrees with the factored value.
      const long double ku = JwGainInU(loop, u);
      if (std::abs(static_cast<double>(ku) - k.real()) <= 1e-10 * std::abs(k.real())) {
        k = static_cast<double>(ku);
      }
    }
    if (k.real() * loop.sign <= 0.0 || !range.Contains(std::abs(k.real()))) continue;
    out.push_back({s, k.real(), rr, zeta});
  }
  std::sort(out.begin(), out.end(), [](const DampingPoint& x, const DampingPoint& y) {
    return x.omega_n_rad_s < y.omega_n_rad_s;
  });
  return out;
}

std::vector<DampingPoint> DelayRayCrossings(const LoopData& loop, double psi,
                                            const GainRange& range, int cap, bool* more) {
  std::vector<DampingPoint> out;
  *more = false;
  const bool jw_axis = psi == kPi / 2;
  const RayPhase ph = MakeRayPhase(loop, psi, jw_axis);
  const double zeta = jw_axis ? 0.0 : -std::cos(psi);
  LOCUS_ASSERT(ph.delay_rate > 0.0, "DelayRayCrossings needs a delay and a ray off the real axis");
  // Break points: poles and zeros on the ray itself (the phase jumps by pi there).
  std::vector<double> breaks;
  double r_root = 0.0;
  for (const RayFactor& f : ph.factors) {
    r_root = std::max(r_root, std::hypot(f.a, f.b));
    if (f.b == 0.0 && f.a > 0.0) breaks.push_back(f.a);
  }
  std::sort(breaks.begin(), breaks.end());
  // Upper end of the scan: for a finite gain_max on the j omega axis with q >= 1, beyond r_max
  // |G| <= |lead| 1.5^m 2^n r^-q < 1/gain_max; otherwise stop after the cap or at r_hard.
  const int q = loop.n - loop.m;
  double r_max = std::numeric_limits<double>::infinity();
  const double r_a = 2.0 * r_root;
  if (range.max > 0.0 && q >= 1 && ph.cos_psi >= 0.0) {
    const double bound = std::exp(ph.log_lead) * std::pow(1.5, loop.m) * std::pow(2.0, loop.n);
    r_max = std::max(r_a, std::pow(bound * range.max, 1.0 / q));
  }
  const double r_hard = r_a + loop.scale + 2.0 * kPi * (4.0 * cap + 8.0) / ph.delay_rate;
  const double base = loop.sign > 0.0 ? kPi : 0.0;  // arg G = pi (K > 0) or 0 (K < 0), mod 2 pi
  const double r_end = std::min(r_max, r_hard);
  double r = 1e-9 * loop.scale_floor;
  double phi_r = ph.Phase(r);
  double dr = std::min(tol::kLocusPhaseStep / ph.delay_rate, 0.01 * loop.scale_floor);
  std::size_t next_break = 0;
  while (r < r_end) {
    while (next_break < breaks.size() && breaks[next_break] <= r) ++next_break;
    double r1 = std::min(r + dr, r_end);
    bool at_break = false;
    if (next_break < breaks.size() && r1 >= breaks[next_break]) {
      r1 = breaks[next_break] * (1.0 - 1e-12);
      at_break = true;
    }
    if (ph.Variation(r, r1) > tol::kLocusPhaseStep && r1 - r > 1e-15 * r1) {
      dr = 0.5 * (r1 - r);
      continue;
    }
    const double phi1 = ph.Phase(r1);
    const double lo = std::min(phi_r, phi1), hi = std::max(phi_r, phi1);
    for (double l = std::ceil((lo - base) / (2 * kPi)); base + 2 * kPi * l <= hi; l += 1.0) {
      const double level = base + 2 * kPi * l;
      double fa = phi_r - level;
      const double fb = phi1 - level;
      if (fa == 0.0) continue;  // found at the end of the previous interval
      double a = r, b = r1;
      if (fb == 0.0) {
        a = r1;
      } else if ((fa > 0.0) == (fb > 0.0)) {
        continue;
      }
      for (int it = 0; it < 200 && b > a; ++it) {
        const double mid = 0.5 * (a + b);
        if (mid <= a || mid >= b) break;
        const double fm = ph.Phase(mid) - level;
        if ((fm > 0.0) == (fa > 0.0)) {
          a = mid;
          fa = fm;
        } else {
          b = mid;
        }
      }
      const double root = 0.5 * (a + b);
      if (std::abs(ph.Phase(root) - level) > 1e-8) continue;  // a jump, not a crossing
      const double k = loop.sign * std::exp(-ph.LogMagnitude(root));
      if (!std::isfinite(k) || k == 0.0 || !range.Contains(std::abs(k))) continue;
      if (static_cast<int>(out.size()) >= cap) {
        *more = true;
        return out;
      }
      const Complex s = jw_axis ? Complex(0.0, root) : std::polar(root, psi);
      out.push_back({s, k, root, zeta});
    }
    if (at_break) {
      r = breaks[next_break] * (1.0 + 1e-12);
      phi_r = ph.Phase(r);
      ++next_break;
    } else {
      r = r1;
      phi_r = phi1;
    }
    dr = std::min(2.0 * dr, tol::kLocusPhaseStep / ph.delay_rate);
  }
  if (r_end == r_hard && r_max > r_hard) *more = true;
  return out;
}

std::optional<double> OriginCrossingGain(const LoopData& loop, const GainRange& range) {
  const double d0 = loop.den[0], n0 = loop.num[0];
  if (d0 == 0.0 || n0 == 0.0) return std::nullopt;
  const double k = -d0 / n0;
  if (k * loop.sign <= 0.0 || !range.Contains(std::abs(k))) return std::nullopt;
  return k;
}

}  // namespace locus::detail
