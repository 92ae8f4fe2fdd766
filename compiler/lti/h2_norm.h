#pragma once
// H2 norm of a stable, strictly proper system: ||G||_2^2 = trace(C P C^T)
// with A P + P A^T + B B^T = 0 (never by integrating a frequency response).
#include "compiler/lti/state_space.h"

namespace qlcc::lti {

// Throws NumericalError when A is not Hurwitz ("the system is unstable: pole
// at ...") or D != 0 ("not strictly proper: the H2 norm is infinite").
// No pole-zero cancellation is attempted: a transfer function whose
// denominator has a root with Re >= 0 throws even if the numerator cancels it.
// The realization is balanced (SLICOT TB01ID) before the Lyapunov solve.
double H2Norm(const StateSpace& sys);
double H2Norm(const TransferFunction& g);

}  // namespace qlcc::lti
