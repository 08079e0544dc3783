// Inputs of sparse models: Matrix Market files and the mass-chain generator spec
// ("mass-chain:N[,key=value...]", see locus/scenario/sparse_model.hpp for the MODEL forms).
//
// Matrix Market (NIST format, https://math.nist.gov/MatrixMarket/formats.html): the banner
// "%%MatrixMarket matrix coordinate|array real|integer|pattern general|symmetric|skew-symmetric"
// (case-insensitive), comment lines starting with %, a size line, then entries (1-based
// "i j value" for coordinate, column-major values for array). Errors are InputErrors naming the
// file, the 1-based line and column and the offending text: a bad banner, complex or hermitian
// fields, a missing or bad size line, an index out of range, a non-number or non-finite value,
// too few or too many entries, a duplicate entry. B must be n x 1, C 1 x n, D 1 x 1, A and E
// n x n.
#pragma once

#include <string>

#include "locus/model/expression.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {

/// Parses Matrix Market text; `name` is the file name used in errors. A size line with more
/// than `max_dimension` rows or columns is an InputError (at most tol::kMatrixMarketMaxDimension,
/// the default; std::invalid_argument outside 0..that). The matrix costs O(entries + columns)
/// memory whatever the row count: 4 bytes per column before any entry.
SparseMatrixD ParseMatrixMarket(const std::string& text, const std::string& name,
                                long max_dimension = tol::kMatrixMarketMaxDimension);
/// Reads and parses a Matrix Market file (InputError when it cannot be opened).
SparseMatrixD ReadMatrixMarket(const std::string& path);

/// `o` with the "chain" overrides applied (keys as above); InputError for another key, a
/// non-integer n or options that are not valid.
MassChainOptions ApplyMassChainOverrides(MassChainOptions o, const Parameters& values,
                                         const std::string& input_name);

/// The options of "mass-chain:N[,key=value...]" (the text after "mass-chain:"), and the pilot
/// name if a pilot= key is given. InputError naming the key.
MassChainOptions ParseMassChainSpec(const std::string& text, const std::string& input_name,
                                    std::string* pilot = nullptr);

}  // namespace locus
