// The reader of frequency-response data files (frd_csv.hpp).
#include "locus/scenario/frd_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/read_file.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus {
namespace {

std::string Trim(const std::string& text) {
  const std::size_t b = text.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const std::size_t e = text.find_last_not_of(" \t\r");
  return text.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

enum class Form { kDb, kLinear, kComplex };

struct Selection {
  Form form = Form::kDb;
  std::size_t omega = 0, first = 0, second = 0;  ///< field indices
  std::string first_name, second_name;
};

// The columns to read, from the header and `column`.
Selection Select(const std::vector<std::string>& header, const std::string& column,
                 const std::string& name, std::size_t line) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty()) {
      throw InputError({.input = name, .line = line},
                       "header field " + std::to_string(i + 1) + " is empty");
    }
    if (!index.emplace(header[i], i).second) {
      throw InputError({.input = name, .line = line, .key = header[i]},
                       "the header names this column twice");
    }
  }
  auto has = [&](const std::string& k) { return index.contains(k); };
  if (!has("omega_rad_s")) {
    throw InputError({.input = name, .line = line},
                     "the header has no column omega_rad_s (frequency-response data: "
                     "omega_rad_s and magnitude_db,phase_deg or magnitude,phase_deg or re,im)");
  }
  Selection s;
  s.omega = index["omega_rad_s"];
  auto pick = [&](Form form, const std::string& a, const std::string& b) {
    s.form = form;
    s.first = index[a];
    s.second = index[b];
    s.first_name = a;
    s.second_name = b;
  };
  const std::vector<std::string> named = FrdColumnNames(header);
  if (!column.empty()) {
    if (has(column + "_db") && has(column + "_deg")) {
      pick(Form::kDb, column + "_db", column + "_deg");
    } else if (has(column + "_re") && has(column + "_im")) {
      pick(Form::kComplex, column + "_re", column + "_im");
    } else {
      throw InputError({.input = name, .line = line, .key = "--column", .text = column},
                       "no columns " + column + "_db," + column + "_deg or " + column + "_re," +
                           column + "_im in the header" +
                           (named.empty() ? std::string(" (it names no such responses)")
                                          : " (its responses: " + Join(named) + ")"));
    }
    return s;
  }
  const bool db = has("magnitude_db") && has("phase_deg");
  const bool linear = has("magnitude") && has("phase_deg");
  const bool complex = has("re") && has("im");
  if (int(db) + int(linear) + int(complex) > 1) {
    throw InputError({.input = name, .line = line},
                     "the header holds more than one of magnitude_db,phase_deg / "
                     "magnitude,phase_deg / re,im: keep one");
  }
  if (db) {
    pick(Form::kDb, "magnitude_db", "phase_deg");
  } else if (linear) {
    pick(Form::kLinear, "magnitude", "phase_deg");
  } else if (complex) {
    pick(Form::kComplex, "re", "im");
  } else if (!named.empty()) {
    throw InputError(
        {.input = name, .line = line},
        "the file holds several responses (" + Join(named) + "): choose one with --column NAME");
  } else {
    throw InputError({.input = name, .line = line},
                     "the header has no response columns: expected magnitude_db,phase_deg or "
                     "magnitude,phase_deg or re,im beside omega_rad_s");
  }
  return s;
}

std::optional<double> Number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

std::vector<std::string> FrdColumnNames(const std::vector<std::string>& header) {
  const std::set<std::string> fields(header.begin(), header.end());
  std::set<std::string> out;
  for (const std::string& f : fields) {
    for (const auto& [a, b] : {std::pair<std::string, std::string>{"_db", "_deg"},
                               std::pair<std::string, std::string>{"_re", "_im"}}) {
      if (f.size() > a.size() && f.compare(f.size() - a.size(), a.size(), a) == 0) {
        const std::string stem = f.substr(0, f.size() - a.size());
        if (fields.contains(stem + b)) out.insert(stem);
      }
    }
  }
  return {out.begin(), out.end()};
}

FrequencyResponseData ParseFrdCsv(const std::string& text, const std::string& name,
                                  const std::string& column) {
  std::istringstream stream(text);
  std::string line;
  std::size_t line_no = 0, header_line = 0;
  std::vector<std::string> header;
  Selection sel;
  std::vector<double> omega, first, second;
  while (std::getline(stream, line)) {
    ++line_no;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (header.empty()) {
      header = Split(trimmed);
      header_line = line_no;
      sel = Select(header, column, name, line_no);
      continue;
    }
    const std::vector<std::string> fields = Split(trimmed);
    if (fields.size() != header.size()) {
      throw InputError({.input = name, .line = line_no},
                       "expected " + std::to_string(header.size()) +
                           " comma-separated fields (as the header), got " +
                           std::to_string(fields.size()));
    }
    if (omega.size() >= static_cast<std::size_t>(tol::kFrdMaxRows)) {
      throw InputError({.input = name, .line = line_no},
                       "more than " + std::to_string(tol::kFrdMaxRows) + " rows");
    }
    auto value = [&](std::size_t i, const std::string& key) {
      const std::optional<double> v = Number(fields[i]);
      if (!v) {
        throw InputError({.input = name, .line = line_no, .key = key, .text = fields[i]},
                         "expected a finite number");
      }
      return *v;
    };
    const double w = value(sel.omega, "omega_rad_s");
    const double a = value(sel.first, sel.first_name);
    const double b = value(sel.second, sel.second_name);
    const InputLocation at{
        .input = name, .line = line_no, .key = "omega_rad_s", .text = fields[sel.omega]};
    if (!(w > 0.0)) throw InputError(at, "the frequency must be > 0");
    if (!omega.empty() && w == omega.back()) {
      throw InputError(at, "duplicate frequency (the previous row has the same omega_rad_s)");
    }
    if (!omega.empty() && w < omega.back()) {
      throw InputError(at, "omega_rad_s must increase from row to row (the previous row has " +
                               locus::Format(omega.back()) + ")");
    }
    if (sel.form == Form::kLinear && !(a > 0.0)) {
      throw InputError(
          {.input = name, .line = line_no, .key = sel.first_name, .text = fields[sel.first]},
          "the magnitude must be > 0");
    }
    if (sel.form == Form::kComplex && a == 0.0 && b == 0.0) {
      throw InputError({.input = name, .line = line_no, .key = sel.first_name},
                       "the response is 0 (re = im = 0): its phase is not defined");
    }
    omega.push_back(w);
    first.push_back(a);
    second.push_back(b);
  }
  if (header.empty()) throw InputError({.input = name}, "the file is empty (no header line)");
  if (omega.size() < 2) {
    throw InputError({.input = name, .line = header_line},
                     "frequency-response data need at least two rows after the header, found " +
                         std::to_string(omega.size()));
  }
  const std::string label = column.empty() ? name : name + ", column " + column;
  switch (sel.form) {
    case Form::kDb:
      return FrdFromPolar(std::move(omega), std::move(first), second, label);
    case Form::kLinear:
      for (double& m : first) m = 20.0 * std::log10(m);
      return FrdFromPolar(std::move(omega), std::move(first), second, label);
    case Form::kComplex:
      break;
  }
  std::vector<Complex> response;
  for (std::size_t i = 0; i < first.size(); ++i) response.emplace_back(first[i], second[i]);
  return FrdFromComplex(std::move(omega), response, label);
}

FrequencyResponseData LoadFrdCsv(const std::string& path, const std::string& column) {
  return ParseFrdCsv(ReadRegularFile(path, "frequency-response data file"), path, column);
}

}  // namespace locus
