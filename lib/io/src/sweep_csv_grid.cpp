#include "sweep_csv_grid.hpp"

#include <cstdio>
#include <sstream>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/study/tolerances.hpp"

namespace locus::io::detail {
namespace {

constexpr const char* kPrefix = "# locus sweep shard ";

std::string Exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

[[noreturn]] void Fail(const std::string& name, const std::string& what) {
  throw InputError({.input = name, .line = 1},
                   "the grid line " + what + ": not a shard written by locus sweep --shard");
}

}  // namespace

std::string SweepCsvGridLine(const study::SweepResult& r) {
  if (r.shard_count <= 1) return "";
  std::string out = kPrefix + std::to_string(r.shard_index) + "/" + std::to_string(r.shard_count) +
                    ", points " + std::to_string(r.first_point) + ".." +
                    std::to_string(r.end_point) + " of " + std::to_string(r.grid.Size()) +
                    ", grid: ";
  for (std::size_t a = 0; a < r.grid.axes.size(); ++a) {
    const study::ParameterAxis& ax = r.grid.axes[a];
    if (a > 0) out += "; ";
    out += r.parameter_columns[a] + (ax.log ? " log " : " lin ") + Exact(ax.start) + " " +
           Exact(ax.stop) + " " + std::to_string(ax.count);
  }
  return out;
}

bool IsSweepCsvGridLine(const std::string& line) {
  return line.rfind(kPrefix, 0) == 0;
}

SweepCsvShard ParseSweepCsvGridLine(const std::string& line, const std::string& name) {
  SweepCsvShard s;
  const std::string body = line.substr(std::string(kPrefix).size());
  const auto grid_at = body.find(", grid: ");
  if (grid_at == std::string::npos) Fail(name, "has no 'grid:' part");
  unsigned long long first = 0, end = 0, total = 0;
  int index = 0, count = 0, used = 0;
  const std::string head = body.substr(0, grid_at);
  if (std::sscanf(head.c_str(), "%d/%d, points %llu..%llu of %llu%n", &index, &count, &first, &end,
                  &total, &used) != 5 ||
      static_cast<std::size_t>(used) != head.size()) {
    Fail(name, "does not read 'I/N, points FIRST..END of TOTAL'");
  }
  if (count < 2 || index < 1 || index > count) Fail(name, "has a shard index outside 1..N");
  s.index = index;
  s.count = count;
  s.first = static_cast<std::size_t>(first);
  s.end = static_cast<std::size_t>(end);
  s.total = static_cast<std::size_t>(total);
  s.grid_text = body.substr(grid_at + 8);
  std::istringstream axes(s.grid_text);
  std::string part;
  double size = 1.0;
  while (std::getline(axes, part, ';')) {
    std::istringstream words(part);
    study::ParameterAxis ax;
    std::string spacing, extra;
    long long n = 0;
    if (!(words >> ax.name >> spacing >> ax.start >> ax.stop >> n) || (words >> extra) ||
        (spacing != "lin" && spacing != "log")) {
      Fail(name,
           "has an axis that does not read 'COLUMN lin|log START STOP COUNT': '" + part + "'");
    }
    if (n < 1 || n > 100000000) Fail(name, "has an axis count outside 1..1e8");
    ax.count = static_cast<int>(n);
    ax.log = spacing == "log";
    size *= static_cast<double>(n);
    if (size > tol::kStudyMaxGridPoints) Fail(name, "describes a grid larger than a sweep makes");
    s.grid.axes.push_back(ax);
  }
  if (s.grid.axes.empty()) Fail(name, "has no axis");
  if (size != static_cast<double>(s.total)) {
    Fail(name, "says " + std::to_string(s.total) + " points, the product of its axis counts is " +
                   Exact(size));
  }
  const auto [want_first, want_end] = study::ShardRange(s.total, s.index, s.count);
  if (s.first != want_first || s.end != want_end) {
    Fail(name, "gives points " + std::to_string(s.first) + ".." + std::to_string(s.end) +
                   ", shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " of " +
                   std::to_string(s.total) + " has " + std::to_string(want_first) + ".." +
                   std::to_string(want_end));
  }
  for (const auto& ax : s.grid.axes) s.grid.values.push_back(ax.Values());
  return s;
}

}  // namespace locus::io::detail
