// [model] state_space = { a = [[...], ...], b = [...], c = [...], d = 0.0, delay_s = 0.0 }: a dense
// SISO state-space model written inline in a scenario file (the sparse form has file names,
// a = "A.mtx"; sparse_model.hpp). A is n x n (an array of n rows of n numbers), B n x 1 and C 1 x n
// (a flat array of n numbers, or B as n rows of one number and C as one row of n), d a number
// (default 0), delay_s >= 0 seconds (default 0). The model becomes the transfer function
// (C (sI - A)^-1 B + D) e^(-s delay_s) of locus/model/state_space.hpp (ToTransferFunction) when
// n <= tol::kStateSpaceToTransferMaxStates and the conversion is well conditioned
// (DenseConversionProblem); otherwise it is answered through its response function, as a sparse
// model is (sparse_model.hpp: bode, margins, nyquist, nichols), and the reports say so.
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <string>

#include "locus/core/transfer_function.hpp"
#include "locus/model/state_space.hpp"

namespace locus::detail {

/// Throws through `fail(node, key, message)` (which must not return) for a bad entry, naming the
/// key ("model.state_space.a[1][0]") at the node's position.
using TomlFail =
    std::function<void(const toml::node& node, const std::string& key, const std::string& msg)>;

/// True when `table` is the dense inline form (its `a` is an array).
bool IsDenseStateSpace(const toml::table& table);

StateSpace ParseDenseStateSpace(const toml::table& table, const TomlFail& fail);

/// Empty when `g` converts accurately to a transfer function (*zpk set to its zeros, poles and
/// gain): at most tol::kStateSpaceToTransferMaxStates states, and on the check grid of
/// locus/scenario/tolerances.hpp the response of that zpk form agrees with the state space's to
/// tol::kDenseConversionRelTol. Otherwise why not, in words with the numbers.
std::string DenseConversionProblem(const StateSpace& g, Zpk* zpk);

}  // namespace locus::detail
