// Parallel sweeps (study.hpp); their CSV and JSON outputs and the merge of shards are written by
// io (locus/io/study_io.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "locus/core/error.hpp"
#include "locus/study/study.hpp"

namespace locus::study {

bool SweepOptions::IsValid(std::string* why) const {
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    if (why) *why = "shard_index must be in 1..shard_count";
    return false;
  }
  return measure.IsValid(why);
}

SweepResult RunSweep(const StudyTarget& target, const Grid& grid,
                     const std::vector<std::string>& measures, const SweepOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "sweep options"}, why);
  if (grid.axes.empty()) throw InputError({.input = "--param"}, "give at least one --param axis");
  {
    Parameters probe = options.fixed;
    for (const auto& a : grid.axes) {
      if (options.fixed.contains(a.name)) {
        throw InputError({.input = "--set", .key = a.name},
                         "'" + a.name + "' is both swept (--param) and fixed (--set)");
      }
    }
    for (std::size_t a = 0; a < grid.axes.size(); ++a) probe[grid.axes[a].name] = grid.values[a][0];
    target.CheckParameters(probe);
  }
  if (target.IsSparse() && options.measure.pade_order > 0) {
    throw InputError({.input = "--delay", .text = target.Spec()},
                     "a sparse state-space model keeps its delay exact: --delay pade:N does not "
                     "apply");
  }
  for (const auto& name : measures) {
    (void)ParseMeasureList(name, target.IsPilot());  // validates
  }
  SweepResult result;
  result.scenario = target.Spec();
  result.delay_model = options.measure.pade_order > 0
                           ? "pade:" + std::to_string(options.measure.pade_order)
                           : "exact";
  result.fixed = options.fixed;
  result.grid = grid;
  result.measures = measures;
  for (const auto& a : grid.axes)
    result.parameter_columns.push_back(target.ParameterColumn(a.name));
  result.measure_columns = MeasureColumns(measures);
  result.shard_index = options.shard_index;
  result.shard_count = options.shard_count;
  // Not a structured binding: clang 14 cannot capture one in the lambda below.
  const auto shard = ShardRange(grid.Size(), options.shard_index, options.shard_count);
  const std::size_t first = shard.first;
  const std::size_t end = shard.second;
  result.first_point = first;
  result.end_point = end;
  const std::size_t n = end - first;
  result.rows.resize(n);

  // Eigen's lazily initialised globals (cache sizes for the product blocking) must be set before
  // threads call it, else points evaluated first can differ in the last bits with --jobs.
  Eigen::initParallel();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  const auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      const std::size_t point = first + i;
      const std::vector<double> p = grid.Point(point);
      Parameters values = options.fixed;
      for (std::size_t a = 0; a < p.size(); ++a) values[grid.axes[a].name] = p[a];
      PointResult row = EvaluatePoint(target, measures, values, options.measure);
      row.point = point;
      row.parameters = p;
      result.rows[i] = std::move(row);
      done.fetch_add(1);
    }
  };
  unsigned jobs = options.jobs > 0 ? static_cast<unsigned>(options.jobs)
                                   : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(n, 1)));
  std::vector<std::thread> threads;
  if (options.progress) {
    // Every job on a worker thread; the calling thread reports progress until they finish.
    for (unsigned t = 0; t < jobs; ++t) threads.emplace_back(work);
    while (done.load() < n) {
      options.progress(done.load(), n);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& t : threads) t.join();
    options.progress(n, n);
  } else {
    for (unsigned t = 1; t < jobs; ++t) threads.emplace_back(work);
    work();
    for (auto& t : threads) t.join();
  }
  return result;
}

}  // namespace locus::study
