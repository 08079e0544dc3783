#include "locus/io/study_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "locus/core/error.hpp"
#include "locus/study/study.hpp"
#include "locus/study/tolerances.hpp"
#include "sweep_csv_grid.hpp"

namespace locus::io {
namespace {

using Json = nlohmann::ordered_json;
using detail::IsSweepCsvGridLine;
using detail::ParseSweepCsvGridLine;
using detail::SweepCsvGridLine;
using detail::SweepCsvShard;

std::string CsvNumber(double x) {
  if (std::isnan(x)) return "";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string CsvText(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

Json JsonNumber(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

/// Splits one CSV line into fields (quotes as CsvText writes them).
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::size_t ParseIndex(const std::string& text, const std::string& name, std::size_t line) {
  const bool ok = !text.empty() && text.size() <= 12 &&
                  text.find_first_not_of("0123456789") == std::string::npos;
  if (!ok) {
    throw InputError({.input = name, .line = line, .key = "point", .text = text},
                     "the 'point' field is not a point index");
  }
  return static_cast<std::size_t>(std::stoull(text));
}

// A parameter field of a CSV row against the grid's value at its point (as the JSON rows are).
void CheckCsvParameters(const std::vector<std::string>& fields, const SweepCsvShard& shard,
                        std::size_t p, const std::string& name, std::size_t line) {
  const std::vector<double> want = shard.grid.Point(p);
  for (std::size_t a = 0; a < want.size() && a < fields.size(); ++a) {
    char* end = nullptr;
    const double got = std::strtod(fields[a].c_str(), &end);
    const bool ok = !fields[a].empty() && end == fields[a].c_str() + fields[a].size() &&
                    std::abs(got - want[a]) <= 1e-12 * std::abs(want[a]);
    if (!ok) {
      throw InputError(
          {.input = name, .line = line, .key = shard.grid.axes[a].name, .text = fields[a]},
          "point " + std::to_string(p) + " does not have the grid's value " + CsvNumber(want[a]) +
              ": not a row of the grid of its grid line");
    }
  }
}

std::string MergeCsv(const std::vector<std::string>& contents,
                     const std::vector<std::string>& names) {
  std::string header;
  std::map<std::size_t, std::string> rows;
  std::map<std::size_t, std::string> from;
  std::optional<SweepCsvShard> first_shard;  // of names[0], when it has a grid line
  std::map<int, std::string> shard_files;    // index -> file
  for (std::size_t f = 0; f < contents.size(); ++f) {
    std::istringstream in(contents[f]);
    std::string line;
    std::size_t number = 0;
    std::size_t point_column = 0;
    std::size_t header_fields = 0;
    std::size_t header_line = 1;
    std::optional<SweepCsvShard> shard;
    while (std::getline(in, line)) {
      ++number;
      if (number == 1 && IsSweepCsvGridLine(line)) {
        shard = ParseSweepCsvGridLine(line, names[f]);
        header_line = 2;
        if (f == 0) {
          first_shard = shard;
        } else if (!first_shard) {
          throw InputError(
              {.input = names[f], .line = 1},
              "it has a grid line and '" + names[0] + "' has none: not shards of the same sweep");
        } else if (shard->grid_text != first_shard->grid_text ||
                   shard->count != first_shard->count) {
          throw InputError({.input = names[f], .line = 1},
                           "its grid (" + shard->grid_text + ", " + std::to_string(shard->count) +
                               " shards) differs from that of '" + names[0] + "' (" +
                               first_shard->grid_text + ", " + std::to_string(first_shard->count) +
                               " shards): not a shard of the same sweep");
        }
        const auto [at, fresh] = shard_files.emplace(shard->index, names[f]);
        if (!fresh) {
          throw InputError({.input = names[f], .line = 1},
                           "it is shard " + std::to_string(shard->index) + "/" +
                               std::to_string(shard->count) + ", as '" + at->second +
                               "' is: the shards overlap");
        }
        continue;
      }
      if (number == header_line) {
        if (header_line == 1 && first_shard) {
          throw InputError({.input = names[f], .line = 1},
                           "it has no grid line ('# locus sweep shard I/N, ...') and '" + names[0] +
                               "' has one: not shards of the same sweep");
        }
        if (f == 0) {
          header = line;
        } else if (line != header) {
          throw InputError(
              {.input = names[f], .line = number},
              "its header differs from that of '" + names[0] + "': not a shard of the same sweep");
        }
        const auto cols = CsvFields(line);
        const auto it = std::find(cols.begin(), cols.end(), "point");
        if (it == cols.end()) {
          throw InputError({.input = names[f], .line = number},
                           "no 'point' column: not a CSV written by locus sweep");
        }
        point_column = static_cast<std::size_t>(it - cols.begin());
        header_fields = cols.size();
        if (shard && point_column < shard->grid.axes.size()) {
          throw InputError({.input = names[f], .line = number},
                           "fewer columns before 'point' than the grid line's axes");
        }
        continue;
      }
      if (line.empty()) continue;
      const auto fields = CsvFields(line);
      if (fields.size() != header_fields) {
        throw InputError({.input = names[f], .line = number},
                         "the row has " + std::to_string(fields.size()) + " fields, the header " +
                             std::to_string(header_fields) + ": not a row written by locus sweep");
      }
      const std::size_t p = ParseIndex(fields[point_column], names[f], number);
      if (shard) {
        if (p < shard->first || p >= shard->end) {
          throw InputError({.input = names[f], .line = number},
                           "point " + std::to_string(p) + " is outside the points " +
                               std::to_string(shard->first) + ".." + std::to_string(shard->end) +
                               " of shard " + std::to_string(shard->index) + "/" +
                               std::to_string(shard->count) + " (its grid line)");
        }
        CheckCsvParameters(fields, *shard, p, names[f], number);
      }
      if (!rows.emplace(p, line).second) {
        throw InputError(
            {.input = names[f], .line = number},
            "point " + std::to_string(p) + " is also in '" + from[p] + "': the shards overlap");
      }
      from[p] = names[f];
    }
    if (number == 0) throw InputError({.input = names[f]}, "the file is empty");
    if (number < header_line) throw InputError({.input = names[f]}, "the file has no header");
  }
  if (first_shard) {
    for (int i = 1; i <= first_shard->count; ++i) {
      if (!shard_files.count(i)) {
        const auto [a, b] = study::ShardRange(first_shard->total, i, first_shard->count);
        throw InputError({.input = "shards"}, "shard " + std::to_string(i) + "/" +
                                                  std::to_string(first_shard->count) + " (points " +
                                                  std::to_string(a) + ".." + std::to_string(b) +
                                                  " of " + std::to_string(first_shard->total) +
                                                  ") is not given: a shard is missing");
      }
    }
  }
  std::size_t expect = 0;
  for (const auto& [p, line] : rows) {
    if (p != expect) {
      throw InputError({.input = "shards"},
                       "point " + std::to_string(expect) + " is in no shard: a shard is missing");
    }
    ++expect;
  }
  if (first_shard && expect != first_shard->total) {
    throw InputError({.input = "shards"}, "point " + std::to_string(expect) + " of " +
                                              std::to_string(first_shard->total) +
                                              " is in no shard: a shard is incomplete");
  }
  std::string out = header + "\n";
  for (const auto& [p, line] : rows) out += line + "\n";
  return out;
}

[[noreturn]] void FailShard(const std::string& name, const std::string& key,
                            const std::string& message) {
  throw InputError({.input = name, .key = key}, message + ": not a shard written by locus sweep");
}

/// The grid a JSON shard's header describes ("parameters": the axes, "grid_points": their
/// product); returns grid_points.
std::size_t CheckedGrid(const Json& meta, const std::string& name, study::Grid* grid) {
  const Json& points = meta["grid_points"];
  if (!points.is_number_unsigned()) FailShard(name, "grid_points", "not a count");
  if (!meta.contains("parameters") || !meta["parameters"].is_array()) {
    FailShard(name, "parameters", "no array of parameter axes");
  }
  double size = 1.0;
  for (const Json& a : meta["parameters"]) {
    if (!a.is_object() || !a.contains("start") || !a.contains("stop") || !a.contains("count") ||
        !a["start"].is_number() || !a["stop"].is_number() || !a["count"].is_number_unsigned() ||
        !a.contains("column") || !a["column"].is_string() || !a.contains("spacing") ||
        !a["spacing"].is_string()) {
      FailShard(name, "parameters", "an axis lacks column, start, stop, count or spacing");
    }
    study::ParameterAxis axis;
    axis.name = a["column"].get<std::string>();
    axis.start = a["start"].get<double>();
    axis.stop = a["stop"].get<double>();
    const auto count = a["count"].get<std::uint64_t>();
    if (count < 1 || count > 100000000)
      FailShard(name, "parameters", "an axis count is out of range");
    axis.count = static_cast<int>(count);
    axis.log = a["spacing"].get<std::string>() == "log";
    size *= static_cast<double>(axis.count);
    if (size > tol::kStudyMaxGridPoints) {
      FailShard(name, "parameters", "the grid is larger than a sweep makes");
    }
    grid->axes.push_back(axis);
  }
  const auto total = points.get<std::uint64_t>();
  if (grid->axes.empty() || size != static_cast<double>(total)) {
    FailShard(name, "grid_points",
              "grid_points " + std::to_string(total) + " is not the product of the axis counts");
  }
  for (const auto& axis : grid->axes) grid->values.push_back(axis.Values());
  return static_cast<std::size_t>(total);
}

/// A row's point index, checked against the grid: inside it, with the grid's parameter values.
std::size_t CheckedRow(const Json& row, const study::Grid& grid, std::size_t total,
                       const std::string& name) {
  if (!row.is_object() || !row.contains("point") || !row["point"].is_number_unsigned()) {
    FailShard(name, "rows", "a row has no point index");
  }
  const auto p = row["point"].get<std::uint64_t>();
  if (p >= total) {
    FailShard(name, "rows",
              "point " + std::to_string(p) + " is outside the grid of " + std::to_string(total));
  }
  if (!row.contains("parameters") || !row["parameters"].is_object()) {
    FailShard(name, "rows", "point " + std::to_string(p) + " has no parameters");
  }
  const std::vector<double> want = grid.Point(static_cast<std::size_t>(p));
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    const std::string& column = grid.axes[a].name;
    const Json& parameters = row["parameters"];
    const bool ok =
        parameters.contains(column) && parameters[column].is_number() &&
        std::abs(parameters[column].get<double>() - want[a]) <= 1e-12 * std::abs(want[a]);
    if (!ok) {
      FailShard(name, "rows",
                "point " + std::to_string(p) + " does not have the grid's value " +
                    std::to_string(want[a]) + " of " + column);
    }
  }
  return static_cast<std::size_t>(p);
}

std::string MergeJson(const std::vector<std::string>& contents,
                      const std::vector<std::string>& names) {
  Json meta;
  std::vector<std::pair<std::size_t, Json>> rows;
  std::size_t total = 0;
  study::Grid grid;
  for (std::size_t f = 0; f < contents.size(); ++f) {
    Json j;
    try {
      j = Json::parse(contents[f]);
    } catch (const std::exception& e) {
      throw InputError({.input = names[f]}, std::string("not JSON: ") + e.what());
    }
    if (!j.is_object() || !j.contains("rows") || !j.contains("grid_points") ||
        !j.contains("shard")) {
      throw InputError({.input = names[f]}, "not a JSON output of locus sweep");
    }
    Json m = j;
    m.erase("rows");
    m.erase("shard");
    if (f == 0) {
      meta = m;
      total = CheckedGrid(meta, names[f], &grid);
    } else if (m != meta) {
      throw InputError({.input = names[f]},
                       "its scenario, grid or measures differ from those of '" + names[0] +
                           "': not a shard of the same sweep");
    }
    if (!j["rows"].is_array()) {
      throw InputError({.input = names[f], .key = "rows"}, "'rows' is not an array");
    }
    for (auto& row : j["rows"]) {
      rows.emplace_back(CheckedRow(row, grid, total, names[f]), row);
    }
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i].first == rows[i - 1].first) {
      throw InputError({.input = "shards"},
                       "point " + std::to_string(rows[i].first) + " is in two shards");
    }
  }
  for (std::size_t i = 0; i < total; ++i) {
    if (i >= rows.size() || rows[i].first != i) {
      throw InputError({.input = "shards"}, "point " + std::to_string(i) + " of " +
                                                std::to_string(total) +
                                                " is in no shard: a shard is missing");
    }
  }
  if (rows.size() != total) {
    throw InputError({.input = "shards"}, "more rows than grid points");
  }
  Json out;
  for (auto it = meta.begin(); it != meta.end(); ++it) {
    if (it.key() == "grid_points") {
      out["grid_points"] = total;
      out["shard"] = {{"index", 1}, {"count", 1}, {"first_point", 0}, {"end_point", total}};
    } else {
      out[it.key()] = it.value();
    }
  }
  Json all = Json::array();
  for (auto& [p, row] : rows) all.push_back(std::move(row));
  out["rows"] = std::move(all);
  return out.dump(2) + "\n";
}

}  // namespace

std::string SweepToCsv(const study::SweepResult& r) {
  std::string out = SweepCsvGridLine(r);
  if (!out.empty()) out += "\n";
  for (const auto& c : r.parameter_columns) out += c + ",";
  for (const auto& c : r.measure_columns) out += c + ",";
  out += "point,error\n";
  for (const auto& row : r.rows) {
    for (double v : row.parameters) out += CsvNumber(v) + ",";
    for (std::size_t c = 0; c < row.values.size(); ++c) {
      const double v = row.values[c];
      if (study::IsBooleanColumn(r.measure_columns[c]) && !std::isnan(v)) {
        out += v != 0.0 ? "true" : "false";
      } else {
        out += CsvNumber(v);
      }
      out += ",";
    }
    out += std::to_string(row.point) + "," + CsvText(row.error) + "\n";
  }
  return out;
}

std::string SweepToJson(const study::SweepResult& r) {
  Json j;
  j["scenario"] = r.scenario;
  j["delay_model"] = r.delay_model;
  Json fixed = Json::object();
  for (const auto& [k, v] : r.fixed) fixed[k] = v;
  j["fixed"] = fixed;
  Json axes = Json::array();
  for (std::size_t a = 0; a < r.grid.axes.size(); ++a) {
    const auto& ax = r.grid.axes[a];
    axes.push_back({{"name", ax.name},
                    {"column", r.parameter_columns[a]},
                    {"start", ax.start},
                    {"stop", ax.stop},
                    {"count", ax.count},
                    {"spacing", ax.log ? "log" : "lin"}});
  }
  j["parameters"] = axes;
  j["measures"] = r.measures;
  j["columns"] = r.measure_columns;
  j["grid_points"] = r.grid.Size();
  j["shard"] = {{"index", r.shard_index},
                {"count", r.shard_count},
                {"first_point", r.first_point},
                {"end_point", r.end_point}};
  Json rows = Json::array();
  for (const auto& row : r.rows) {
    Json p = Json::object();
    for (std::size_t a = 0; a < row.parameters.size(); ++a) {
      p[r.parameter_columns[a]] = JsonNumber(row.parameters[a]);
    }
    Json v = Json::object();
    for (std::size_t c = 0; c < row.values.size(); ++c) {
      const double x = row.values[c];
      if (study::IsBooleanColumn(r.measure_columns[c]) && !std::isnan(x)) {
        v[r.measure_columns[c]] = x != 0.0;
      } else {
        v[r.measure_columns[c]] = JsonNumber(x);
      }
    }
    Json e = row.error.empty() ? Json(nullptr) : Json(row.error);
    rows.push_back({{"point", row.point}, {"parameters", p}, {"values", v}, {"error", e}});
  }
  j["rows"] = std::move(rows);
  return j.dump(2) + "\n";
}

std::string MergeSweepOutputs(const std::vector<std::string>& contents,
                              const std::vector<std::string>& names) {
  LOCUS_ASSERT(contents.size() == names.size(), "one name per input");
  if (contents.empty()) throw InputError({.input = "SHARDS"}, "no shard files given");
  const auto is_json = [](const std::string& s) {
    const auto at = s.find_first_not_of(" \t\r\n");
    return at != std::string::npos && s[at] == '{';
  };
  const bool json = is_json(contents[0]);
  for (std::size_t f = 1; f < contents.size(); ++f) {
    if (is_json(contents[f]) != json) {
      throw InputError({.input = names[f]}, std::string("is ") + (json ? "not JSON" : "JSON") +
                                                " while '" + names[0] + "' is " +
                                                (json ? "JSON" : "CSV") + ": merge one format");
    }
  }
  return json ? MergeJson(contents, names) : MergeCsv(contents, names);
}

}  // namespace locus::io
