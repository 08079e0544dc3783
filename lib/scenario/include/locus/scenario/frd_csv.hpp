// Frequency-response data files (CSV) as a MODEL: `locus bode|nyquist|nichols|margins FILE.csv`
// and a scenario's [model] frd = "FILE.csv" (locus/frequency/frd.hpp analyses them).
//
// Format: a header line, then one row per frequency, comma-separated; blank lines and lines
// starting with '#' are skipped; columns not used are ignored (they must still be there in every
// row). The header must name omega_rad_s (rad/s, > 0, strictly increasing) and one response:
//   magnitude_db,phase_deg   (as `locus bode --csv` writes)
//   magnitude,phase_deg      (|L| > 0, linear)
//   re,im                    (L = re + j im, not 0)
// A file holding several responses, such as `locus measure --csv` (columns NAME_db and NAME_deg
// for NAME = pilot_measured, pilot_model, open_loop_measured, open_loop_model), is read with
// `column` = NAME, which selects NAME_db,NAME_deg (or NAME_re,NAME_im). The phase is unwrapped
// along the rows (frd.hpp).
//
// Every problem is an InputError naming the file and line (and the column): a missing or unknown
// column, a row with another number of fields than the header, a number that is not finite,
// omega_rad_s not > 0, not increasing or repeated, a zero magnitude or response, fewer than two
// rows, more than tol::kFrdMaxRows rows.
#pragma once

#include <string>
#include <vector>

#include "locus/frequency/frd.hpp"

namespace locus {

/// Parses `text`; `name` stands for the file in messages and in FrequencyResponseData::name
/// (with ", column NAME" when `column` is given).
FrequencyResponseData ParseFrdCsv(const std::string& text, const std::string& name,
                                  const std::string& column = "");
/// Reads the regular file `path` (ReadRegularFile) and parses it.
FrequencyResponseData LoadFrdCsv(const std::string& path, const std::string& column = "");

/// The names `column` may take for a header (NAME with NAME_db and NAME_deg, or NAME_re and
/// NAME_im, among its fields), sorted.
std::vector<std::string> FrdColumnNames(const std::vector<std::string>& header);

}  // namespace locus
