#pragma once
// State-feedback pole placement (SLICOT SB01BD, Varga's Schur method), not
// Ackermann's formula on an ill-conditioned controllability matrix.
#include <Eigen/Dense>

namespace qlcc::lti {

// K (m x n) with eig(A - B K) = poles. Complex poles must come in conjugate
// pairs. Throws NumericalError when (A, B) is not controllable ("the pole at
// 31.3 is uncontrollable").
// Every eigenvalue of A is reassigned (none is kept because it is already
// "stable"), so the placement is purely algebraic: the same call serves
// discrete-time designs with z-plane targets, and observers by duality
// (L' = PlacePoles(A', C', poles)). Repeated poles are allowed. Throws
// std::logic_error when the sizes do not match (a caller's bug).
Eigen::MatrixXd PlacePoles(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                           const Eigen::Ref<const Eigen::VectorXcd>& poles);

}  // namespace qlcc::lti
