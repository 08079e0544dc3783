#include "locus/io/io.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "locus/core/error.hpp"

namespace locus::io {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  // As StagedOutputs: the finished file is moved into place by a rename, which would put a
  // regular file where a device (/dev/null) or FIFO was, and cannot replace a folder.
  std::error_code probe;
  if (fs::is_directory(target, probe)) {
    throw InputError({.input = path}, "is a directory: an output must name a file");
  }
  if (fs::exists(target, probe) && !fs::is_regular_file(target, probe)) {
    throw InputError({.input = path},
                     "is a device, FIFO or socket, not a regular file: an output must name a "
                     "regular file");
  }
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

std::string Shortest(double x) {
  if (!std::isfinite(x)) return Format(x);
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : Format(x, 17);
}

}  // namespace locus::io
