// mass-chain:N[,key=value...] specs and parameter overrides of a mass chain.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/sparse/matrix_market.hpp"

namespace locus {

namespace {

double ParseValue(const std::string& text, const std::string& key, const std::string& input) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw InputError({.input = input, .key = key, .text = text}, "'" + text + "' is not a number");
  }
  return v;
}

}  // namespace

MassChainOptions ApplyMassChainOverrides(MassChainOptions o, const Parameters& values,
                                         const std::string& input_name) {
  for (const auto& [key, v] : values) {
    if (key == "n") {
      if (!(v >= 1.0 && v <= 50'000'000.0 && v == std::floor(v))) {
        throw InputError({.input = input_name, .key = key, .text = locus::Format(v)},
                         "n (the number of masses) must be an integer from 1 to 50000000");
      }
      o.masses = static_cast<int>(v);
    } else if (key == "m") {
      o.mass_kg = v;
    } else if (key == "k") {
      o.stiffness_n_m = v;
    } else if (key == "c") {
      o.damping_n_s_m = v;
    } else if (key == "mu") {
      o.mass_coupling = v;
    } else if (key == "gain") {
      o.gain = v;
    } else {
      throw InputError({.input = input_name, .key = key},
                       "not a mass-chain parameter (n, m, k, c, mu, gain)");
    }
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = input_name}, why);
  return o;
}

MassChainOptions ParseMassChainSpec(const std::string& text, const std::string& input_name,
                                    std::string* pilot) {
  MassChainOptions o;
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (parts.empty() || parts[0].empty() ||
      parts[0].find_first_not_of("0123456789") != std::string::npos || parts[0].size() > 8) {
    throw InputError({.input = input_name, .text = text},
                     "expected mass-chain:N[,key=value...] with N the number of masses");
  }
  o.masses = std::stoi(parts[0]);
  const std::set<std::string> keys = {"m", "k", "c", "mu", "ends", "output", "gain", "pilot"};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::size_t eq = parts[i].find('=');
    const std::string key = parts[i].substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : parts[i].substr(eq + 1);
    if (eq == std::string::npos || !keys.contains(key)) {
      throw InputError({.input = input_name, .key = key, .text = parts[i]},
                       "expected key=value with key one of m, k, c, mu, ends, output, gain, pilot");
    }
    if (key == "ends") {
      if (value != "fixed" && value != "free") {
        throw InputError({.input = input_name, .key = key, .text = value},
                         "ends must be fixed or free");
      }
      o.free_ends = value == "free";
    } else if (key == "output") {
      if (value != "position" && value != "velocity") {
        throw InputError({.input = input_name, .key = key, .text = value},
                         "output must be position or velocity");
      }
      o.velocity_output = value == "velocity";
    } else if (key == "pilot") {
      if (pilot == nullptr) {
        throw InputError({.input = input_name, .key = key}, "pilot= is not accepted here");
      }
      *pilot = value;
    } else {
      const double v = ParseValue(value, key, input_name);
      if (key == "m") o.mass_kg = v;
      if (key == "k") o.stiffness_n_m = v;
      if (key == "c") o.damping_n_s_m = v;
      if (key == "mu") o.mass_coupling = v;
      if (key == "gain") o.gain = v;
    }
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = input_name, .text = text}, why);
  return o;
}

}  // namespace locus
