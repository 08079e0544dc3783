// Writers for Pade approximants (locus/delay/pade.hpp): JSON and CSV, as `locus pade` prints them.
//
// JSON (nlohmann::json, keys sorted): {"delay_s" (T, s), "order" (N, the denominator degree),
// "num_order" (M), "num", "den" (the coefficients of N(s) and D(s) in DESCENDING powers of s,
// highest first, constant 1 last), "poles", "zeros" (rad/s, {"re", "im"}), "band_rad_s" (the
// accurate band; null when unbounded, T = 0), "phase_error_deg" (the band's bound)}.
//
// CSV: the header "part,power_of_s,coefficient,re_rad_s,im_rad_s", then the rows
// "num,K,c,," and "den,K,c,," (one per coefficient c of s^K, descending K), then "pole,,,re,im"
// and "zero,,,re,im" (one per root, rad/s). Every number is the shortest text that reads back
// as the same double (io::Shortest).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/delay/pade.hpp"

namespace locus::io {

nlohmann::json PadeToJson(const PadeApproximant& pade);
std::string PadeCsv(const PadeApproximant& pade);

}  // namespace locus::io
