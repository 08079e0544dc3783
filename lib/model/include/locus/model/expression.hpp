// Parser for transfer-function expressions in s, with delay factors:
//
//   0.167*(s+0.475)*(s^2+2*0.99*0.163*s+0.163^2)/(s*(s+0.25))
//   0.77*exp(-0.5*s)/s
//   K*exp(-tau*s)/(s*(s+1))           with named parameters {K, tau}
//
// Grammar (whitespace ignored):
//   expr   := term (('+' | '-') term)*
//   term   := unary (('*' | '/') unary)*         implicit multiplication is not accepted
//   unary  := ('+' | '-') unary | power
//   power  := atom ('^' integer)?                 integer exponent, optionally signed: s^-1
//   atom   := number | 's' | name | '(' expr ')' | 'exp' '(' expr ')'
// Numbers: any C++ floating literal form (1, 1., .5, 1e-3, 2.5E+2, 0x1.8p1), no suffix.
// exp(...) must be exp(-T*s) with T >= 0 a constant expression (a delay); a sum of terms must
// share one delay; exp in a denominator is an advance and is refused. Every error is an
// InputError whose location gives the 0-based position and the offending text.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "locus/core/transfer_function.hpp"

namespace locus {

using Parameters = std::map<std::string, double, std::less<>>;

/// Parses `text` into N/D exp(-T s). `parameters` gives values to names; `input_name` is what
/// error messages call the input (a file and key, "MODEL", ...).
TransferFunction ParseTransferFunction(std::string_view text, const Parameters& parameters = {},
                                       const std::string& input_name = "expression");

}  // namespace locus
