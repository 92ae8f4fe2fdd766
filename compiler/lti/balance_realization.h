#pragma once
// Diagonal balancing of a realization (SLICOT TB01ID): the similarity
// x = D x_b with D a diagonal of powers of ten (TB01ID's scaling factor is
// 10) makes the rows and columns of the system matrix [A B; C 0] of
// comparable 1-norm. It leaves the transfer function unchanged up to one
// rounding of each entry (a power of ten is not exact in binary); it is what
// keeps canonical forms of plants with coefficients spread over decades (the
// maglev, Butterworth filters at 1e4 rad/s) well conditioned.
#include "compiler/lti/state_space.h"

namespace qlcc::lti {

StateSpace BalanceRealization(const StateSpace& sys);

// A diagonal d of powers of two for the same balancing: TB01ID's factors,
// each rounded to the nearest power of two (within a factor sqrt(2) of it,
// so as balanced for conditioning), which makes the similarity exact. With
// D = diag(d) the balanced system is (D^-1 A D, D^-1 B, C D), x = D x_b. For
// a caller that transforms other data of the state (a noise covariance Q
// becomes D^-1 Q D^-1, an output row c becomes c D) and needs the result
// to equal the original's to the bit.
Eigen::VectorXd BalancingScale(const StateSpace& sys);

}  // namespace qlcc::lti
