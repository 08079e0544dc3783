// ln L(j w) for the frequency analyses' inner loops (the crossing search's nodes and Newton steps,
// FrequencyEvaluator::LogMagnitude and PhaseRad): the same value as
// TransferFunction::LogEvaluate(Complex(0, w)), bit for bit, for less: on the imaginary axis
// ln s = (ln w, pi/2) needs no arctangent, and the Horner passes (N and D, or their reversed
// polynomials in 1/s for w > 1) run inline. The Horner steps, the quotient, the logarithm and the
// delay's phase are LogEvaluate's own operations in its order.
#pragma once

#include "locus/core/transfer_function.hpp"

namespace locus::detail {

/// TransferFunction::LogEvaluate(Complex(0, w)) (the principal phase of the rational part minus
/// w T; -inf when N = 0), the same double values.
Complex LogResponseAtJw(const TransferFunction& loop, double w);

}  // namespace locus::detail
