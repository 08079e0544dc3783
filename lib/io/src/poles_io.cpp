#include "locus/io/poles_io.hpp"

#include <cmath>
#include <cstdio>

#include "locus/io/io.hpp"

namespace locus::io {
namespace {

std::string Num17(double x) {
  if (!std::isfinite(x)) return Format(x);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

nlohmann::json PolesToJson(const TransferFunction& g, const RootsResult& poles,
                           const RootsResult& zeros) {
  return {{"gain", Number(g.ZpkGain())},
          {"delay_s", Number(g.Delay())},
          {"poles", ToJson(poles.All())},
          {"zeros", ToJson(zeros.All())}};
}

std::string PolesCsv(const RootsResult& poles, const RootsResult& zeros) {
  std::string out = "kind,re_1_s,im_rad_s,wn_rad_s,zeta,multiplicity\n";
  const auto rows = [&out](const char* kind, const RootsResult& r) {
    for (const Root& root : r.roots) {
      const double wn = std::abs(root.value);
      out += std::string(kind) + "," + Num17(root.value.real()) + "," + Num17(root.value.imag()) +
             "," + Num17(wn) + "," + (wn == 0.0 ? std::string() : Num17(-root.value.real() / wn)) +
             "," + std::to_string(root.multiplicity) + "\n";
    }
  };
  rows("pole", poles);
  rows("zero", zeros);
  return out;
}

}  // namespace locus::io
