#include "compiler/lti/stationary_variance.h"

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {
namespace {

// x1+ = a x1 + w (var q), x2+ = b x2 + s x1: a cascade whose second state
// is s = 1e8 times larger, read back scaled by 1/s. In closed form
// P11 = q / (1 - a^2), P12 = a s P11 / (1 - a b) (from E[x1+ x2+]) and
// P22 = (s^2 P11 + 2 b s P12) / (1 - b^2).
TEST(StationaryOutputVariances, ScaledCascadeInClosedForm) {
  const double a = 0.99, b = 0.95, s = 1e8, q = 0.3;
  Eigen::MatrixXd A(2, 2), Q = Eigen::MatrixXd::Zero(2, 2), C(2, 2);
  A << a, 0, s, b;
  Q(0, 0) = q;
  C << 1, 0, 0, 1 / s;
  const double p11 = q / (1 - a * a);
  const double p12 = a * s * p11 / (1 - a * b);
  const double p22 = (s * s * p11 + 2 * b * s * p12) / (1 - b * b);
  const Eigen::VectorXd var = StationaryOutputVariances(A, Q, C);
  EXPECT_NEAR(var(0), p11, 1e-13 * p11);
  EXPECT_NEAR(var(1), p22 / (s * s), 1e-13 * p22 / (s * s));
}

TEST(StationaryOutputVariances, PoleOnTheUnitCircleThrows) {
  Eigen::MatrixXd A(1, 1), Q(1, 1), C(1, 1);
  A << 1.0;
  Q << 1.0;
  C << 1.0;
  EXPECT_THROW(StationaryOutputVariances(A, Q, C), NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
