#include "closed_loop_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "locus/core/detail/brent.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDbToLn = std::numbers::ln10 / 20.0;

bool Finite(const Complex& z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag());
}

class TransferFunctionSampler : public LoopSampler {
 public:
  explicit TransferFunctionSampler(const TransferFunction& loop)
      : loop_(loop), eval_(loop), dnum_(loop.Num().Derivative()), dden_(loop.Den().Derivative()) {}

  std::vector<LoopPoint> At(const std::vector<double>& omega) const override {
    std::vector<LoopPoint> out;
    out.reserve(omega.size());
    for (double w : omega) out.push_back(One(w));
    return out;
  }

  std::optional<double> AtZero() const override {
    const Polynomial& n = loop_.Num();
    const Polynomial& d = loop_.Den();
    if (n.IsZero()) return 0.0;
    const int pn = n.LowestPower();
    const int pd = d.LowestPower();
    if (pn > pd) return 0.0;
    const double ratio = n[pn] / d[pd];
    if (pn < pd) return ratio > 0.0 ? kInf : -kInf;
    return ratio;
  }

  std::optional<Complex> AtInfinity() const override {
    const int rel = loop_.RelativeDegree();
    if (rel >= 1 || loop_.Num().IsZero()) return Complex(0.0, 0.0);
    if (rel == 0 && !loop_.HasDelay())
      return Complex(loop_.Num().Leading() / loop_.Den().Leading());
    return std::nullopt;
  }

  std::vector<double> BaseGrid(const FrequencyRange& range) const override {
    BodeOptions bo;
    bo.omega_min_rad_s = range.lo_rad_s;
    bo.omega_max_rad_s = range.hi_rad_s;
    return Bode(loop_, bo).omega_rad_s;
  }

  FrequencyRange DefaultRange() const override { return DefaultFrequencyRange(eval_); }

 private:
  LoopPoint One(double w) const {
    const Complex s(0.0, w);
    LoopPoint p;
    p.w = w;
    p.l = eval_.Response(w);
    // L' = L (N'/N - D'/D - T); where N(jw) = 0, L' = N' e^(-sT) / D.
    const Complex n = loop_.Num().Evaluate(s);
    const Complex d = loop_.Den().Evaluate(s);
    const Complex dn = dnum_.Evaluate(s);
    const Complex dd = dden_.Evaluate(s);
    if (n != Complex(0.0, 0.0)) {
      p.dl_ds = p.l * (dn / n - dd / d - loop_.Delay());
    } else {
      p.dl_ds = dn / d * std::exp(-s * loop_.Delay());
    }
    return p;
  }

  TransferFunction loop_;
  FrequencyEvaluator eval_;
  Polynomial dnum_;
  Polynomial dden_;
};

class ResponseSampler : public LoopSampler {
 public:
  explicit ResponseSampler(const ResponseFunction& loop) : loop_(loop) {}

  std::vector<LoopPoint> At(const std::vector<double>& omega) const override {
    const double h = tol::kResponseDerivativeStep;
    std::vector<double> up(omega.size()), down(omega.size());
    for (std::size_t i = 0; i < omega.size(); ++i) {
      up[i] = omega[i] * (1.0 + h);
      down[i] = omega[i] * (1.0 - h);
    }
    const std::vector<Complex> l = loop_.Evaluate(omega);
    const std::vector<Complex> lu = loop_.Evaluate(up);
    const std::vector<Complex> ld = loop_.Evaluate(down);
    std::vector<LoopPoint> out(omega.size());
    for (std::size_t i = 0; i < omega.size(); ++i) {
      out[i].w = omega[i];
      out[i].l = l[i];
      const Complex dl_dw = (lu[i] - ld[i]) / (up[i] - down[i]);
      out[i].dl_ds = Complex(0.0, -1.0) * dl_dw;  // d/ds = (1/j) d/dw
    }
    return out;
  }

  std::optional<double> AtZero() const override {
    // A loop with a pole at s = 0 may refuse w = 0 (a singular solve): L(0) is then unknown.
    try {
      const Complex l0 = loop_.Evaluate({0.0}).front();
      if (!Finite(l0)) return std::nullopt;
      return l0.real();
    } catch (const NumericalError&) {
      return std::nullopt;
    }
  }

  std::optional<Complex> AtInfinity() const override {
    if (loop_.HighFrequencyGain() == 0.0) return Complex(0.0, 0.0);
    return std::nullopt;
  }

  std::vector<double> BaseGrid(const FrequencyRange& range) const override {
    BodeOptions bo;
    bo.omega_min_rad_s = range.lo_rad_s;
    bo.omega_max_rad_s = range.hi_rad_s;
    return Bode(loop_, bo).omega_rad_s;
  }

  FrequencyRange DefaultRange() const override { return loop_.DefaultRange(); }

  std::string DerivativeNote() const override {
    return "dL/dw by a central difference of relative step " +
           locus::Format(tol::kResponseDerivativeStep) +
           " (the loop is known by its response only): the peak frequencies are accurate to "
           "about that step squared, relative";
  }

 private:
  const ResponseFunction& loop_;
};

double LogAbs(const Complex& z) {
  return std::log(std::abs(z));
}

// The refinement test of one grid interval (closed_loop.hpp).
bool NeedsSplit(const LoopPoint& a, const LoopPoint& b) {
  if (!Finite(a.l) || !Finite(b.l)) return false;
  if (b.w / a.w - 1.0 <= tol::kClosedLoopMinRelWidth) return false;
  const Complex ra = 1.0 + a.l;
  const Complex rb = 1.0 + b.l;
  if (ra == Complex(0.0, 0.0) || rb == Complex(0.0, 0.0)) return false;
  const double step_deg = std::abs(std::arg(rb / ra)) * 180.0 / std::numbers::pi;
  const double step_db = std::abs(LogAbs(rb) - LogAbs(ra)) / kDbToLn;
  return step_deg > tol::kClosedLoopMaxPhaseStepDeg || step_db > tol::kClosedLoopMaxMagnitudeStepDb;
}

LoopPoint AtOne(const LoopSampler& sampler, double w) {
  return sampler.At({w}).front();
}

}  // namespace

std::unique_ptr<LoopSampler> MakeSampler(const TransferFunction& loop) {
  return std::make_unique<TransferFunctionSampler>(loop);
}

std::unique_ptr<LoopSampler> MakeSampler(const ResponseFunction& loop) {
  return std::make_unique<ResponseSampler>(loop);
}

FrequencyRange SearchRange(const LoopSampler& sampler, double lo, double hi) {
  if (lo > 0.0 && hi > 0.0) {
    FrequencyRange r;
    r.lo_rad_s = lo;
    r.hi_rad_s = hi;
    r.rule = "given";
    return r;
  }
  return sampler.DefaultRange();
}

std::vector<LoopPoint> RefinedSamples(const LoopSampler& sampler, const FrequencyRange& range,
                                      bool* capped) {
  *capped = false;
  std::vector<LoopPoint> s = sampler.At(sampler.BaseGrid(range));
  for (;;) {
    std::vector<double> mids;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      if (NeedsSplit(s[i], s[i + 1])) mids.push_back(std::sqrt(s[i].w * s[i + 1].w));
    }
    if (mids.empty()) break;
    // The base grid alone may hold more points than the cap (a Bode grid refined around
    // thousands of delay crossovers): no room then, never an unsigned wrap to "unlimited".
    const std::size_t cap = static_cast<std::size_t>(tol::kClosedLoopMaxPoints);
    const std::size_t room = s.size() < cap ? cap - s.size() : 0;
    if (mids.size() > room) {
      *capped = true;
      mids.resize(room);
    }
    if (mids.empty()) break;
    std::vector<LoopPoint> added = sampler.At(mids);
    std::vector<LoopPoint> merged;
    merged.reserve(s.size() + added.size());
    std::merge(s.begin(), s.end(), added.begin(), added.end(), std::back_inserter(merged),
               [](const LoopPoint& a, const LoopPoint& b) { return a.w < b.w; });
    s = std::move(merged);
    if (*capped) break;
  }
  return s;
}

Complex ShiftedSensitivity(const Complex& l, double c) {
  if (!Finite(l)) return Complex(c, 0.0);
  return 1.0 / (1.0 + l) + c;
}

double LogSlope(const LoopPoint& p, double c) {
  if (!Finite(p.l) || !Finite(p.dl_ds)) return 0.0;
  const Complex r = 1.0 + p.l;
  const Complex f = ShiftedSensitivity(p.l, c);
  if (r == Complex(0.0, 0.0) || f == Complex(0.0, 0.0)) return 0.0;
  // d ln|F| / dw = Im(L' / ((1 + L)^2 F)); times w for d / d ln w.
  return p.w * (p.dl_ds / r / (r * f)).imag();
}

FrequencyPeak PeakOf(const LoopSampler& sampler, const std::vector<LoopPoint>& samples, double c) {
  FrequencyPeak best;
  const std::size_t n = samples.size();
  std::vector<double> m(n), g(n);
  std::size_t imax = n;
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = std::abs(ShiftedSensitivity(samples[i].l, c));
    g[i] = LogSlope(samples[i], c);
    if (!std::isnan(m[i]) && (imax == n || m[i] > m[imax])) imax = i;
  }
  if (imax == n) return best;  // no finite sample
  best.value = m[imax];
  best.omega_rad_s = samples[imax].w;
  best.where = imax == 0 ? "range_low" : imax + 1 == n ? "range_high" : "interior";
  if (std::isinf(best.value)) return best;  // 1 + L = 0 on the grid: a closed-loop axis pole

  auto value_at = [&](double u) {
    const LoopPoint p = AtOne(sampler, std::exp(u));
    return std::pair<double, double>(std::abs(ShiftedSensitivity(p.l, c)), LogSlope(p, c));
  };
  bool interior_refined = false;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!(g[i] >= 0.0 && g[i + 1] <= 0.0) || (g[i] == 0.0 && g[i + 1] == 0.0)) continue;
    if (std::max(m[i], m[i + 1]) < tol::kPeakCandidateRatio * m[imax]) continue;
    const double ua = std::log(samples[i].w);
    const double ub = std::log(samples[i + 1].w);
    const BrentResult r = BrentZero([&](double u) { return value_at(u).second; }, ua, ub, g[i],
                                    g[i + 1], tol::kPeakLogFrequencyTol);
    const double v = value_at(r.x).first;
    const bool at_max = i == imax || i + 1 == imax;
    // The refined value may round just below the grid maximum it refines.
    if (v > best.value || (at_max && v >= best.value * (1.0 - 1e-12))) {
      best.value = std::max(v, best.value);
      best.omega_rad_s = std::exp(r.x);
      best.where = "interior";
      best.converged = r.converged;
      interior_refined = true;
    }
  }
  if (best.where == "interior" && !interior_refined && imax > 0 && imax + 1 < n) {
    // The grid maximum without a slope bracket beside it: Brent's minimiser on its neighbours.
    const double ua = std::log(samples[imax - 1].w);
    const double ub = std::log(samples[imax + 1].w);
    const BrentResult r = BrentMinimize([&](double u) { return -value_at(u).first; }, ua, ub,
                                        tol::kPeakLogFrequencyTol, tol::kPeakLogFrequencyTol);
    if (-r.fx >= best.value) {
      best.value = -r.fx;
      best.omega_rad_s = std::exp(r.x);
    }
    best.converged = r.converged;
  }
  if (best.where == "range_low" && g[0] <= 0.0) {
    if (const std::optional<double> l0 = sampler.AtZero()) {
      const double v0 = std::abs(ShiftedSensitivity(Complex(*l0, 0.0), c));
      if (v0 >= best.value) {
        best.value = v0;
        best.omega_rad_s = 0.0;
        best.where = "dc";
      }
    }
  }
  if (best.where == "range_high" && g[n - 1] >= 0.0) {
    if (const std::optional<Complex> linf = sampler.AtInfinity()) {
      const double vinf = std::abs(ShiftedSensitivity(*linf, c));
      if (vinf >= best.value) {
        best.value = vinf;
        best.omega_rad_s = kInf;
        best.where = "infinity";
      }
    }
  }
  return best;
}

double Bandwidth(const LoopSampler& sampler, const std::vector<LoopPoint>& samples,
                 double dc_closed_loop, bool* converged, std::string* why) {
  *converged = true;
  if (!std::isfinite(dc_closed_loop) || dc_closed_loop == 0.0) {
    *why = "the closed-loop DC gain T(0) is " + locus::Format(dc_closed_loop) +
           ": the bandwidth (-3 dB of |T| relative to |T(0)|) is not defined";
    return kNaN;
  }
  const double level = std::log(std::abs(dc_closed_loop)) - 3.0 * kDbToLn;
  auto h = [&](const LoopPoint& p) { return LogAbs(ShiftedSensitivity(p.l, -1.0)) - level; };
  if (samples.empty()) return kNaN;
  if (!(h(samples.front()) >= 0.0)) {
    *why = "|T| is already below its -3 dB level at the bottom of the range (" +
           locus::Format(samples.front().w) + " rad/s): the bandwidth lies below the range";
    return kNaN;
  }
  auto refine = [&](double wa, double wb, double ha, double hb) {
    const BrentResult r = BrentZero([&](double u) { return h(AtOne(sampler, std::exp(u))); },
                                    std::log(wa), std::log(wb), ha, hb, tol::kPeakLogFrequencyTol);
    *converged = r.converged;
    return std::exp(r.x);
  };
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    const double ha = h(samples[i]);
    const double hb = h(samples[i + 1]);
    if (ha >= 0.0 && hb < 0.0) return refine(samples[i].w, samples[i + 1].w, ha, hb);
  }
  // Above the range, one decade at a time.
  double wa = samples.back().w;
  double ha = h(samples.back());
  for (int k = 1; k <= static_cast<int>(tol::kBandwidthExtraDecades); ++k) {
    const double wb = wa * 10.0;
    const double hb = h(AtOne(sampler, wb));
    if (hb < 0.0) return refine(wa, wb, ha, hb);
    wa = wb;
    ha = hb;
  }
  *why = "|T| stays above its -3 dB level up to " + locus::Format(wa) + " rad/s";
  return kInf;
}

}  // namespace locus::detail
