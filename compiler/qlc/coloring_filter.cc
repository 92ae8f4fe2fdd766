#include "compiler/qlc/coloring_filter.h"

#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {
namespace {

void CheckBandwidth(double omega) {
  if (!std::isfinite(omega) || !(omega > 0.0)) {
    throw NumericalError(
        fmt::format("coloring filter: the bandwidth Omega must be positive and finite, got {}", omega),
        "give the random signal a positive bandwidth in rad/s");
  }
}

}  // namespace

lti::TransferFunction ColoringFilter(double omega) {
  CheckBandwidth(omega);
  lti::TransferFunction f;
  f.num = Eigen::VectorXd::Constant(1, std::sqrt(3.0 / omega) * omega * omega * omega);
  f.den = Eigen::VectorXd(4);
  f.den << 1.0, 2.0 * omega, 2.0 * omega * omega, omega * omega * omega;
  return f;
}

lti::StateSpace ColoringFilterStateSpace(double omega) {
  CheckBandwidth(omega);
  // F_1(p) = 1 / (p^3 + 2 p^2 + 2 p + 1), controllable canonical form.
  lti::StateSpace f;
  f.A = Eigen::MatrixXd::Zero(3, 3);
  f.A(0, 1) = 1.0;
  f.A(1, 2) = 1.0;
  f.A.row(2) << -1.0, -2.0, -2.0;
  f.A *= omega;
  f.B = Eigen::MatrixXd::Zero(3, 1);
  f.B(2, 0) = omega;
  f.C = Eigen::MatrixXd::Zero(1, 3);
  f.C(0, 0) = std::sqrt(3.0 / omega);
  f.D = Eigen::MatrixXd::Zero(1, 1);
  return f;
}

}  // namespace qlcc::qlc
