#include "loop_factors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "locus/core/detail/vector_math.hpp"
#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::detail {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

int Mod4(int q) {
  return ((q % 4) + 4) % 4;
}

// Distance in quarter turns from q to the nearest level (q == 2 mod 4).
int QuarterTurnsToLevel(int q) {
  const int m = Mod4(q);
  return m == 2 ? 0 : (m == 0 ? 2 : 1);
}

void AddRoots(const Polynomial& p, double sign, LoopFactors* f, int* origin) {
  if (p.Degree() <= 0) return;
  RootsOptions options;
  options.leading_trim = 0.0;  // keep every root: the response is evaluated on all coefficients
  const RootsResult result = p.Roots(options);
  if (!result.converged) {
    f->root_sum_error = std::numeric_limits<double>::infinity();
    f->roots_converged = false;
    if (!f->roots_message.empty()) f->roots_message += "; ";
    f->roots_message += (sign > 0 ? "zeros: " : "poles: ") + result.message;
  }
  for (const Root& root : result.roots) {
    if (root.value == Complex(0.0, 0.0)) {
      *origin += root.multiplicity;
      continue;
    }
    const double mod = Abs(root.value);
    RootTerm t;
    t.re = root.value.real();
    t.im = root.value.imag();
    t.sign = sign;
    // A root's relative error from its estimate; an m-fold root's copies each move by about the
    // m-th root of it (its centre is as accurate as a simple root: Root::forward_error_estimate).
    const double relative =
        std::max(root.backward_error, tol::kEps) / tol::kEps * root.forward_error_estimate;
    double error =
        (root.multiplicity > 1 ? std::pow(relative, 1.0 / root.multiplicity) : relative) * mod;
    if (std::abs(t.im) <= tol::kRealRoot * mod) {
      error += std::abs(t.im);
      t.im = 0.0;
    }
    if (std::abs(t.re) <= tol::kImaginaryAxisRoot * mod) t.re = 0.0;
    f->root_sum_error += t.re != 0.0 ? root.multiplicity * error / std::abs(t.re)
                                     : std::numeric_limits<double>::infinity();
    // Right-half-plane branches: conjugate members opposite (the pair's phase is 0 at w = 0);
    // a real zero starts at -180 deg, a real pole at +180 deg, so K(1 - s)/s starts at -90 deg
    // and 1/(s - 1) at -180 deg (MATLAB's bode shows these branches).
    if (t.re > 0.0) t.branch = t.im > 0.0 ? kPi : (t.im < 0.0 ? -kPi : (sign > 0 ? -kPi : kPi));
    t.modulus = mod;
    for (int m = 0; m < root.multiplicity; ++m) f->terms.push_back(t);
  }
}

// Groups the axis roots (Re == 0) by location, snaps each group onto one frequency, cancels
// coincident pole/zero pairs and records the net modes.
void GroupAxisRoots(LoopFactors* f) {
  struct Group {
    double omega;
    int zeros = 0;
    int poles = 0;
  };
  std::vector<Group> groups;
  for (const RootTerm& t : f->terms) {
    if (t.re != 0.0 || t.im <= 0.0) continue;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return std::abs(g.omega - t.im) <= tol::kImaginaryAxisRoot * std::max(g.omega, t.im);
    });
    if (it == groups.end()) {
      groups.push_back({t.im});
      it = groups.end() - 1;
    }
    (t.sign > 0 ? it->zeros : it->poles) += 1;
  }
  for (RootTerm& t : f->terms) {
    if (t.re != 0.0 || t.im == 0.0) continue;
    for (const Group& g : groups) {
      if (std::abs(g.omega - std::abs(t.im)) <=
          tol::kImaginaryAxisRoot * std::max(g.omega, std::abs(t.im))) {
        t.im = std::copysign(g.omega, t.im);
      }
    }
  }
  for (const Group& g : groups) {
    const int cancel = std::min(g.zeros, g.poles);
    for (int c = 0; c < cancel; ++c) {
      f->hidden_axis_modes_rad_s.push_back(g.omega);
      // remove one zero and one pole at +j omega and at -j omega
      for (double side : {1.0, -1.0}) {
        for (double sign : {1.0, -1.0}) {
          auto it = std::find_if(f->terms.begin(), f->terms.end(), [&](const RootTerm& t) {
            return t.re == 0.0 && t.sign == sign && t.im == side * g.omega;
          });
          if (it != f->terms.end()) f->terms.erase(it);
        }
      }
    }
    if (g.zeros != g.poles) {
      f->axis_modes.push_back({g.omega, g.poles - cancel, g.zeros - cancel});
    }
  }
  std::sort(f->axis_modes.begin(), f->axis_modes.end(),
            [](const AxisMode& a, const AxisMode& b) { return a.omega_rad_s < b.omega_rad_s; });
  const int origin_cancel = std::min(f->origin_zeros, f->origin_poles);
  for (int c = 0; c < origin_cancel; ++c) f->hidden_axis_modes_rad_s.push_back(0.0);
  f->origin_zeros -= origin_cancel;
  f->origin_poles -= origin_cancel;
}

// Zero z and pole p with p = -conj(z) have |jw - z| = |jw - p| at every w: they cancel in |L|.
void MarkMirrorPairs(LoopFactors* f) {
  constexpr double kMirror = 1e-12;
  for (RootTerm& z : f->terms) {
    if (z.sign < 0 || z.re == 0.0 || z.magnitude_mirrored) continue;
    for (RootTerm& p : f->terms) {
      if (p.sign > 0 || p.magnitude_mirrored) continue;
      const double scale = p.modulus;
      if (std::abs(z.re + p.re) <= kMirror * scale && std::abs(z.im - p.im) <= kMirror * scale) {
        z.magnitude_mirrored = true;
        p.magnitude_mirrored = true;
        break;
      }
    }
  }
}

// A row of n doubles for the per-term phases: on the stack up to 64 terms, else on the heap (the
// tails run once per analysis; their allocation cost more than the loops). Not copyable: data()
// points into the object itself.
class TermRow {
 public:
  explicit TermRow(std::size_t n) {
    if (n > local_.size()) heap_.resize(n);
    data_ = n > local_.size() ? heap_.data() : local_.data();
  }
  TermRow(const TermRow&) = delete;
  TermRow& operator=(const TermRow&) = delete;
  double* data() { return data_; }

 private:
  std::array<double, 64> local_;
  std::vector<double> heap_;
  double* data_ = nullptr;
};

// LoopFactors::LogReducedDcGain's value: ln|k| + sum sign ln|r| as the logarithm of a running
// product of the moduli (zeros' multiplied, poles' divided), flushed into the sum before it could
// leave [1e-150, 1e150]: a few logarithms instead of one per term, the same value to rounding.
double ReducedDcLogGain(double log_abs_gain, const std::vector<RootTerm>& terms) {
  double v = log_abs_gain;
  double product = 1.0;
  for (const RootTerm& t : terms) {
    const double m = t.modulus;
    if (!(m >= 1e-150 && m <= 1e150)) {
      v += t.sign * std::log(m);
      continue;
    }
    product = t.sign > 0 ? product * m : product / m;
    if (!(product >= 1e-150 && product <= 1e150)) {
      v += std::log(product);
      product = 1.0;
    }
  }
  return v + std::log(product);
}

// LoopFactors::DcQuarterTurns's value.
int DcQuarterTurnsOf(const LoopFactors& f) {
  int q = (f.gain < 0.0 ? 2 : 0) + f.OriginOrder();
  for (const RootTerm& t : f.terms) {
    if (t.re > 0.0 && t.im == 0.0) q -= 2;  // a real RHP zero or pole starts at -180 deg
  }
  return q;
}

// LoopFactors::HfQuarterTurns's value.
int HfQuarterTurnsOf(const LoopFactors& f) {
  int q = (f.gain < 0.0 ? 2 : 0) + f.OriginOrder();
  for (const RootTerm& t : f.terms) {
    const int h = (t.re > 0.0 && t.branch < 0.0) ? -3 : 1;
    q += t.sign > 0 ? h : -h;
  }
  return q;
}

}  // namespace

LoopFactors Factorize(const TransferFunction& g) {
  LoopFactors f;
  f.delay_s = g.Delay();
  f.num_degree = g.Num().Degree();
  f.den_degree = g.Den().Degree();
  f.gain = g.ZpkGain();
  f.log_abs_gain = std::log(std::abs(f.gain));
  f.zero_loop = g.Num().IsZero();
  // Room for every root (AddRoots appends them one at a time).
  f.terms.reserve(static_cast<std::size_t>(std::max(f.num_degree, 0) + std::max(f.den_degree, 0)));
  if (!g.Num().IsZero()) AddRoots(g.Num(), 1.0, &f, &f.origin_zeros);
  AddRoots(g.Den(), -1.0, &f, &f.origin_poles);
  f.axis_poles = f.origin_poles;
  for (const RootTerm& t : f.terms) {
    if (t.sign < 0 && t.re > 0.0) ++f.rhp_poles;
    if (t.sign < 0 && t.re == 0.0) ++f.axis_poles;
  }
  GroupAxisRoots(&f);
  MarkMirrorPairs(&f);
  for (RootTerm& t : f.terms) t.modulus = Abs(Complex(t.re, t.im));
  // theta(0) of every term, the arctangents four or two at a time (TermPhases: the values
  // AnalyseLowTail's TermPhases at small w tend to).
  TermRow phase0(f.terms.size());
  TermPhases(f, 0.0, 0, phase0.data());
  for (std::size_t i = 0; i < f.terms.size(); ++i) f.terms[i].phase0 = phase0.data()[i];
  f.log_reduced_dc_gain = ReducedDcLogGain(f.log_abs_gain, f.terms);
  f.dc_quarter_turns = DcQuarterTurnsOf(f);
  f.hf_quarter_turns = HfQuarterTurnsOf(f);
  return f;
}

std::vector<double> LoopFactors::NaturalFrequencies() const {
  std::vector<double> w;
  w.reserve(terms.size());
  for (const RootTerm& t : terms) w.push_back(t.modulus);
  std::sort(w.begin(), w.end());
  return w;
}

std::vector<double> LoopFactors::Breakpoints(double lo, double hi) const {
  std::vector<double> out;
  Breakpoints(lo, hi, &out);
  return out;
}

void LoopFactors::Breakpoints(double lo, double hi, std::vector<double>* out) const {
  auto inside = [&](double w) { return w > lo && w < hi; };
  out->clear();
  // One allocation at most (none without a breakpoint, or with the room already there).
  out->reserve(static_cast<std::size_t>(
      std::count_if(terms.begin(), terms.end(), [&](const RootTerm& t) { return inside(t.im); })));
  for (const RootTerm& t : terms) {
    if (inside(t.im)) out->push_back(t.im);
  }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

double TermLogMag(const RootTerm& t, double w) {
  const double x = w - t.im;
  const double v = 0.5 * std::log(t.re * t.re + x * x);
  if (std::isfinite(v) || (t.re == 0.0 && x == 0.0)) return v;
  return std::log(std::hypot(t.re, x));
}

double TermDLogMag(const RootTerm& t, double w) {
  const double x = w - t.im;
  const double d = t.re * t.re + x * x;
  return d > 0.0 ? x / d : 0.0;
}

double TermPhase(const RootTerm& t, double w, int side) {
  const double x = w - t.im;
  // atan(x/|a|) = atan2(x, |a|) for |a| > 0 (the cheaper call)
  if (t.re < 0.0) return std::atan(x / -t.re);
  if (t.re > 0.0) return t.branch - std::atan(x / t.re);
  if (x > 0.0 || (x == 0.0 && side > 0)) return 0.5 * kPi;
  return -0.5 * kPi;
}

double TermDPhase(const RootTerm& t, double w) {
  if (t.re == 0.0) return 0.0;
  const double x = w - t.im;
  return -t.re / (t.re * t.re + x * x);
}

void EvaluateTerms(const LoopFactors& f, double w, int side, double* lm, double* ph, double* dlm,
                   double* dph) {
  const std::size_t n = f.terms.size();
  for (std::size_t i = 0; i < n; ++i) {
    const RootTerm& t = f.terms[i];
    const double x = w - t.im;
    const double d = t.re * t.re + x * x;
    lm[i] = d;                                      // ln below
    if (d >= std::numeric_limits<double>::min()) {  // 1/d finite: one division
      const double inv_d = 1.0 / d;
      dlm[i] = x * inv_d;
      dph[i] = -t.re * inv_d;
    } else {
      dlm[i] = TermDLogMag(t, w);
      dph[i] = TermDPhase(t, w);
    }
  }
  LogInPlace(std::span<double>(lm, n));
  for (std::size_t i = 0; i < n; ++i) {
    lm[i] *= 0.5;
    if (!std::isfinite(lm[i])) lm[i] = TermLogMag(f.terms[i], w);  // d over- or underflowed, or 0
  }
  TermPhases(f, w, side, ph);
}

void TermPhases(const LoopFactors& f, double w, int side, double* ph) {
  const std::size_t n = f.terms.size();
  for (std::size_t i = 0; i < n; ++i) {
    const RootTerm& t = f.terms[i];
    ph[i] = t.re != 0.0 ? (w - t.im) / std::abs(t.re) : 0.0;  // atan below
  }
  AtanInPlace(std::span<double>(ph, n));
  for (std::size_t i = 0; i < n; ++i) {
    const RootTerm& t = f.terms[i];
    if (t.re > 0.0) {
      ph[i] = t.branch - ph[i];
    } else if (t.re == 0.0) {
      ph[i] = TermPhase(t, w, side);
    }
  }
}

namespace {

// sum over the terms not magnitude-mirrored of -ln(1 - x_i), x_i = ratio(term) in [0, 1/2]:
// the logarithms of products of up to 512 factors (each factor 1 - x_i >= 1/2 is exact to an
// ulp, a product of k of them, >= 2^-512, to k ulps: an absolute error of about k eps in the
// sum, far below tol::kEnvelopeSlack) instead of one log1p per term.
template <class Ratio>
double TailLogBound(const LoopFactors& f, Ratio ratio) {
  double sum = 0.0;
  double product = 1.0;
  int factors = 0;
  for (const RootTerm& t : f.terms) {
    if (t.magnitude_mirrored) continue;
    product *= 1.0 - ratio(t);
    if (++factors == 512) {
      sum -= std::log(product);
      product = 1.0;
      factors = 0;
    }
  }
  return sum - std::log(product);
}

}  // namespace

double RootLogMagnitude(const LoopFactors& f, double w) {
  double v = f.log_abs_gain + f.OriginOrder() * std::log(w);
  for (const RootTerm& t : f.terms) v += t.sign * TermLogMag(t, w);
  return v;
}

double RootPhase(const LoopFactors& f, double w, int side) {
  double v = (f.gain < 0.0 ? kPi : 0.0) + 0.5 * kPi * f.OriginOrder() - w * f.delay_s;
  for (const RootTerm& t : f.terms) v += t.sign * TermPhase(t, w, side);
  return v;
}

LowTail AnalyseLowTail(const LoopFactors& f, double eps_start) {
  LowTail out;
  double min_r = kInf;
  for (const RootTerm& t : f.terms) min_r = std::min(min_r, t.modulus);
  const double eps0 = std::min(eps_start, 0.5 * min_r);
  const int q = f.OriginOrder();
  const double log_l0 = f.LogReducedDcGain();
  const int q0 = f.DcQuarterTurns();
  const bool on_level = QuarterTurnsToLevel(q0) == 0;
  const double dist = on_level ? 2.0 * kPi : 0.5 * kPi * QuarterTurnsToLevel(q0);
  const double slack = tol::kEnvelopeSlack;
  // ln|L(jw)| lies in [centre(w) - b(w), centre(w) + b(w)] for w <= eps, with
  // centre = ln|L0| + q ln w and b = sum -ln(1 - eps/|r|); the side holds for every w <= eps.
  auto gain_side = [&](double eps) {
    const double b = TailLogBound(f, [&](const RootTerm& t) { return eps / t.modulus; });
    const double centre = log_l0 + q * std::log(eps);
    if (f.gain == 0.0) return -1;
    if (q < 0) return centre - b > slack ? 1 : 0;
    if (q > 0) return centre + b < -slack ? -1 : 0;
    return centre - b > slack ? 1 : (centre + b < -slack ? -1 : 0);
  };
  double eps = eps0;
  for (int iter = 0; iter < 40; ++iter, eps *= 0.1) {
    const int side = gain_side(eps);
    if (side != 0) {
      // The bound is monotone in eps: bisect (in ln eps) towards the largest certified eps.
      double good = eps;
      double bad = iter == 0 ? eps : eps * 10.0;
      for (int k = 0; k < 12 && iter > 0; ++k) {
        const double mid = std::sqrt(good * bad);
        (gain_side(mid) == side ? good : bad) = mid;
      }
      out.gain_certified = true;
      out.gain_side = side;
      out.gain_eps_rad_s = good;
      break;
    }
  }
  eps = eps0;
  TermRow phases(f.terms.size());
  for (int iter = 0; iter < 40; ++iter, eps *= 0.1) {
    // Each term's phase moves monotonically away from its value at 0: the deviation of the
    // sum lies in [-down, up]. Its slope (deviation / w) lies in [slope_lo, slope_hi] by the
    // mean value theorem on the per-term derivative ranges over [0, eps].
    double up = 0.0;
    double down = f.delay_s * eps;
    double slope_lo = -f.delay_s;
    double slope_hi = -f.delay_s;
    bool any = f.delay_s > 0.0;
    TermPhases(f, eps, 0, phases.data());
    for (std::size_t i = 0; i < f.terms.size(); ++i) {
      const RootTerm& t = f.terms[i];
      if (t.re == 0.0) continue;  // constant on (0, |Im r|), and eps < |r|
      any = true;
      const double dev = t.sign * (phases.data()[i] - t.phase0);
      (dev > 0.0 ? up : down) += std::abs(dev);
      const double a = std::abs(t.re);
      auto d = [&](double w) { return a / (a * a + (w - t.im) * (w - t.im)); };
      const double da = d(0.0);
      const double db = d(eps);
      const double dmin = std::min(da, db);
      const double dmax = (t.im >= 0.0 && t.im <= eps) ? 1.0 / a : std::max(da, db);
      const double sgn = t.sign * (t.re < 0.0 ? 1.0 : -1.0);
      if (sgn > 0) {
        slope_lo += dmin;
        slope_hi += dmax;
      } else {
        slope_lo -= dmax;
        slope_hi -= dmin;
      }
    }
    int side = 0;
    bool certified = up < dist - slack && down < dist - slack;
    if (on_level && certified) {
      if (!any) {
        side = 0;  // identically on the level
      } else if (slope_lo > 0.0) {
        side = 1;
      } else if (slope_hi < 0.0) {
        side = -1;
      } else {
        certified = false;
      }
    }
    if (certified) {
      out.phase_certified = true;
      out.phase_side = side;
      out.phase_eps_rad_s = eps;
      break;
    }
  }
  if (!out.gain_certified) out.gain_eps_rad_s = eps0 * 1e-40;
  if (!out.phase_certified) out.phase_eps_rad_s = eps0 * 1e-40;
  return out;
}

HighTail AnalyseHighTail(const LoopFactors& f, double w_start) {
  HighTail out;
  double max_r = 0.0;
  for (const RootTerm& t : f.terms) max_r = std::max(max_r, t.modulus);
  const double w0 = std::max({w_start, 2.0 * max_r, std::numeric_limits<double>::min()});
  const int d = f.RelativeDegree();
  const double lnk = f.log_abs_gain;
  const double slack = tol::kEnvelopeSlack;
  // ln|L(jw)| lies in [lnk - d ln w - b(w), lnk - d ln w + b(w)], b = sum -ln(1 - |r|/w)
  // decreasing in w: the side holds for every w' >= w.
  auto gain_side = [&](double w) {
    const double b = TailLogBound(f, [&](const RootTerm& t) { return t.modulus / w; });
    const double centre = lnk - d * std::log(w);
    if (f.gain == 0.0) return -1;
    if (d > 0) return centre + b < -slack ? -1 : 0;
    if (d < 0) return centre - b > slack ? 1 : 0;
    return centre - b > slack ? 1 : (centre + b < -slack ? -1 : 0);
  };
  double w = w0;
  for (int iter = 0; iter < 40; ++iter, w *= 10.0) {
    const int side = gain_side(w);
    if (side != 0) {
      double good = w;
      double bad = iter == 0 ? w : w / 10.0;
      for (int k = 0; k < 12 && iter > 0; ++k) {
        const double mid = std::sqrt(good * bad);
        (gain_side(mid) == side ? good : bad) = mid;
      }
      out.gain_certified = true;
      out.gain_side = side;
      out.gain_w_rad_s = good;
      break;
    }
  }
  if (f.delay_s > 0.0) return out;
  const int qinf = f.HfQuarterTurns();
  const bool on_level = QuarterTurnsToLevel(qinf) == 0;
  const double dist = on_level ? 2.0 * kPi : 0.5 * kPi * QuarterTurnsToLevel(qinf);
  w = w0;
  TermRow phases(f.terms.size());
  for (int iter = 0; iter < 40; ++iter, w *= 10.0) {
    double up = 0.0;
    double down = 0.0;
    double slope_lo = 0.0;
    double slope_hi = 0.0;
    bool any = false;
    const double u = 1.0 / w;
    TermPhases(f, w, 0, phases.data());
    for (std::size_t i = 0; i < f.terms.size(); ++i) {
      const RootTerm& t = f.terms[i];
      if (t.re == 0.0) continue;
      any = true;
      const double limit = (t.re > 0.0 && t.branch < 0.0) ? -1.5 * kPi : 0.5 * kPi;
      const double dev = t.sign * (phases.data()[i] - limit);
      (dev > 0.0 ? up : down) += std::abs(dev);
      const double a = std::abs(t.re);
      const double r2 = t.re * t.re + t.im * t.im;
      auto du = [&](double x) { return a / (1.0 - 2.0 * t.im * x + r2 * x * x); };
      const double da = du(0.0);
      const double db = du(u);
      const double ustar = t.im / r2;
      const double dmin = std::min(da, db);
      const double dmax = (ustar > 0.0 && ustar < u) ? r2 / a : std::max(da, db);
      const double sgn = t.sign * (t.re < 0.0 ? -1.0 : 1.0);
      if (sgn > 0) {
        slope_lo += dmin;
        slope_hi += dmax;
      } else {
        slope_lo -= dmax;
        slope_hi -= dmin;
      }
    }
    int side = 0;
    bool certified = up < dist - slack && down < dist - slack;
    if (on_level && certified) {
      if (!any) {
        side = 0;
      } else if (slope_lo > 0.0) {
        side = 1;
      } else if (slope_hi < 0.0) {
        side = -1;
      } else {
        certified = false;
      }
    }
    if (certified) {
      out.phase_certified = true;
      out.phase_side = side;
      out.phase_w_rad_s = w;
      break;
    }
  }
  return out;
}

}  // namespace locus::detail
