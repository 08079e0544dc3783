// Plain-file output shared by every command: atomic writes and JSON helpers (numbers are
// formatted by locus/core/format.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include "locus/core/format.hpp"

#include <complex>
#include <string>
#include <vector>

namespace locus::io {

/// Writes `content` to `path` through a temporary file in the same directory and a rename, so
/// that a failure never leaves a partial file. Throws InputError naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// {"re": x, "im": y}
nlohmann::json ToJson(std::complex<double> z);
nlohmann::json ToJson(const std::vector<std::complex<double>>& zs);
/// A JSON number, or null for NaN/Inf (JSON has neither); callers say what null means.
nlohmann::json Number(double x);
/// The shortest text that reads back as the same double ("0.025", not "0.025000000000000001");
/// "inf", "-inf" or "nan" for a non-finite value.
std::string Shortest(double x);

}  // namespace locus::io
