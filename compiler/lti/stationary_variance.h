#pragma once
// Stationary output variances of a stable discrete system driven by white
// noise: x_{k+1} = A x_k + w_k with E[w w'] = Q, outputs c_i x. Each is
//
//   c_i P c_i' = trace(Q W_i),   P = A P A' + Q,   W_i = A' W_i A + c_i' c_i
//
// (both are sum_k (c_i A^k) Q (c_i A^k)'), computed in the second form (the
// observability Gramian of the output), on the realization balanced by a
// diagonal D of powers of two (exact; lti::BalancingScale): with x = D x_b, A_b = D^-1 A D,
// Q_b = D^-1 Q D^-1 and c_b = c D, and trace(Q W) = trace(Q_b W_b).
//
// Why: a loop's states can span many decades (an observer's estimate of the
// total disturbance against a position), and its command is a difference of
// large terms, c_u with entries far above sigma_u. The Schur-based solve of
// the raw cascade cancels digits, and so does the quadratic form c P c'
// (rounding in P times |c|^2). trace(Q W) puts the large c into the
// right-hand side c' c instead, and contracts W with the noise's covariance
// (its terms bounded by sqrt(Q_ii W_ii Q_jj W_jj), of either sign off the
// diagonal: a measured gain, not a guarantee). On the maglev's ADRC loop this
// is 1e-6 relative raw, 1e-10 for c P c' balanced and 3e-11 for trace(Q W)
// balanced, against the impulse-response sum in binary128.
#include <Eigen/Dense>

namespace qlcc::lti {

// One variance per row of C. Throws NumericalError as SolveDiscreteLyapunov
// does (eigenvalues with lambda_i lambda_j = 1). Rounding below zero on a
// zero variance returns 0.
Eigen::VectorXd StationaryOutputVariances(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& C);

}  // namespace qlcc::lti
