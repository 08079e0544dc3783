#include "locus/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace locus {

std::string InputLocation::Describe() const {
  std::string out = input.empty() ? std::string("input") : input;
  if (line) {
    out += ":" + std::to_string(*line);
    if (column) out += ":" + std::to_string(*column);
  }
  if (position) out += ", position " + std::to_string(*position);
  if (!key.empty()) out += ", key '" + key + "'";
  if (!text.empty()) out += " ('" + text + "')";
  return out;
}

InputError::InputError(InputLocation where, const std::string& message)
    : std::runtime_error(where.Describe() + ": " + message),
      where_(std::move(where)),
      message_(message) {}

InputError::InputError(const std::string& message)
    : std::runtime_error(message), message_(message) {}

namespace detail {
void AssertFail(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "locus: internal invariant broken at %s:%d: %s (%s)\n", file, line, msg,
               expr);
  std::abort();
}
}  // namespace detail

}  // namespace locus
