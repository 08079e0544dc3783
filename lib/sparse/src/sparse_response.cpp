// Frequency response of sparse models through KLU: one symbolic analysis; per frequency one
// refactorization with the pivots of its bucket's anchor frequency, the solves fused into it
// (sparse_refactor.hpp), a fresh KLU factorization and solve where those pivots are poor;
// threads over sorted frequencies.
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "sparse_klu.hpp"
#include "sparse_refactor.hpp"
#include "sparse_refine.hpp"

namespace locus {

using detail::NumericFactor;
using detail::PencilPattern;
using detail::PivotedLu;
using detail::SparseMatrixC;
using Eigen::Index;

namespace {

// Anchor frequencies per decade: w in [10^(i/k), 10^((i+1)/k)) is refactored with the pivots of
// KLU at the bucket's geometric middle 10^((i+1/2)/k) (the middle, not an end, so that a round
// frequency that is a pole of an undamped model is no anchor). Two per decade: on the
// 10,000-state chains of the benchmark the pivots of one anchor keep |l| <= 100 across its
// bucket at all but a few frequencies (sparse_bench prints the counts).
constexpr double kAnchorsPerDecade = 2.0;

double AnchorOf(double w) {
  if (w == 0.0 || !std::isfinite(w)) return w;
  const double bucket = std::floor(kAnchorsPerDecade * std::log10(std::abs(w)));
  return std::copysign(std::pow(10.0, (bucket + 0.5) / kAnchorsPerDecade), w);
}

}  // namespace

struct SparseFrequencyEvaluator::Impl {
  SparseStateSpace model;
  SparseMatrixC pattern;
  std::vector<double> re, im;  // the pattern's values: jwE - A = re + j w im per slot
  klu_symbolic* symbolic = nullptr;
  klu_common common{};
  std::unique_ptr<detail::PencilRows> rows;  // for the residuals of KLU's solves
  std::vector<int> c_nz;                     // C's nonzeros
  mutable std::atomic<long> factor_nonzeros{0}, factor_flops{0};
  mutable std::atomic<long> fresh{0}, refactored{0}, fallbacks{0};
  mutable std::atomic<long> refined{0}, refinement_steps{0}, unconverged{0};

  // One thread's factorizations: the anchor's pivots, and KLU's numeric object that chooses
  // them (and factors a fallback frequency).
  struct Worker {
    Worker(klu_symbolic* symbolic, const SparseMatrixC& pattern) : klu(symbolic, pattern) {}
    NumericFactor klu;
    double anchor = std::numeric_limits<double>::quiet_NaN();  // NaN: none captured
    PivotedLu at_anchor;
    std::vector<double> interleaved;
    std::vector<Complex> x, r;  // KLU's refinement: the iterate and the residual
  };
  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<Worker>> pool;

  // A worker from the pool (one whose anchor is `anchor` when there is one), or a new one.
  std::unique_ptr<Worker> Take(double anchor) const {
    std::lock_guard<std::mutex> lock(pool_mutex);
    if (pool.empty()) return std::make_unique<Worker>(symbolic, pattern);
    auto it =
        std::find_if(pool.begin(), pool.end(), [&](const auto& w) { return w->anchor == anchor; });
    if (it == pool.end()) it = pool.end() - 1;
    std::unique_ptr<Worker> w = std::move(*it);
    pool.erase(it);
    return w;
  }
  void Give(std::unique_ptr<Worker> w) const {
    std::lock_guard<std::mutex> lock(pool_mutex);
    pool.push_back(std::move(w));
  }

  // KLU's partial pivoting at w, captured in *lu; false when jwE - A is singular there.
  bool Pivot(Worker* worker, double w, PivotedLu* lu) const {
    lu->Invalidate();
    fresh.fetch_add(1, std::memory_order_relaxed);
    const Complex* z = pattern.valuePtr();
    NumericFactor& f = worker->klu;
    if (!f.Factor([&](std::size_t k) { return Complex(z[k].real(), w * z[k].imag()); })) {
      return false;
    }
    return lu->Capture(pattern.outerIndexPtr(), pattern.innerIndexPtr(), re.data(), im.data(),
                       model.B().data(), model.C().data(), symbolic, f.Numeric(), f.Common());
  }

  // (C x + D) times the delay, for C x given.
  Complex Output(Complex cx, double w) const {
    return (cx + model.D()) * std::exp(Complex(0.0, -w * model.Delay()));
  }

  void Record(const detail::RefineOutcome& outcome, double* estimate) const {
    refined.fetch_add(1, std::memory_order_relaxed);
    refinement_steps.fetch_add(outcome.steps, std::memory_order_relaxed);
    if (!outcome.converged) unconverged.fetch_add(1, std::memory_order_relaxed);
    *estimate = outcome.estimate;
  }

  // The method before refactorization: KLU's factorization and solve at w; with `refine`,
  // refined by double-double residuals and KLU's solves (sparse_refine.hpp).
  Complex EvaluateFresh(Worker* worker, double w, bool refine, double* estimate) const {
    const int n = model.States();
    const auto un = static_cast<std::size_t>(n);
    const Complex* z = pattern.valuePtr();
    *estimate = std::numeric_limits<double>::quiet_NaN();
    fresh.fetch_add(1, std::memory_order_relaxed);
    NumericFactor& f = worker->klu;
    if (!f.Factor([&](std::size_t k) { return Complex(z[k].real(), w * z[k].imag()); })) {
      const double inf = std::numeric_limits<double>::infinity();
      return {inf, inf};
    }
    factor_nonzeros.store(f.Nonzeros());
    std::vector<double>& buffer = worker->interleaved;
    buffer.assign(2 * un, 0.0);
    for (int i = 0; i < n; ++i) buffer[2 * static_cast<std::size_t>(i)] = model.B()(i);
    f.Solve(&buffer, n);
    std::vector<Complex>& x = worker->x;
    x.resize(un);
    for (std::size_t i = 0; i < un; ++i) x[i] = Complex(buffer[2 * i], buffer[2 * i + 1]);
    const double* c = model.C().data();
    if (!refine) {
      Complex cx(0.0, 0.0);
      for (const int i : c_nz) cx += c[i] * x[static_cast<std::size_t>(i)];
      return Output(cx, w);
    }
    const detail::RefineOutcome outcome = detail::RefineSolve(
        &f, *rows, Complex(0.0, w), model.B().data(), nullptr, c_nz, c, &x, &buffer, &worker->r);
    Record(outcome, estimate);
    return Output(detail::CompensatedDot(c_nz, c, x.data()), w);
  }

  // out[i] = G(j w[i]) for i < count (count <= PivotedLu::kLanes), estimate[i] its estimated
  // relative error (SparseResponseAccuracy::estimate): with `refactor`, the w[i] must share one
  // anchor (AnchorOf); they are refactored together with its pivots.
  void Evaluate(Worker* worker, const double* w, int count, Complex* out, double* estimate,
                bool refactor, bool refine) const {
    const int n = model.States();
    if (n == 0 || !refactor || !std::isfinite(w[0])) {
      for (int i = 0; i < count; ++i) {
        out[i] = Evaluate(worker, w[i], &estimate[i], refactor, refine);
      }
      return;
    }
    const double anchor = AnchorOf(w[0]);
    if (!(worker->anchor == anchor)) {
      worker->anchor = anchor;
      Pivot(worker, anchor, &worker->at_anchor);  // invalid when singular at the anchor
    }
    PivotedLu& lu = worker->at_anchor;
    bool ok[PivotedLu::kLanes] = {};
    detail::RefineOutcome outcome[PivotedLu::kLanes];
    if (lu.Valid()) {
      lu.Transfer(w, count, out, ok);
      factor_nonzeros.store(lu.Nonzeros());
      factor_flops.store(lu.Flops());
      if (refine && std::any_of(ok, ok + count, [](bool b) { return b; })) {
        lu.Refine(w, count, ok, out, outcome);
      }
    }
    for (int i = 0; i < count; ++i) {
      if (ok[i]) {
        refactored.fetch_add(1, std::memory_order_relaxed);
        out[i] = Output(out[i], w[i]);
        estimate[i] = std::numeric_limits<double>::quiet_NaN();
        if (refine) Record(outcome[i], &estimate[i]);
      } else {
        // The anchor's pivots fail at w: KLU's partial pivoting at w itself. The anchor's
        // factor stays captured in `lu` for the next frequencies of the bucket.
        fallbacks.fetch_add(1, std::memory_order_relaxed);
        out[i] = EvaluateFresh(worker, w[i], refine, &estimate[i]);
      }
    }
  }

  Complex Evaluate(Worker* worker, double w, double* estimate, bool refactor = true,
                   bool refine = true) const {
    const int n = model.States();
    *estimate = std::numeric_limits<double>::quiet_NaN();
    if (n == 0) return Output(Complex(0.0, 0.0), w);
    if (!std::isfinite(w)) return {std::numeric_limits<double>::quiet_NaN(), 0.0};
    if (!refactor) return EvaluateFresh(worker, w, refine, estimate);
    Complex y;
    Evaluate(worker, &w, 1, &y, estimate, true, refine);
    return y;
  }
};

namespace {

// Every fresh klu_z_factor allocates the LU factors and klu_z_free_numeric frees them.
// Above glibc's mmap threshold (128 KB at first; about 1,000 states of the chain) each of those
// is an mmap/munmap pair: the fresh pages fault in and, with worker threads, every munmap
// flushes the TLB of the other cores (perf: about half of the time in the kernel at 1,000
// states). Pinning the threshold at glibc's own dynamic maximum (32 MB on 64-bit) keeps the
// factors on the heap, where the next frequency reuses them; the trim threshold is raised with
// it so that the heap top is not returned to the system after every frequency. Process-wide,
// set once, only when SparseFrequencyEvaluator is used.
constexpr int kMmapThresholdBytes = 32 * 1024 * 1024;

void KeepFactorsOnTheHeap() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
    mallopt(M_TRIM_THRESHOLD, 2 * kMmapThresholdBytes);
  });
}

}  // namespace

SparseFrequencyEvaluator::SparseFrequencyEvaluator(const SparseStateSpace& g)
    : impl_(std::make_unique<Impl>()) {
  KeepFactorsOnTheHeap();
  impl_->model = g;
  if (g.States() == 0) return;
  impl_->pattern = PencilPattern(g);
  impl_->rows = std::make_unique<detail::PencilRows>(impl_->pattern);
  for (int i = 0; i < g.States(); ++i) {
    if (g.C()(i) != 0.0) impl_->c_nz.push_back(i);
  }
  const Complex* z = impl_->pattern.valuePtr();
  for (Index k = 0; k < impl_->pattern.nonZeros(); ++k) {
    impl_->re.push_back(z[k].real());
    impl_->im.push_back(z[k].imag());
  }
  klu_defaults(&impl_->common);
  // One block (no block triangular form): PivotedLu refactors the whole matrix as one.
  impl_->common.btf = 0;
  impl_->symbolic = klu_analyze(g.States(), const_cast<int*>(impl_->pattern.outerIndexPtr()),
                                const_cast<int*>(impl_->pattern.innerIndexPtr()), &impl_->common);
  if (impl_->symbolic == nullptr) {
    throw NumericalError("KLU could not analyse the " + std::to_string(g.States()) +
                         "-state pencil jwE - A (status " + std::to_string(impl_->common.status) +
                         ")");
  }
}

SparseFrequencyEvaluator::~SparseFrequencyEvaluator() {
  if (impl_ && impl_->symbolic != nullptr) klu_free_symbolic(&impl_->symbolic, &impl_->common);
}

const SparseStateSpace& SparseFrequencyEvaluator::Model() const {
  return impl_->model;
}

long SparseFrequencyEvaluator::FactorNonzeros() const {
  return impl_->factor_nonzeros.load();
}

long SparseFrequencyEvaluator::FactorFlops() const {
  return impl_->factor_flops.load();
}

SparseFrequencyEvaluator::FactorCounts SparseFrequencyEvaluator::Counts() const {
  return {.fresh = impl_->fresh.load(),
          .refactored = impl_->refactored.load(),
          .fallbacks = impl_->fallbacks.load(),
          .refined = impl_->refined.load(),
          .refinement_steps = impl_->refinement_steps.load(),
          .unconverged = impl_->unconverged.load()};
}

Complex SparseFrequencyEvaluator::Response(double omega_rad_s, double* error_estimate) const {
  std::unique_ptr<Impl::Worker> worker = impl_->Take(AnchorOf(omega_rad_s));
  double estimate = 0.0;
  const Complex y = impl_->Evaluate(worker.get(), omega_rad_s, &estimate);
  impl_->Give(std::move(worker));
  if (error_estimate != nullptr) *error_estimate = estimate;
  return y;
}

Complex SparseFrequencyEvaluator::ResponseAt(Complex s, Complex* derivative,
                                             double* error_estimate) const {
  const Impl& im = *impl_;
  const SparseStateSpace& g = im.model;
  const int n = g.States();
  const auto un = static_cast<std::size_t>(n);
  std::unique_ptr<Impl::Worker> worker = im.Take(std::numeric_limits<double>::quiet_NaN());
  NumericFactor& f = worker->klu;
  const Complex* z = im.pattern.valuePtr();
  // Z = -A + jE slot by slot: sE - A = Re Z + s Im Z.
  if (!f.Factor([&](std::size_t k) { return z[k].real() + s * z[k].imag(); })) {
    im.Give(std::move(worker));
    throw NumericalError("sE - A is singular at s = " + locus::Format(s) + " (a pole)");
  }
  std::vector<double>& buffer = worker->interleaved;
  buffer.assign(2 * un, 0.0);
  for (std::size_t i = 0; i < un; ++i) buffer[2 * i] = g.B()(static_cast<Eigen::Index>(i));
  f.Solve(&buffer, n);
  std::vector<Complex>& x = worker->x;
  x.resize(un);
  for (std::size_t i = 0; i < un; ++i) x[i] = Complex(buffer[2 * i], buffer[2 * i + 1]);
  const double* c = g.C().data();
  const detail::RefineOutcome outcome = detail::RefineSolve(&f, *im.rows, s, g.B().data(), nullptr,
                                                            im.c_nz, c, &x, &buffer, &worker->r);
  const Complex gv = detail::CompensatedDot(im.c_nz, c, x.data()) + g.D();
  // y = (sE - A)^-1 E x, refined the same way (E x rounded to double first), dG/ds = -C y.
  std::vector<double> ex_re(un), ex_im(un);
  for (std::size_t i = 0; i < un; ++i) {
    ex_re[i] = x[i].real();
    ex_im[i] = x[i].imag();
  }
  if (g.HasDescriptor()) {
    const Eigen::VectorXd er = g.E() * Eigen::Map<const Eigen::VectorXd>(ex_re.data(), n);
    const Eigen::VectorXd ei = g.E() * Eigen::Map<const Eigen::VectorXd>(ex_im.data(), n);
    Eigen::Map<Eigen::VectorXd>(ex_re.data(), n) = er;
    Eigen::Map<Eigen::VectorXd>(ex_im.data(), n) = ei;
  }
  for (std::size_t i = 0; i < un; ++i) {
    buffer[2 * i] = ex_re[i];
    buffer[2 * i + 1] = ex_im[i];
  }
  f.Solve(&buffer, n);
  for (std::size_t i = 0; i < un; ++i) x[i] = Complex(buffer[2 * i], buffer[2 * i + 1]);
  detail::RefineSolve(&f, *im.rows, s, ex_re.data(), ex_im.data(), im.c_nz, c, &x, &buffer,
                      &worker->r);
  const Complex gd = -detail::CompensatedDot(im.c_nz, c, x.data());
  im.Give(std::move(worker));
  const Complex delay = std::exp(-s * g.Delay());
  *derivative = (gd - g.Delay() * gv) * delay;
  if (error_estimate != nullptr) *error_estimate = outcome.estimate;
  return gv * delay;
}

namespace {

void Summarize(const std::vector<double>& omega, SparseResponseAccuracy* accuracy) {
  accuracy->unconverged = 0;
  accuracy->worst_estimate = 0.0;
  accuracy->worst_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  accuracy->message.clear();
  for (std::size_t i = 0; i < omega.size(); ++i) {
    const double e = accuracy->estimate[i];
    if (std::isnan(e)) continue;
    if (!(e <= tol::kSparseRefineTolerance)) ++accuracy->unconverged;
    if (!(e <= accuracy->worst_estimate)) {
      accuracy->worst_estimate = e;
      accuracy->worst_omega_rad_s = omega[i];
    }
  }
  if (accuracy->unconverged > 0) {
    accuracy->message =
        "iterative refinement did not reach " + locus::Format(tol::kSparseRefineTolerance, 3) +
        " at " + std::to_string(accuracy->unconverged) + " of " + std::to_string(omega.size()) +
        " frequencies; worst estimated relative error " +
        locus::Format(accuracy->worst_estimate, 3) + " at " +
        locus::Format(accuracy->worst_omega_rad_s, 6) + " rad/s";
  }
}

}  // namespace

std::vector<Complex> SparseFrequencyEvaluator::Responses(const std::vector<double>& omega_rad_s,
                                                         const SparseResponseOptions& options,
                                                         SparseResponseAccuracy* accuracy) const {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "SparseResponseOptions"}, why);
  std::vector<Complex> out(omega_rad_s.size());
  std::vector<double> local_estimate;
  std::vector<double>& estimate = accuracy != nullptr ? accuracy->estimate : local_estimate;
  estimate.assign(out.size(), std::numeric_limits<double>::quiet_NaN());
  if (out.empty()) {
    if (accuracy != nullptr) Summarize(omega_rad_s, accuracy);
    return out;
  }
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, static_cast<int>(out.size()));
  if (impl_->model.States() < 64) threads = 1;  // a thread costs more than such a solve
  // Ascending frequencies, cut into one contiguous run per thread: neighbours share an anchor.
  // Every value depends on its frequency only (the anchor's pivots or a fresh factorization),
  // not on the order, the runs or the thread count.
  std::vector<std::size_t> order(out.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return omega_rad_s[a] < omega_rad_s[b]; });
  auto work = [&](std::size_t begin, std::size_t end) {
    if (begin >= end) return;
    std::unique_ptr<Impl::Worker> worker = impl_->Take(AnchorOf(omega_rad_s[order[begin]]));
    // Runs of up to PivotedLu::kLanes frequencies with one anchor, refactored together.
    double w[PivotedLu::kLanes], e[PivotedLu::kLanes];
    Complex y[PivotedLu::kLanes];
    for (std::size_t i = begin; i < end;) {
      const double anchor = AnchorOf(omega_rad_s[order[i]]);
      int count = 0;
      while (i + static_cast<std::size_t>(count) < end && count < PivotedLu::kLanes &&
             AnchorOf(omega_rad_s[order[i + static_cast<std::size_t>(count)]]) == anchor) {
        w[count] = omega_rad_s[order[i + static_cast<std::size_t>(count)]];
        ++count;
      }
      if (count == 0) {  // w is NaN: no anchor equals its own
        w[0] = omega_rad_s[order[i]];
        count = 1;
      }
      impl_->Evaluate(worker.get(), w, count, y, e, options.refactor, options.refine);
      for (int k = 0; k < count; ++k) {
        out[order[i + static_cast<std::size_t>(k)]] = y[k];
        estimate[order[i + static_cast<std::size_t>(k)]] = e[k];
      }
      i += static_cast<std::size_t>(count);
    }
    impl_->Give(std::move(worker));
  };
  const std::size_t count = out.size();
  if (threads == 1) {
    work(0, count);
    if (accuracy != nullptr) Summarize(omega_rad_s, accuracy);
    return out;
  }
  std::vector<std::thread> runners;
  const auto t_count = static_cast<std::size_t>(threads);
  runners.reserve(t_count);
  for (std::size_t t = 0; t < t_count; ++t) {
    runners.emplace_back(work, t * count / t_count, (t + 1) * count / t_count);
  }
  for (auto& th : runners) th.join();
  if (accuracy != nullptr) Summarize(omega_rad_s, accuracy);
  return out;
}

}  // namespace locus
