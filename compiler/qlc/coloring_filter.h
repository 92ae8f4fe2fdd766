#pragma once
// The coloring filter of random references and disturbances (qlc-theory.md
// section 2): the third-order Butterworth filter with unit H2 norm,
//
//   F_Omega(s) = sqrt(3/Omega) Omega^3 / (s^3 + 2 Omega s^2 + 2 Omega^2 s + Omega^3),
//   ||F_Omega||_2 = 1,  ||s F_Omega||_2 = Omega / sqrt(2).
//
// Throws NumericalError when Omega is not a positive finite number.
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"

namespace qlcc::qlc {

lti::TransferFunction ColoringFilter(double omega);

// A realization scaled so its entries are O(Omega) whatever Omega is:
// F_Omega(s) = sqrt(3/Omega) F_1(s/Omega) with F_1 in controllable form, so
// A = Omega A_1, B = Omega B_1, C = sqrt(3/Omega) C_1, D = 0.
lti::StateSpace ColoringFilterStateSpace(double omega);

}  // namespace qlcc::qlc
