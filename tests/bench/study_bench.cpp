// Points per second of a 10,000-point sweep of the row-6 loop (hess-row6, T1 from 5 s to 0.2 s
// times K_v from 0.5 to 2, 100 x 100) with the exact-delay margins (gain, phase and delay
// margins, both crossovers, Nyquist stability): on one core (the baseline) and on all cores, in
// one run, with the ratio. tests/bench/octave_sweep.sh runs the same study as an Octave loop.
//
//   build/dev/bin/study_bench                    (or --benchmark_format=json)
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "locus/study/study.hpp"

namespace {

using namespace locus::study;

const std::vector<std::string>& Measures() {
  static const std::vector<std::string> m = {
      "gain_margin",     "gain_margin_db",        "phase_margin_deg",  "delay_margin_s",
      "crossover_rad_s", "phase_crossover_rad_s", "closed_loop_stable"};
  return m;
}

double PointsPerSecond(const StudyTarget& target, const Grid& grid, int jobs) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepOptions options;
  options.jobs = jobs;
  const SweepResult r = RunSweep(target, grid, Measures(), options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(r.rows.data());
  return static_cast<double>(r.rows.size()) / s;
}

void BM_Row6Sweep10k(benchmark::State& state) {
  const StudyTarget target = StudyTarget::Load("hess-row6");
  const Grid grid =
      MakeGrid({ParseParameterAxis("T1=5:0.2:100"), ParseParameterAxis("K_v=0.5:2:100")});
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // A warm-up sweep first (page faults, lazy initialisation), then the two configurations
  // alternately, three times each; the best of each is reported, so that neither is favoured by
  // running first or by a passing load on a shared machine.
  PointsPerSecond(target,
                  MakeGrid({ParseParameterAxis("T1=5:0.2:20"), ParseParameterAxis("K_v=0.5:2:20")}),
                  cores);
  // The one-core rate is measured pinned to each CPU in turn and the fastest is kept: on a
  // virtual machine the CPUs need not be equally fast (on this project's 2-vCPU machine one ran
  // the sweep 1.6x slower than the other), and an unpinned run lands on either.
  cpu_set_t initial;
  CPU_ZERO(&initial);
  pthread_getaffinity_np(pthread_self(), sizeof(initial), &initial);
  double one = 0.0, all = 0.0;
  std::vector<double> per_cpu(static_cast<std::size_t>(cores), 0.0);
  for (auto _ : state) {
    for (int rep = 0; rep < 3; ++rep) {
      for (int cpu = 0; cpu < cores; ++cpu) {
        if (!CPU_ISSET(cpu, &initial)) continue;
        cpu_set_t only;
        CPU_ZERO(&only);
        CPU_SET(cpu, &only);
        pthread_setaffinity_np(pthread_self(), sizeof(only), &only);
        const double rate = PointsPerSecond(target, grid, 1);
        per_cpu[static_cast<std::size_t>(cpu)] =
            std::max(per_cpu[static_cast<std::size_t>(cpu)], rate);
        one = std::max(one, rate);
      }
      pthread_setaffinity_np(pthread_self(), sizeof(initial), &initial);
      all = std::max(all, PointsPerSecond(target, grid, cores));
    }
  }
  for (int cpu = 0; cpu < cores; ++cpu) {
    state.counters["points_per_s_cpu" + std::to_string(cpu)] =
        per_cpu[static_cast<std::size_t>(cpu)];
  }
  state.counters["points"] = static_cast<double>(grid.Size());
  state.counters["cores"] = cores;
  state.counters["points_per_s_1_core"] = one;
  state.counters["points_per_s_all_cores"] = all;
  state.counters["speedup"] = all / one;
}
BENCHMARK(BM_Row6Sweep10k)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
