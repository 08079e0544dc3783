#include "locus/io/pade_io.hpp"

#include <vector>

#include "locus/io/io.hpp"

namespace locus::io {

nlohmann::json PadeToJson(const PadeApproximant& p) {
  return {{"delay_s", Number(p.delay_s)},
          {"order", p.den_order},
          {"num_order", p.num_order},
          {"num", p.num.Descending()},
          {"den", p.den.Descending()},
          {"poles", ToJson(p.poles)},
          {"zeros", ToJson(p.zeros)},
          {"band_rad_s", Number(p.band_rad_s)},
          {"phase_error_deg", Number(p.phase_error_deg)}};
}

std::string PadeCsv(const PadeApproximant& p) {
  std::string out = "part,power_of_s,coefficient,re_rad_s,im_rad_s\n";
  const auto coefficients = [&out](const char* part, const Polynomial& poly) {
    const std::vector<double> d = poly.Descending();
    for (std::size_t i = 0; i < d.size(); ++i)
      out += std::string(part) + "," + std::to_string(d.size() - 1 - i) + "," + Shortest(d[i]) +
             ",,\n";
  };
  const auto roots = [&out](const char* part, const std::vector<Complex>& zs) {
    for (const Complex& z : zs)
      out += std::string(part) + ",,," + Shortest(z.real()) + "," + Shortest(z.imag()) + "\n";
  };
  coefficients("num", p.num);
  coefficients("den", p.den);
  roots("pole", p.poles);
  roots("zero", p.zeros);
  return out;
}

}  // namespace locus::io
