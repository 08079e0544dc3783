// SparseLoop: a transfer function in series with a sparse state-space model, as a
// ResponseFunction (range, tail bounds, open-loop pole facts, closed loop).
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>

#include "locus/core/detail/eigenvalues.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/tolerances.hpp"
#include "sparse_eigen_condition.hpp"
#include "sparse_klu.hpp"

namespace locus {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Norm1(const SparseMatrixD& m) {
  double best = 0.0;
  for (Eigen::Index k = 0; k < m.outerSize(); ++k) {
    double s = 0.0;
    for (SparseMatrixD::InnerIterator it(m, k); it; ++it) s += std::abs(it.value());
    best = std::max(best, s);
  }
  return best;
}

// |F(jw')| bound for w' >= w (see the header); +inf when it does not hold.
double FactorBound(const TransferFunction& f, double w) {
  if (f.Num().IsZero()) return 0.0;
  if (!f.IsProper()) return kInf;
  double max_root = 0.0;
  const std::vector<Complex> zeros = f.Zeros(), poles = f.Poles();
  for (const Complex& r : zeros) max_root = std::max(max_root, std::abs(r));
  for (const Complex& r : poles) max_root = std::max(max_root, std::abs(r));
  if (!(w > 2.0 * max_root) || !(w > 0.0)) return kInf;
  double b = std::abs(f.ZpkGain()) * std::pow(w, -f.RelativeDegree());
  for (const Complex& z : zeros) b *= 1.0 + std::abs(z) / w;
  for (const Complex& p : poles) b /= 1.0 - std::abs(p) / w;
  return b;
}

struct PlantSpectrum {
  bool computed = false;
  std::vector<double> natural_rad_s;  ///< nonzero |lambda|, ascending
  std::optional<int> rhp;
  std::optional<bool> axis_nonzero;
  std::string how;
};

// Finite generalised eigenvalues alpha/beta of the pencil (a, b), appended to *out; the ones
// with |beta| <= kInfiniteEigenvalueBeta max(|alpha|, 1) are infinite and skipped. False when the
// eigen-solver fails.
constexpr double kInfiniteEigenvalueBeta = 1e-13;
bool FiniteGeneralizedEigenvalues(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                  std::vector<Complex>* out) {
  std::vector<Complex> alphas;
  std::vector<double> betas;
  if (!detail::GeneralizedEigenvalues(a, b, &alphas, &betas)) return false;
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    const Complex alpha = alphas[i];
    const double beta = betas[i];
    if (std::abs(beta) <= kInfiniteEigenvalueBeta * std::max(std::abs(alpha), 1.0)) continue;
    out->push_back(alpha / beta);
  }
  return true;
}

// Dense eigenvalues (small plants): the whole spectrum. An eigenvalue within its own first-order
// error of 0 (tol::kSparseZeroEigenvalue: the rounding of a rigid-body pair, a 2 x 2 Jordan
// block at 0, is about sqrt(eps) ||A|| and would be a spurious natural frequency, and half the
// time a spurious unstable pole) is 0: neither a natural frequency nor a pole off s = 0.
PlantSpectrum DenseSpectrum(const SparseStateSpace& g) {
  PlantSpectrum out;
  const Eigen::MatrixXd a(g.A());
  std::vector<Complex> values;
  if (g.HasDescriptor()) {
    if (!FiniteGeneralizedEigenvalues(a, Eigen::MatrixXd(g.E()), &values)) return out;
  } else {
    if (!detail::Eigenvalues(a, &values)) return out;
  }
  double top = 1.0;
  for (const Complex& l : values) top = std::max(top, std::abs(l));
  const double norm_a = Norm1(g.A());
  const double norm_e = g.HasDescriptor() ? Norm1(g.E()) : 1.0;
  int rhp = 0, rounded_zero = 0;
  double largest_rounded = 0.0;
  bool axis = false;
  std::optional<detail::EigenvalueConditioner> conditioner;  // analysed at the first candidate
  for (const Complex& l : values) {
    const double axis_tol = tol::kSparseAxisEigenvalue * std::max(std::abs(l), 1.0);
    bool zero = std::abs(l) <= tol::kSparseZeroEigenvalue * tol::kEps * top;  // kappa = 1
    if (!zero && std::abs(l) <= tol::kSparseZeroCandidate * top) {
      if (!conditioner) conditioner.emplace(g, top);
      const double kappa = conditioner->Condition(l);
      const double bound =
          tol::kSparseZeroEigenvalue * kappa * tol::kEps * (norm_a + std::abs(l) * norm_e);
      if (std::abs(l) <= bound) {  // false for a NaN kappa
        zero = true;
        ++rounded_zero;
        largest_rounded = std::max(largest_rounded, std::abs(l));
      }
    }
    if (zero) continue;
    out.natural_rad_s.push_back(std::abs(l));
    if (std::abs(l.real()) <= axis_tol) {
      axis = true;
    } else if (l.real() > 0.0) {
      ++rhp;
    }
  }
  std::sort(out.natural_rad_s.begin(), out.natural_rad_s.end());
  out.rhp = rhp;
  out.axis_nonzero = axis;
  out.computed = true;
  out.how = "dense eigenvalues of the " + std::to_string(g.States()) + "-state plant";
  if (rounded_zero > 0) {
    out.how += ", " + std::to_string(rounded_zero) +
               " of them (up to |lambda| = " + locus::Format(largest_rounded) +
               ") within their own error of 0, taken as 0";
  }
  return out;
}

// Largest |lambda| of E^-1 A: (||(E^-1 A)^30 x|| / ||x||)^(1/30) (Gelfand's formula; an
// estimate, not a bound).
double LargestModulusEstimate(const SparseStateSpace& g) {
  const int n = g.States();
  const detail::SparseMatrixC pattern = detail::PencilPattern(g);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(n) / std::sqrt(static_cast<double>(n));
  for (int i = 0; i < n; ++i) x(i) *= 1.0 + 0.1 * std::sin(1.0 + i);  // not an eigenvector
  x.normalize();
  klu_common common;
  klu_defaults(&common);
  klu_symbolic* symbolic = nullptr;
  std::unique_ptr<detail::NumericFactor> e_factor;
  if (g.HasDescriptor()) {
    symbolic = klu_analyze(n, const_cast<int*>(pattern.outerIndexPtr()),
                           const_cast<int*>(pattern.innerIndexPtr()), &common);
    if (symbolic == nullptr) return Norm1(g.A());
    e_factor = std::make_unique<detail::NumericFactor>(symbolic, pattern);
    const Complex* z = pattern.valuePtr();
    if (!e_factor->Factor([&](std::size_t k) { return Complex(z[k].imag(), 0.0); })) {
      e_factor.reset();
      klu_free_symbolic(&symbolic, &common);
      return kInf;  // E singular: infinite eigenvalues
    }
  }
  double log_growth = 0.0;
  int steps = 0;
  std::vector<double> buf;
  for (int it = 0; it < 30; ++it) {
    Eigen::VectorXd y = g.A() * x;
    if (e_factor) {
      buf.assign(2 * static_cast<std::size_t>(n), 0.0);
      for (int i = 0; i < n; ++i) buf[2 * static_cast<std::size_t>(i)] = y(i);
      e_factor->Solve(&buf, n);
      for (int i = 0; i < n; ++i) y(i) = buf[2 * static_cast<std::size_t>(i)];
    }
    const double norm = y.norm();
    if (!(norm > 0.0)) break;
    log_growth += std::log(norm);
    ++steps;
    x = y / norm;
  }
  const double estimate = steps > 0 ? std::exp(log_growth / steps) : 0.0;
  e_factor.reset();
  if (symbolic != nullptr) klu_free_symbolic(&symbolic, &common);
  return estimate;
}

// Large plants: the eigenvalues nearest 0 (shift-and-invert) and the power-iteration estimate.
PlantSpectrum SparseSpectrum(const SparseStateSpace& g) {
  PlantSpectrum out;
  const double top = LargestModulusEstimate(g);
  if (!std::isfinite(top) || !(top > 0.0)) return out;
  NearestOptions no;
  no.count = 6;
  try {
    const EigenvaluesNear near = NearestEigenvalues(g, Complex(-1e-5 * top, 0.0), no);
    for (const Complex& l : near.values) {
      if (std::abs(l) > tol::kSparseNearZeroFrequency * top)
        out.natural_rad_s.push_back(std::abs(l));
    }
  } catch (const std::exception&) {
    return out;
  }
  if (out.natural_rad_s.empty()) return out;
  std::sort(out.natural_rad_s.begin(), out.natural_rad_s.end());
  out.natural_rad_s.push_back(top);
  out.computed = true;
  out.how =
      "shift-and-invert eigenvalues nearest 0 and a power-iteration estimate of the "
      "largest modulus (" +
      locus::Format(top) + " rad/s)";
  return out;
}

// Poles and zeros of a small plant (dense): generalised eigenvalues of (A, E) and of the
// Rosenbrock pencil ([A B; C D], [E 0; 0 0]); false when an eigen-solver fails.
bool DensePolesAndZeros(const SparseStateSpace& g, std::vector<Complex>* poles,
                        std::vector<Complex>* zeros) {
  const Eigen::Index n = g.States();
  Eigen::MatrixXd e = Eigen::MatrixXd::Identity(n, n);
  if (g.HasDescriptor()) e = Eigen::MatrixXd(g.E());
  if (!FiniteGeneralizedEigenvalues(Eigen::MatrixXd(g.A()), e, poles)) return false;
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n + 1, n + 1), f = Eigen::MatrixXd::Zero(n + 1, n + 1);
  r.topLeftCorner(n, n) = Eigen::MatrixXd(g.A());
  r.topRightCorner(n, 1) = g.B();
  r.bottomLeftCorner(1, n) = g.C();
  r(n, n) = g.D();
  f.topLeftCorner(n, n) = e;
  return FiniteGeneralizedEigenvalues(r, f, zeros);
}

}  // namespace

struct SparseLoop::Cache {
  std::once_flag once;
  PlantSpectrum spectrum;
  FrequencyRange range;
  std::once_flag resonance_once;
  bool plant_known = false;
  std::string plant_method;
  std::vector<Complex> plant_poles, plant_zeros;
  std::mutex accuracy_mutex;  ///< guards the three below (Evaluate may run on many threads)
  long values = 0, unconverged = 0;
  double worst_estimate = 0.0, worst_omega_rad_s = 0.0;
};

SparseLoop::SparseLoop(SparseStateSpace plant, TransferFunction factor, SparseLoopOptions options)
    : plant_(std::move(plant)),
      factor_(std::move(factor)),
      options_(options),
      cache_(std::make_shared<Cache>()) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError({.input = "SparseLoopOptions"}, why);
  factor_.RequireProper("the transfer function in series with the sparse model");
  evaluator_ = std::make_shared<const SparseFrequencyEvaluator>(plant_);
}

std::vector<Complex> SparseLoop::Evaluate(const std::vector<double>& omega_rad_s) const {
  return EvaluateWithError(omega_rad_s, nullptr);
}

std::vector<Complex> SparseLoop::EvaluateWithError(const std::vector<double>& omega_rad_s,
                                                   std::vector<double>* relative_error) const {
  SparseResponseAccuracy accuracy;
  std::vector<Complex> out = evaluator_->Responses(omega_rad_s, options_.response, &accuracy);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] *= factor_.FrequencyResponse(omega_rad_s[i]);
  if (relative_error != nullptr) {
    *relative_error = accuracy.estimate;
    relative_error->resize(out.size(), std::numeric_limits<double>::quiet_NaN());
  }
  const std::lock_guard<std::mutex> lock(cache_->accuracy_mutex);
  cache_->values += static_cast<long>(out.size());
  if (!accuracy.Accurate()) {
    cache_->unconverged += accuracy.unconverged;
    if (!(accuracy.worst_estimate <= cache_->worst_estimate)) {
      cache_->worst_estimate = accuracy.worst_estimate;
      cache_->worst_omega_rad_s = accuracy.worst_omega_rad_s;
    }
  }
  return out;
}

std::string SparseLoop::AccuracyNote() const {
  const std::lock_guard<std::mutex> lock(cache_->accuracy_mutex);
  if (cache_->unconverged == 0) return {};
  return "the sparse response's iterative refinement did not reach " +
         locus::Format(tol::kSparseRefineTolerance) + " relative at " +
         std::to_string(cache_->unconverged) + " of " + std::to_string(cache_->values) +
         " frequencies (the pencil jwE - A is too ill-conditioned there for double precision); "
         "the worst estimated relative error is " +
         locus::Format(cache_->worst_estimate, 3) + " at " +
         locus::Format(cache_->worst_omega_rad_s) + " rad/s";
}

double SparseLoop::HighFrequencyGain() const {
  const double f = factor_.RelativeDegree() == 0 ? factor_.ZpkGain() : 0.0;
  return f * plant_.D();
}

double SparseLoop::MagnitudeBoundAbove(double w) const {
  double plant = kInf;
  if (plant_.Facts().magnitude_bound) {
    plant = plant_.Facts().magnitude_bound(w);
  } else if (!plant_.HasDescriptor()) {
    const double rho = std::sqrt(Norm1(plant_.A()) * Norm1(SparseMatrixD(plant_.A().transpose())));
    if (w > rho) plant = std::abs(plant_.D()) + plant_.C().norm() * plant_.B().norm() / (w - rho);
  }
  return plant * FactorBound(factor_, w);
}

FrequencyRange SparseLoop::DefaultRange() const {
  std::call_once(cache_->once, [this] {
    Cache& c = *cache_;
    c.spectrum = plant_.States() <= tol::kSparseDenseEigenMaxStates ? DenseSpectrum(plant_)
                                                                    : SparseSpectrum(plant_);
    std::vector<double> natural = c.spectrum.natural_rad_s;
    if (factor_.Num().Degree() >= 1 || factor_.Den().Degree() >= 1) {
      for (const Complex& r : factor_.Zeros()) {
        if (std::abs(r) > 0.0) natural.push_back(std::abs(r));
      }
      for (const Complex& r : factor_.Poles()) {
        if (std::abs(r) > 0.0) natural.push_back(std::abs(r));
      }
    }
    std::sort(natural.begin(), natural.end());
    FrequencyRange& range = c.range;
    const double decades = std::pow(10.0, tol::kRangeDecades);
    if (natural.empty()) {
      range.lo_rad_s = 1.0 / decades;
      range.hi_rad_s = decades;
      range.rule = "no nonzero natural frequency known: 10^-" + locus::Format(tol::kRangeDecades) +
                   " to 10^" + locus::Format(tol::kRangeDecades) + " rad/s";
      range.certified = false;
    } else {
      range.lo_rad_s = natural.front() / decades;
      range.hi_rad_s = natural.back() * decades;
      range.rule = "10^-" + locus::Format(tol::kRangeDecades) + " x the smallest (" +
                   locus::Format(natural.front()) + ") to 10^" + locus::Format(tol::kRangeDecades) +
                   " x the largest (" + locus::Format(natural.back()) +
                   " rad/s) nonzero natural frequency of the factor's roots and the plant (" +
                   (c.spectrum.computed ? c.spectrum.how : "plant spectrum not computed") + ")";
      range.certified = c.spectrum.computed;
    }
    if (Delay() > 0.0) {
      const double top = (2 * tol::kDelayTurnsShown + 1) * std::numbers::pi / Delay();
      if (top > range.hi_rad_s) {
        range.hi_rad_s = top;
        range.rule += "; top raised to (2*" + std::to_string(tol::kDelayTurnsShown) +
                      "+1) pi / T for the delay";
      }
    }
    int raised = 0;
    while (!(MagnitudeBoundAbove(range.hi_rad_s) < 1.0) && raised < 12) {
      range.hi_rad_s *= 10.0;
      ++raised;
    }
    if (MagnitudeBoundAbove(range.hi_rad_s) < 1.0) {
      if (raised > 0) {
        range.rule += "; top raised x10^" + std::to_string(raised) + " until |L| < 1 is proven";
      }
      range.rule += "; |L| < 1 proven above the top";
    } else {
      range.hi_rad_s /= std::pow(10.0, raised);
      range.certified = false;
      range.rule += "; no bound proves |L| < 1 above the top";
    }
  });
  return cache_->range;
}

PoleFacts SparseLoop::OpenLoopPoles() const {
  PoleFacts out;
  int factor_rhp = 0;
  bool factor_axis = false;
  for (const Complex& p : factor_.Poles()) {
    const double scale = tol::kSparseAxisEigenvalue * std::max(std::abs(p), 1.0);
    if (std::abs(p.real()) <= scale) {
      if (std::abs(p) > scale) factor_axis = true;
    } else if (p.real() > 0.0) {
      ++factor_rhp;
    }
  }
  const PoleFacts& pf = plant_.Facts();
  std::optional<int> plant_rhp = pf.rhp_poles;
  std::optional<bool> plant_axis = pf.nonzero_axis_poles;
  std::string how = pf.source;
  if (!plant_rhp) {
    (void)DefaultRange();  // fills the spectrum
    if (cache_->spectrum.computed && cache_->spectrum.rhp) {
      plant_rhp = cache_->spectrum.rhp;
      plant_axis = cache_->spectrum.axis_nonzero;
      how = cache_->spectrum.how;
    }
  }
  if (plant_rhp) {
    out.rhp_poles = *plant_rhp + factor_rhp;
    out.source = "plant: " + how + "; factor: " + std::to_string(factor_rhp) +
                 " right-half-plane pole(s) from its roots";
  } else {
    out.source = "the plant's right-half-plane poles are unknown (" +
                 std::to_string(plant_.States()) + " states, above the dense limit " +
                 std::to_string(tol::kSparseDenseEigenMaxStates) + ", and not stated)";
  }
  if (plant_axis) out.nonzero_axis_poles = *plant_axis || factor_axis;
  return out;
}

std::string SparseLoop::Description() const {
  std::string d = std::to_string(plant_.States()) + "-state sparse model (" +
                  std::to_string(plant_.A().nonZeros()) + " nonzeros in A" +
                  (plant_.HasDescriptor() ? ", descriptor E" : "") + ")";
  if (!(factor_.Num().Degree() == 0 && factor_.Den().Degree() == 0 && factor_.ZpkGain() == 1.0 &&
        !factor_.HasDelay())) {
    d = factor_.ToString() + " in series with a " + d;
  }
  if (plant_.Delay() > 0.0) d += ", input delay " + locus::Format(plant_.Delay()) + " s";
  return d;
}

ResonanceSet SparseLoop::Resonances(double lo, double hi) const {
  std::call_once(cache_->resonance_once, [this] {
    Cache& c = *cache_;
    const PoleFacts& pf = plant_.Facts();
    if (pf.poles_in_band) {
      c.plant_known = true;
      c.plant_method = pf.resonance_method;
    } else if (plant_.States() <= tol::kSparseDenseEigenMaxStates) {
      c.plant_known = DensePolesAndZeros(plant_, &c.plant_poles, &c.plant_zeros);
      c.plant_method = c.plant_known ? "dense poles and zeros of the " +
                                           std::to_string(plant_.States()) + "-state plant"
                                     : "the dense eigen-solver failed";
    } else {
      c.plant_method = "the " + std::to_string(plant_.States()) +
                       "-state plant has no closed form and is above the dense limit " +
                       std::to_string(tol::kSparseDenseEigenMaxStates) +
                       ": its lightly damped poles are not known";
    }
  });
  const Cache& c = *cache_;
  ResonanceSet out;
  const auto keep = [lo, hi](const std::vector<Complex>& from, std::vector<Complex>* to) {
    for (const Complex& p : from) {
      const double w = std::abs(p.imag());
      if (w >= lo && w <= hi && p.imag() >= 0.0) to->push_back(p);
    }
  };
  if (plant_.Facts().poles_in_band) {
    out.poles = plant_.Facts().poles_in_band(lo, hi);
  } else {
    keep(c.plant_poles, &out.poles);
    keep(c.plant_zeros, &out.zeros);
  }
  keep(factor_.Poles(), &out.poles);
  keep(factor_.Zeros(), &out.zeros);
  out.certified = c.plant_known;
  out.method = c.plant_method + "; the factor's poles and zeros from its roots";
  return out;
}

SparseLoop::ValueAt SparseLoop::EvaluateAt(Complex s) const {
  ValueAt out;
  Complex gd;
  const Complex gv = evaluator_->ResponseAt(s, &gd, &out.relative_error);
  out.converged = out.relative_error <= tol::kSparseRefineTolerance;
  const TransferFunction& f = factor_;
  const Complex num = f.Num().Evaluate(s), den = f.Den().Evaluate(s);
  const Complex dnum = f.Num().Derivative().Evaluate(s), dden = f.Den().Derivative().Evaluate(s);
  const Complex delay = std::exp(-s * f.Delay());
  const Complex fv = num / den * delay;
  const Complex fd = (dnum * den - num * dden) / (den * den) * delay - f.Delay() * fv;
  out.value = fv * gv;
  out.derivative = fd * gv + fv * gd;
  return out;
}

SparseStateSpace SparseLoop::ClosedLoop(int pade_order) const {
  const double delay = Delay();
  TransferFunction f = factor_.WithDelay(delay);
  if (delay > 0.0) f = SubstitutePade(f, pade_order);
  return Feedback(Series(plant_.WithDelay(0.0), f));
}

EigenvaluesNear ClosedLoopPolesNear(const SparseLoop& loop, Complex sigma,
                                    const NearestOptions& options, int* pade_order) {
  int order = 0;
  if (loop.Delay() > 0.0) {
    for (order = 2; order < tol::kPadeMaxOrder; ++order) {
      if (Pade(loop.Delay(), order).band_rad_s >= 2.0 * std::abs(sigma)) break;
    }
  }
  if (pade_order) *pade_order = order;
  return NearestEigenvalues(loop.ClosedLoop(std::max(order, 1)), sigma, options);
}

}  // namespace locus
