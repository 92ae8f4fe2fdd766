#pragma once
// Diagonal balancing of a realization (SLICOT TB01ID): the similarity
// x = D x_b with D a diagonal of powers of two makes the rows and columns of
// the system matrix [A B; C 0] of comparable 1-norm. Exact in floating point
// (powers of two) and leaves the transfer function unchanged; it is what keeps
// canonical forms of plants with coefficients spread over decades (the maglev,
// Butterworth filters at 1e4 rad/s) well conditioned.
#include "compiler/lti/state_space.h"

namespace qlcc::lti {

StateSpace BalanceRealization(const StateSpace& sys);

}  // namespace qlcc::lti
