// Writers for a model's poles and zeros (the roots of its denominator and numerator,
// locus/core/polynomial.hpp): JSON and CSV, as `locus poles` prints them.
//
// JSON (nlohmann::json, keys sorted): {"gain" (lead(N)/lead(D), the zero/pole/gain gain),
// "delay_s" (s), "poles", "zeros"}: every root repeated by its multiplicity, as {"re", "im"}
// (re in 1/s, im in rad/s); a non-finite number is null.
//
// CSV: the header "kind,re_1_s,im_rad_s,wn_rad_s,zeta,multiplicity", then one row per distinct
// root, the poles ("pole") before the zeros ("zero"): re, im, the natural frequency |r| (rad/s),
// the damping ratio -re/|r| (empty for r = 0) and the multiplicity. Numbers as %.17g (exactly
// the double), "inf"/"-inf"/"nan" when not finite.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"

namespace locus::io {

/// `poles` and `zeros` are the roots of g's denominator and numerator (empty for a constant).
nlohmann::json PolesToJson(const TransferFunction& g, const RootsResult& poles,
                           const RootsResult& zeros);
std::string PolesCsv(const RootsResult& poles, const RootsResult& zeros);

}  // namespace locus::io
