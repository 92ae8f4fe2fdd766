#include "compiler/design/pid_design.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace qlcc::design {

double PidTrackingTime(double ti, double td, double sample_time) {
  const double tt = td > 0.0 ? std::sqrt(ti * td) : 0.5 * ti;
  return std::max(tt, sample_time);
}

DiscreteController RealizePid(const PidGains& g, double T, const Saturation& limits, double rest_u_per_y) {
  if (!(g.kp > 0.0) || !(g.ti > 0.0) || !(g.tt > 0.0) || !(T > 0.0) || !(g.td >= 0.0) || !(g.n > 0.0) ||
      std::abs(g.sign) != 1.0) {
    throw std::invalid_argument("RealizePid: kp, Ti, Tt, N and T must be positive, Td non-negative, sign +-1");
  }
  const double kp = g.sign * g.kp;
  const double tf = g.td / g.n;
  const double a = tf / (tf + T);
  const double kd = kp * g.td / (tf + T);
  const double ki_t = kp / g.ti * T;
  const double aw = T / g.tt;

  DiscreteController c;
  c.architecture = Architecture::kPid;
  c.sample_time = T;
  c.limits = limits;
  // States: [xi, xd].
  c.Cc = Eigen::RowVectorXd::Ones(2);
  c.Dr = kp * g.b;
  c.Dy = -(kp + kd);
  // xi+ = xi + ki T (r - y) + aw (v - (xi + xd + Dr r + Dy y))
  c.Ac = Eigen::MatrixXd::Zero(2, 2);
  c.Ac(0, 0) = 1.0 - aw;
  c.Ac(0, 1) = -aw;
  c.Ac(1, 1) = a;
  c.Br = Eigen::VectorXd::Zero(2);
  c.Br(0) = ki_t - aw * c.Dr;
  c.By = Eigen::VectorXd::Zero(2);
  c.By(0) = -ki_t - aw * c.Dy;
  c.By(1) = (1.0 - a) * kd;
  c.Bv = Eigen::VectorXd::Zero(2);
  c.Bv(0) = aw;
  c.init_per_y = Eigen::VectorXd::Zero(2);
  c.init_per_y(0) = rest_u_per_y - kp * (g.b - 1.0);
  c.init_per_y(1) = kd;
  c.state_names = {"integral", "derivative"};
  return c;
}

}  // namespace qlcc::design
