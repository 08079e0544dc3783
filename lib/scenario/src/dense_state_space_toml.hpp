// [model] state_space = { a = [[...], ...], b = [...], c = [...], d = 0.0, delay_s = 0.0 }: a dense
// SISO state-space model written inline in a scenario file (the sparse form has file names,
// a = "A.mtx"; sparse_model.hpp). A is n x n (an array of n rows of n numbers), B n x 1 and C 1 x n
// (a flat array of n numbers, or B as n rows of one number and C as one row of n), d a number
// (default 0), delay_s >= 0 seconds (default 0). The model becomes the transfer function
// (C (sI - A)^-1 B + D) e^(-s delay_s) of locus/model/state_space.hpp (ToTransferFunction), for
// n <= tol::kStateSpaceToTransferMaxStates; above, the conversion would lose too many digits and
// the model is refused (write A, B, C as Matrix Market files for the response-based analyses).
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <string>

#include "locus/core/transfer_function.hpp"

namespace locus::detail {

/// Throws through `fail(node, key, message)` (which must not return) for a bad entry, naming the
/// key ("model.state_space.a[1][0]") at the node's position.
using TomlFail =
    std::function<void(const toml::node& node, const std::string& key, const std::string& msg)>;

/// True when `table` is the dense inline form (its `a` is an array).
bool IsDenseStateSpace(const toml::table& table);

TransferFunction ParseDenseStateSpace(const toml::table& table, const TomlFail& fail);

}  // namespace locus::detail
