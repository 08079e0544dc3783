#include "locus/frequency/closed_loop.hpp"

#include <cmath>
#include <limits>

#include "closed_loop_search.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"

namespace locus {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ClosedLoopFrequencyReport Analyse(const detail::LoopSampler& sampler,
                                  const ClosedLoopOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "ClosedLoopOptions"}, why);
  ClosedLoopFrequencyReport rep;
  rep.closed_loop_stable = options.closed_loop_stable;
  rep.range = detail::SearchRange(sampler, options.omega_min_rad_s, options.omega_max_rad_s);
  bool capped = false;
  const std::vector<detail::LoopPoint> s = detail::RefinedSamples(sampler, rep.range, &capped);
  rep.grid_points = static_cast<int>(s.size());
  if (capped) {
    rep.notes.push_back("the closed-loop search grid stopped at " +
                        std::to_string(tol::kClosedLoopMaxPoints) +
                        " points: a peak narrower than its spacing may be missed");
  }
  rep.sensitivity = detail::PeakOf(sampler, s, 0.0);
  rep.complementary = detail::PeakOf(sampler, s, -1.0);
  rep.stability_margin = 1.0 / rep.sensitivity.value;
  rep.stability_margin_omega_rad_s = rep.sensitivity.omega_rad_s;
  for (const FrequencyPeak* p : {&rep.sensitivity, &rep.complementary}) {
    if (!p->converged) {
      rep.notes.push_back(std::string(p == &rep.sensitivity ? "the sensitivity peak Ms"
                                                            : "the complementary peak Mt") +
                          " did not converge to " + locus::Format(tol::kPeakLogFrequencyTol) +
                          " in ln w");
    }
    if (p->where == "range_low" || p->where == "range_high") {
      rep.notes.push_back(std::string(p == &rep.sensitivity ? "Ms" : "Mt") + " is largest at the " +
                          (p->where == "range_low" ? "bottom" : "top") +
                          " of the range and the limit beyond is unknown: the peak may lie "
                          "outside the range");
    }
  }
  if (const std::optional<double> l0 = sampler.AtZero()) {
    rep.dc_gain_open_loop = *l0;
    rep.dc_gain_closed_loop = std::isinf(*l0) ? 1.0 : *l0 / (1.0 + *l0);
  } else {
    rep.notes.push_back("L(0) is not known: the DC gains and the bandwidth are not given");
  }
  std::string bw_why;
  if (!std::isnan(rep.dc_gain_closed_loop)) {
    rep.bandwidth_rad_s =
        detail::Bandwidth(sampler, s, rep.dc_gain_closed_loop, &rep.bandwidth_converged, &bw_why);
    if (!bw_why.empty()) rep.notes.push_back(bw_why);
    if (!rep.bandwidth_converged) rep.notes.push_back("the bandwidth did not converge");
  }
  const std::string d = sampler.DerivativeNote();
  if (!d.empty()) rep.notes.push_back(d);
  if (rep.closed_loop_stable == std::optional<bool>(false)) {
    rep.notes.push_back(
        "the closed loop is unstable: Ms and Mt are the peaks of |S(jw)| and |T(jw)| on the j "
        "omega axis, not H-infinity norms (those are infinite), and 1/Ms is not a distance to "
        "instability");
  } else if (!rep.closed_loop_stable.has_value()) {
    rep.notes.push_back(
        "closed-loop stability is undecided: Ms and Mt are robustness measures only if the "
        "closed loop is stable");
  }
  return rep;
}

class ClosedLoopFunction : public ResponseFunction {
 public:
  ClosedLoopFunction(const TransferFunction& loop, ClosedLoopKind kind)
      : loop_(loop), eval_(loop), kind_(kind) {}

  std::vector<Complex> Evaluate(const std::vector<double>& omega) const override {
    std::vector<Complex> out;
    out.reserve(omega.size());
    for (double w : omega) {
      const Complex l = eval_.Response(w);
      const bool finite = std::isfinite(l.real()) && std::isfinite(l.imag());
      if (kind_ == ClosedLoopKind::kSensitivity) {
        out.push_back(finite ? 1.0 / (1.0 + l) : Complex(0.0, 0.0));
      } else {
        out.push_back(finite ? l / (1.0 + l) : Complex(1.0, 0.0));
      }
    }
    return out;
  }
  FrequencyRange DefaultRange() const override { return DefaultFrequencyRange(eval_); }
  double MagnitudeBoundAbove(double) const override { return kInf; }
  double HighFrequencyGain() const override {
    const int rel = loop_.RelativeDegree();
    if (rel >= 1) return kind_ == ClosedLoopKind::kSensitivity ? 1.0 : 0.0;
    if (loop_.HasDelay()) return kInf;  // oscillates: no limit
    const double d = loop_.Num().Leading() / loop_.Den().Leading();
    return std::abs(kind_ == ClosedLoopKind::kSensitivity ? 1.0 / (1.0 + d) : d / (1.0 + d));
  }
  double Delay() const override { return 0.0; }
  PoleFacts OpenLoopPoles() const override {
    PoleFacts f;
    f.source = "not computed (a closed-loop response)";
    return f;
  }
  std::string Description() const override {
    return std::string(kind_ == ClosedLoopKind::kSensitivity ? "S = 1/(1 + L)" : "T = L/(1 + L)") +
           " evaluated from L(jw) with the exact delay";
  }

 private:
  TransferFunction loop_;
  FrequencyEvaluator eval_;
  ClosedLoopKind kind_;
};

}  // namespace

bool ClosedLoopOptions::IsValid(std::string* why) const {
  const bool lo_given = omega_min_rad_s > 0.0;
  const bool hi_given = omega_max_rad_s > 0.0;
  if (!lo_given && !hi_given) return true;
  if (!(std::isfinite(omega_min_rad_s) && std::isfinite(omega_max_rad_s) && lo_given && hi_given &&
        omega_min_rad_s < omega_max_rad_s)) {
    *why = "omega_min_rad_s and omega_max_rad_s must be finite with 0 < min < max (got " +
           locus::Format(omega_min_rad_s) + ", " + locus::Format(omega_max_rad_s) + ")";
    return false;
  }
  return true;
}

ClosedLoopFrequencyReport ClosedLoopFrequency(const TransferFunction& loop,
                                              const ClosedLoopOptions& options) {
  return Analyse(*detail::MakeSampler(loop), options);
}

ClosedLoopFrequencyReport ClosedLoopFrequency(const ResponseFunction& loop,
                                              const ClosedLoopOptions& options) {
  return Analyse(*detail::MakeSampler(loop), options);
}

std::unique_ptr<ResponseFunction> ClosedLoopResponse(const TransferFunction& loop,
                                                     ClosedLoopKind kind) {
  return std::make_unique<ClosedLoopFunction>(loop, kind);
}

}  // namespace locus
