// Number formatting for messages, tables and reports (no JSON): the one formatter every module
// uses, so that a number prints the same wherever it appears.
#pragma once

#include <complex>
#include <string>

namespace locus {

/// %.*g with `digits` significant digits (default 10), "inf"/"-inf"/"nan" spelled out.
std::string Format(double x, int digits = 10);
/// "-0.5 + 1.2j" style.
std::string Format(std::complex<double> z, int digits = 10);

}  // namespace locus
