#pragma once
// The state at which a discrete controller x+ = A x + B e, u = C x + D e
// holds a constant command u with zero error: x = A x along an integrator
// (the null vector of I - A), scaled so that C x = u. What a bumpless start
// away from the origin needs: the plant's rest input there.
#include <Eigen/Dense>

namespace qlcc::design {

// x with x = A x and C x = u; zero when A has no eigenvalue 1 or C does not
// see it (|C n| at most 1e-12 |C| |n| for the null vector n).
Eigen::VectorXd IntegratorRestState(const Eigen::MatrixXd& A, const Eigen::RowVectorXd& C, double u);

}  // namespace qlcc::design
