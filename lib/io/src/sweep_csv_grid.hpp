// The grid line of a sharded sweep CSV (locus sweep --shard I/N --csv): the first line of a shard,
//   # locus sweep shard I/N, points FIRST..END of TOTAL, grid: COLUMN lin|log START STOP COUNT; ...
// (numbers %.17g, axes in the CSV's column order), so that `locus merge` can check that the shards
// come from one grid and cover it. The unsharded CSV has no such line; merge writes none.
#pragma once

#include <cstddef>
#include <string>

#include "locus/study/study.hpp"

namespace locus::io::detail {

/// "# locus sweep shard ..." (no newline) for a shard of `r`; "" for an unsharded result.
std::string SweepCsvGridLine(const study::SweepResult& r);

/// True when `line` is a grid line (starts with "# locus sweep shard ").
bool IsSweepCsvGridLine(const std::string& line);

struct SweepCsvShard {
  int index = 0;          ///< I (1-based)
  int count = 0;          ///< N
  std::size_t first = 0;  ///< [first, end) of the grid's points
  std::size_t end = 0;
  std::size_t total = 0;  ///< points of the grid
  std::string grid_text;  ///< the text after "grid: ", compared between shards
  study::Grid grid;       ///< the axes (names are the CSV columns) and their values
};

/// Parses a grid line of file `name` (line 1). Throws InputError naming the file, line 1 and
/// what is wrong (a malformed part, an axis count out of range, a product that is not TOTAL,
/// a point range that is not shard I of N of TOTAL).
SweepCsvShard ParseSweepCsvGridLine(const std::string& line, const std::string& name);

}  // namespace locus::io::detail
