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

namespace qlcc {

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
  // The emitted C works in absolute units: it subtracts y0 from r and y,
  // clamps u + u0 to [u_min, u_max] and feeds the state with that minus u0.
  // The update below, and every simulation in deviations, ignore them.
  SignalOffsets offsets;
  int order() const { return static_cast<int>(Ac.rows()); }
};

// ---------------------------------------------------------------------------
// The update itself (discrete_controller.cc). This arithmetic, in this order,
// is the contract the emitted C follows, so that simulation and firmware agree
// sample for sample:
//
//   u = ((Cc[0] x[0] + Cc[1] x[1] + ... + Cc[n-1] x[n-1]) + Dr r) + Dy y
//   v = min(max(u, limits.min), limits.max)
//   x'[i] = (((Ac[i][0] x[0] + ... + Ac[i][n-1] x[n-1]) + Br[i] r) + By[i] y) + Bv[i] v
//   x = x'   (all rows use the old x)
//
// Every sum is accumulated left to right from 0.0 in double precision, one
// product at a time (no reassociation, no fused multiply-add by intent).

struct ControllerState {
  Eigen::VectorXd x;     // nc
  Eigen::VectorXd next;  // scratch for the update, so that a step allocates nothing
};

// The loop at rest at measurement y0: x0 = init_per_y * y0 (a zero vector
// when init_per_y is empty).
ControllerState InitControllerState(const DiscreteController& controller, double y0);

// v = sat(u) with the limits [saturation.min, saturation.max].
double Saturate(const Saturation& saturation, double u);

// u_k = Cc x_k + Dr r_k + Dy y_k (before the saturation).
double ControllerOutput(const DiscreteController& controller, const ControllerState& state,
                        double r, double y);

struct ControllerStep {
  double u = 0.0;  // the unsaturated controller output
  double v = 0.0;  // sat(u), the command sent to the actuator
};
// One sample: computes u_k and v_k from x_k, then advances the state to
// x_{k+1}. Sizes are asserted (an inconsistent realization is a bug).
ControllerStep ControllerUpdate(const DiscreteController& controller, ControllerState* state,
                                double r, double y);

}  // namespace qlcc
