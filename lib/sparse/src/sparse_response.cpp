// Frequency response of sparse models through KLU: one symbolic analysis, one complex numeric
// factorization per frequency, threads over frequencies.
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "sparse_klu.hpp"

namespace locus {

using detail::NumericFactor;
using detail::PencilPattern;
using detail::SparseMatrixC;
using Eigen::Index;

struct SparseFrequencyEvaluator::Impl {
  SparseStateSpace model;
  SparseMatrixC pattern;
  klu_symbolic* symbolic = nullptr;
  klu_common common{};
  mutable std::atomic<long> factor_nonzeros{0};

  Complex Evaluate(NumericFactor* f, std::vector<double>* x, double w) const {
    const int n = model.States();
    const Complex delay = std::exp(Complex(0.0, -w * model.Delay()));
    if (n == 0) return model.D() * delay;
    const Complex* z = pattern.valuePtr();
    const bool ok = f->Factor([&](std::size_t k) { return Complex(z[k].real(), w * z[k].imag()); });
    if (!ok) {
      const double inf = std::numeric_limits<double>::infinity();
      return {inf, inf};
    }
    factor_nonzeros.store(f->Nonzeros());
    x->assign(2 * static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) (*x)[2 * static_cast<std::size_t>(i)] = model.B()(i);
    f->Solve(x, n);
    Complex y(model.D(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double c = model.C()(i);
      if (c != 0.0) {
        y += c * Complex((*x)[2 * static_cast<std::size_t>(i)],
                         (*x)[2 * static_cast<std::size_t>(i) + 1]);
      }
    }
    return y * delay;
  }
};

namespace {

// Every frequency's klu_z_factor allocates the LU factors and klu_z_free_numeric frees them.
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
  klu_defaults(&impl_->common);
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

Complex SparseFrequencyEvaluator::Response(double omega_rad_s) const {
  NumericFactor f(impl_->symbolic, impl_->pattern);
  std::vector<double> x;
  return impl_->Evaluate(&f, &x, omega_rad_s);
}

std::vector<Complex> SparseFrequencyEvaluator::Responses(
    const std::vector<double>& omega_rad_s, const SparseResponseOptions& options) const {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "SparseResponseOptions"}, why);
  std::vector<Complex> out(omega_rad_s.size());
  if (out.empty()) return out;
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, static_cast<int>(out.size()));
  if (impl_->model.States() < 64) threads = 1;  // a thread costs more than such a solve
  auto work = [&](std::size_t begin, std::size_t step) {
    NumericFactor f(impl_->symbolic, impl_->pattern);
    std::vector<double> x;
    for (std::size_t i = begin; i < out.size(); i += step) {
      out[i] = impl_->Evaluate(&f, &x, omega_rad_s[i]);
    }
  };
  if (threads == 1) {
    work(0, 1);
    return out;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back(work, static_cast<std::size_t>(t), static_cast<std::size_t>(threads));
  }
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace locus
