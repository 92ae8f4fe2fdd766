#pragma once
// State-feedback pole placement (SLICOT SB01BD, Varga's Schur method), not
// Ackermann's formula on an ill-conditioned controllability matrix.
#include <Eigen/Dense>

namespace qlcc::lti {

// K (m x n) with eig(A - B K) = poles. Complex poles must come in conjugate
// pairs. Throws NumericalError when (A, B) is not controllable ("the pole at
// 31.3 is uncontrollable").
Eigen::MatrixXd PlacePoles(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                           const Eigen::Ref<const Eigen::VectorXcd>& poles);

}  // namespace qlcc::lti
