#include "compiler/lti/discretize.h"

#include <cassert>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {
namespace {

void RequirePositiveSampleTime(double sample_time) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::logic_error(fmt::format("discretization: sample time {} is not positive", sample_time));
}

}  // namespace

DiscreteStateSpace WithOneSampleInputDelay(const DiscreteStateSpace& sys) {
  assert(sys.B.cols() == 1 && sys.C.rows() == 1);
  const Eigen::Index n = sys.A.rows();
  DiscreteStateSpace d;
  d.sample_time = sys.sample_time;
  d.A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  d.A.topLeftCorner(n, n) = sys.A;
  d.A.topRightCorner(n, 1) = sys.B;
  d.B = Eigen::MatrixXd::Zero(n + 1, 1);
  d.B(n, 0) = 1.0;
  d.C = Eigen::MatrixXd::Zero(1, n + 1);
  d.C.leftCols(n) = sys.C;
  d.C(0, n) = sys.D.size() ? sys.D(0, 0) : 0.0;
  d.D = Eigen::MatrixXd::Zero(1, 1);
  return d;
}

DiscreteStateSpace DiscretizeZoh(const StateSpace& sys, double sample_time) {
  RequirePositiveSampleTime(sample_time);
  const Eigen::Index n = sys.order(), m = sys.B.cols();
  // exp([[A, B], [0, 0]] T) = [[Ad, Bd], [0, I]] (Van Loan 1978): one matrix
  // exponential, exact also for singular A (integrators), unlike A^-1 (Ad - I) B.
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = sys.A * sample_time;
  augmented.topRightCorner(n, m) = sys.B * sample_time;
  const Eigen::MatrixXd e = MatrixExponential(augmented);
  if (!e.allFinite()) {
    throw NumericalError(
        fmt::format("zero-order-hold discretization overflowed (||A|| T = {:.3g})",
                    (sys.A * sample_time).norm()),
        "use a shorter sample time");
  }
  DiscreteStateSpace d;
  d.A = e.topLeftCorner(n, n);
  d.B = e.topRightCorner(n, m);
  d.C = sys.C;
  d.D = sys.D;
  d.sample_time = sample_time;
  return d;
}

DiscreteStateSpace DiscretizeTustin(const StateSpace& sys, double sample_time) {
  RequirePositiveSampleTime(sample_time);
  const Eigen::Index n = sys.order();
  // With s = (2/T)(z-1)/(z+1) and M = (I - A T/2)^-1:
  // Ad = M (I + A T/2), Bd = M B T, Cd = C M, Dd = D + C M B T/2.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd left = identity - 0.5 * sample_time * sys.A;
  if (n > 0) {
    const Eigen::VectorXd sigma = SingularValues(left);
    if (sigma(n - 1) <= 1e-13 * sigma(0)) {
      throw NumericalError(
          fmt::format("Tustin discretization is singular: A has an eigenvalue at 2/T = {:.6g}",
                      2.0 / sample_time),
          "change the sample time");
    }
  }
  const Eigen::MatrixXd m = n > 0 ? LuInverse(left) : Eigen::MatrixXd(0, 0);
  DiscreteStateSpace d;
  d.A = m * (identity + 0.5 * sample_time * sys.A);
  d.B = m * sys.B * sample_time;
  d.C = sys.C * m;
  d.D = sys.D + sys.C * m * sys.B * (0.5 * sample_time);
  d.sample_time = sample_time;
  return d;
}

StochasticDiscretization DiscretizeWhiteNoise(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              double sample_time) {
  RequirePositiveSampleTime(sample_time);
  const Eigen::Index n = A.rows();
  // Van Loan (1978): exp([[-A, B B'], [0, A']] T) = [[*, F12], [0, F22]] with
  // F22 = Ad' and Qd = F22' F12.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = -A * sample_time;
  m.topRightCorner(n, n) = B * B.transpose() * sample_time;
  m.bottomRightCorner(n, n) = A.transpose() * sample_time;
  const Eigen::MatrixXd e = MatrixExponential(m);
  if (!e.allFinite()) {
    throw NumericalError("white-noise discretization overflowed", "use a shorter sample time");
  }
  StochasticDiscretization d;
  d.Ad = e.bottomRightCorner(n, n).transpose();
  const Eigen::MatrixXd qd = d.Ad * e.topRightCorner(n, n);
  d.Qd = 0.5 * (qd + qd.transpose());
  return d;
}

}  // namespace qlcc::lti
