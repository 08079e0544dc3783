// `locus pade T N [--num-order M] [--phase-error-deg DEG] [--json] [--csv FILE]`: the [M/N] Pade
// approximant of exp(-T s) (M = N unless given).
//
//   exp(-T s) ~ R(s) = N(s) / D(s),   D(0) = N(0) = 1,
//
// formed in x = s T. The text output shows N and D as coefficient lists in DESCENDING powers of
// s (the way they are written, MATLAB's order), the poles and zeros (certified to
// tol::kPadeRootAccuracy relative), and the accurate band. The JSON is
// {"delay_s", "order", "num_order", "num", "den", "poles", "zeros", "band_rad_s",
//  "phase_error_deg"}, num/den descending, complex numbers {"re", "im"}, band_rad_s null when
// unbounded (T = 0). The CSV (--csv FILE, atomic): part,power_of_s,coefficient,re_rad_s,im_rad_s
// with rows num/den (coefficients, descending powers) and pole/zero (roots). Both are written by
// locus/io/pade_io.hpp. Bad T, N, M or DEG exit 2 naming the argument.
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "command.hpp"
#include "locus/core/error.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/io/io.hpp"
#include "locus/io/pade_io.hpp"

namespace locus::cli::pade_command {
namespace {

double ParseDelay(const std::string& text) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || end != last || text.empty()) {
    throw InputError({.input = "T", .text = text}, "the delay T must be a number of seconds");
  }
  return value;
}

int ParseOrder(const std::string& text, const char* input) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    throw InputError({.input = input, .text = text}, "the order must be an integer");
  }
  return value;
}

std::string Cell(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string List(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + io::Shortest(values[i]);
  return out + "]";
}

void PrintRoots(const char* title, const std::vector<Complex>& roots) {
  std::cout << "\n" << title << " (" << roots.size() << "), rad/s\n";
  if (roots.empty()) {
    std::cout << "  none\n";
    return;
  }
  std::cout << "  " << Cell("re", 26) << Cell("im", 26) << Cell("wn_rad_s", 20) << "zeta\n";
  for (const Complex& z : roots) {
    const double wn = std::abs(z);
    std::cout << "  " << Cell(io::Shortest(z.real()), 26) << Cell(io::Shortest(z.imag()), 26)
              << Cell(locus::Format(wn, 12), 20) << locus::Format(-z.real() / wn, 10) << "\n";
  }
}

struct Arguments {
  std::string delay;
  std::string order;
  std::string num_order;  // empty: M = N
  double phase_error_deg = tol::kPadePhaseErrorDeg;
  bool json = false;
  std::string csv;
};

// Pade() names its inputs delay_s / order / den_order / num_order / PadeOptions; the command
// names them as the user typed them.
[[noreturn]] void RethrowForCommandLine(const InputError& e, const Arguments& a) {
  const std::string& input = e.where().input;
  if (input == "delay_s") throw InputError({.input = "T", .text = a.delay}, e.message());
  if (input == "order" || input == "den_order") {
    throw InputError({.input = "N", .text = a.order}, e.message());
  }
  if (input == "num_order") {
    throw InputError({.input = "--num-order", .text = a.num_order}, e.message());
  }
  if (input == "PadeOptions") {
    throw InputError({.input = "--phase-error-deg", .text = locus::Format(a.phase_error_deg, 17)},
                     e.message());
  }
  throw e;
}

int RunPade(const Arguments& a) {
  const double delay_s = ParseDelay(a.delay);
  const int n = ParseOrder(a.order, "N");
  const int m = a.num_order.empty() ? n : ParseOrder(a.num_order, "--num-order");
  PadeApproximant p;
  try {
    p = Pade(delay_s, m, n, PadeOptions{.phase_error_deg = a.phase_error_deg});
  } catch (const InputError& e) {
    RethrowForCommandLine(e, a);
  }

  if (!a.csv.empty()) io::WriteFileAtomic(a.csv, io::PadeCsv(p));
  if (a.json) {
    std::cout << io::PadeToJson(p).dump(2) << "\n";
    return 0;
  }
  const std::string name = "[" + std::to_string(m) + "/" + std::to_string(n) + "]";
  std::cout << "Pade approximant " << name << " of exp(-" << io::Shortest(delay_s) << "*s)\n";
  if (delay_s == 0.0) {
    std::cout << "T = 0: exp(-0 s) = 1 exactly, and so is the approximant (N = D = 1, no poles,\n"
                 "no zeros, accurate at every frequency)\n";
    return 0;
  }
  std::cout << "formed in x = s*T, T = " << io::Shortest(delay_s)
            << " s; poles and zeros certified to " << locus::Format(tol::kPadeRootAccuracy, 3)
            << " relative\n"
            << "\nR(s) = N(s)/D(s), coefficients in DESCENDING powers of s (highest first, "
               "constant last):\n"
            << "num  " << List(p.num.Descending()) << "\n"
            << "den  " << List(p.den.Descending()) << "\n"
            << "N(s) = " << p.num.ToString() << "\n"
            << "D(s) = " << p.den.ToString() << "\n";
  PrintRoots("poles", p.poles);
  PrintRoots("zeros", p.zeros);
  std::cout << "\naccurate band: omega <= " << locus::Format(p.band_rad_s, 12)
            << " rad/s  (omega*T <= " << locus::Format(p.band_rad_s * delay_s, 12)
            << "), where |phase error| <= " << locus::Format(p.phase_error_deg) << " deg";
  if (m != n) {
    std::cout << "\n  and ||R(j omega)| - 1| <= "
              << locus::Format(p.phase_error_deg * std::numbers::pi / 180.0, 4)
              << " (the same bound in radians, since M != N)";
  }
  std::cout << "\n";
  if (!a.csv.empty()) std::cout << "wrote " << a.csv << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto a = std::make_shared<Arguments>();
  sub.add_option("T", a->delay, "the delay in seconds (>= 0)")->required();
  sub.add_option("N", a->order,
                 "the order: denominator degree, 1 to " + std::to_string(tol::kPadeMaxOrder))
      ->required();
  sub.add_option("--num-order", a->num_order,
                 "numerator degree M for an [M/N] approximant, 0 to " +
                     std::to_string(tol::kPadeMaxOrder) + " (default: N)");
  sub.add_option("--phase-error-deg", a->phase_error_deg,
                 "phase error bound of the accurate band, degrees (default 1; <= 0: default)");
  sub.add_flag("--json", a->json,
               "print {\"delay_s\", \"order\", \"num_order\", \"num\", \"den\", \"poles\", "
               "\"zeros\", \"band_rad_s\", \"phase_error_deg\"}; num/den in descending powers");
  sub.add_option("--csv", a->csv,
                 "write part,power_of_s,coefficient,re_rad_s,im_rad_s to FILE (num and den "
                 "coefficients in descending powers, then the poles and zeros)");
  return [a] { return RunPade(*a); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "pade",
                      .description = "Pade approximant of the delay exp(-T s): polynomials, "
                                     "poles, zeros, accurate band",
                      .setup = Setup,
                      .order = 10});

}  // namespace locus::cli::pade_command
