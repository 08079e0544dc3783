// The input CSV of `locus lsim` (time_response.hpp): header time_s,u, uniform steps from 0.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/read_file.hpp"
#include "locus/sim/time_response.hpp"
#include "locus/sim/tolerances.hpp"

namespace locus::sim {
namespace {

std::string Trim(const std::string& text) {
  const std::size_t b = text.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const std::size_t e = text.find_last_not_of(" \t\r");
  return text.substr(b, e - b + 1);
}

bool ParseNumber(const std::string& text, double* out) {
  const std::string t = Trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && errno != ERANGE && std::isfinite(*out);
}

}  // namespace

SampledInput ParseSampledInputCsv(const std::string& text, const std::string& name) {
  SampledInput in;
  std::istringstream stream(text);
  std::string line;
  std::size_t line_no = 0;
  bool header = false;
  while (std::getline(stream, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    if (!header) {
      const std::size_t comma = line.find(',');
      if (comma == std::string::npos || Trim(line.substr(0, comma)) != "time_s" ||
          Trim(line.substr(comma + 1)) != "u") {
        throw InputError({.input = name, .line = line_no, .text = line},
                         "the first line must be the header time_s,u");
      }
      header = true;
      continue;
    }
    const std::size_t comma = line.find(',');
    double t = 0.0;
    double u = 0.0;
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos ||
        !ParseNumber(line.substr(0, comma), &t) || !ParseNumber(line.substr(comma + 1), &u)) {
      throw InputError({.input = name, .line = line_no, .text = line},
                       "expected two finite numbers time_s,u");
    }
    if (in.time_s.empty() && t != 0.0) {
      throw InputError({.input = name, .line = line_no, .text = line},
                       "the first time must be 0 (the response starts at rest at t = 0)");
    }
    if (!in.time_s.empty() && !(t > in.time_s.back())) {
      throw InputError({.input = name, .line = line_no, .text = line},
                       "time_s must increase from row to row");
    }
    if (in.time_s.size() >= 2) {
      const double h0 = in.time_s[1] - in.time_s[0];
      const double expected = static_cast<double>(in.time_s.size()) * h0;
      if (std::abs(t - expected) > tol::kSimUniformStep * expected) {
        throw InputError({.input = name, .line = line_no, .text = line},
                         "time_s must be uniformly spaced (step " + locus::Format(h0) +
                             " s from the first two rows; this row should be at " +
                             locus::Format(expected) + " s)");
      }
    }
    in.time_s.push_back(t);
    in.value.push_back(u);
  }
  if (in.time_s.size() < 2) {
    throw InputError({.input = name},
                     "an input CSV needs the header time_s,u and at least two rows");
  }
  return in;
}

SampledInput LoadSampledInputCsv(const std::string& path) {
  return ParseSampledInputCsv(ReadRegularFile(path, "input file"), path);
}

}  // namespace locus::sim
