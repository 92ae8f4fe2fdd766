#pragma once
// The one realization every architecture is lowered to, shared by the
// verification simulator and the code generator, so that the emitted C and
// the simulation run the same update (the back-to-back tests rely on it):
//
//   u_k     = Cc x_k + Dr r_k + Dy y_k
//   v_k     = sat(u_k)                        (the command sent to the actuator)
//   x_{k+1} = Ac x_k + Br r_k + By y_k + Bv v_k
//
// Anti-windup is in the structure: observers (servo, ESO) are driven by the
// saturated v_k, and integrators by back-calculation through Bv.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "compiler/spec/spec.h"

namespace qlcc::design {

struct DiscreteController {
  Architecture architecture = Architecture::kServo;
  double sample_time = 0.0;
  Eigen::MatrixXd Ac;      // nc x nc
  Eigen::VectorXd Br;      // nc
  Eigen::VectorXd By;      // nc
  Eigen::VectorXd Bv;      // nc
  Eigen::RowVectorXd Cc;   // 1 x nc
  double Dr = 0.0;
  double Dy = 0.0;
  Saturation limits;
  // Bumpless start: with the loop at rest at measurement y0 (and r = y0), the
  // controller state is x0 = init_per_y * y0.
  Eigen::VectorXd init_per_y;
  std::vector<std::string> state_names;  // C identifiers, one per state
  int order() const { return static_cast<int>(Ac.rows()); }
};

}  // namespace qlcc::design
