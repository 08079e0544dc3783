#include "locus/io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "locus/error.hpp"

namespace locus::io {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::random_device rd;
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp" + std::to_string(rd() % 1000000));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({.input = path}, "cannot open the file for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError({.input = path}, "cannot write the file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError({.input = path}, "cannot move the finished file into place");
  }
}

nlohmann::json ToJson(std::complex<double> z) {
  return nlohmann::json{{"re", Number(z.real())}, {"im", Number(z.imag())}};
}

nlohmann::json ToJson(const std::vector<std::complex<double>>& zs) {
  auto out = nlohmann::json::array();
  for (const auto& z : zs) out.push_back(ToJson(z));
  return out;
}

nlohmann::json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

std::string Format(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  // std::to_chars with a precision is specified to print as printf's %.*g does (C locale), at a
  // fifth of snprintf's cost.
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, digits);
  if (r.ec == std::errc()) return std::string(buf, r.ptr);
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);  // more digits than the buffer holds
  return buf;
}

std::string Format(std::complex<double> z, int digits) {
  if (z.imag() == 0.0) return Format(z.real(), digits);
  const std::string sign = z.imag() < 0 ? " - " : " + ";
  return Format(z.real(), digits) + sign + Format(std::abs(z.imag()), digits) + "j";
}

}  // namespace locus::io
