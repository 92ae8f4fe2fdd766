#pragma once
// The plant side of a verification run, behind a small interface so that the
// loop simulation and the metrics do not care how the plant is integrated:
// the linear plant is sampled exactly (zero-order hold, below); a nonlinear
// plant integrated by adaptive Runge-Kutta implements the same
// interface.
//
// Contract: the input is held constant over each Advance(input, dt) (the
// actuator's zero-order hold, plus any load disturbance held over the same
// sub-step); Output() is the measured output at the current time and must
// not depend on the current input (a strictly proper plant: otherwise the
// controller's feedthrough closes an algebraic loop).
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "compiler/lti/discretize.h"
#include "compiler/lti/state_space.h"

namespace qlcc::verify {

class PlantSimulator {
 public:
  virtual ~PlantSimulator() = default;
  // Back to the rest state the runs start from (the origin of a linear
  // model, the operating point of a nonlinear one).
  virtual void Reset() = 0;
  virtual double Output() const = 0;
  // To the rest state (an equilibrium under a constant input) whose output
  // is y; false, state unchanged, when the simulator has none or cannot
  // find it. The default: no such state.
  virtual bool ResetToOutput(double /*y*/) { return false; }
  // The constant input of the rest state the last Reset or ResetToOutput
  // put the plant in (what it was held at before the run).
  virtual double RestInput() const { return 0.0; }
  // Integrates over [t, t + dt] with `input` constant; dt > 0.
  virtual void Advance(double input, double dt) = 0;
};

// x' = A x + B u, y = C x, sampled exactly: x <- Ad x + Bd u with
// (Ad, Bd) = lti::DiscretizeZoh(plant, dt). The discretizations of the few
// distinct dt a run uses (the sample time, its sub-step) are cached.
// Throws NumericalError if the plant is not SISO or has D != 0.
class LinearPlantSimulator final : public PlantSimulator {
 public:
  explicit LinearPlantSimulator(const lti::StateSpace& plant);
  void Reset() override;
  double Output() const override;
  // x with A x + B u = 0 and C x = y for some constant u: the least-squares
  // solution of [A B; C 0] [x; u] = [0; y], accepted when its residual is
  // within 1e-10 (|M| |[x; u]| + |y|), M the matrix.
  bool ResetToOutput(double y) override;
  double RestInput() const override { return rest_input_; }
  void Advance(double input, double dt) override;
  const Eigen::VectorXd& state() const { return x_; }

 private:
  const lti::DiscreteStateSpace& Discretization(double dt);
  lti::StateSpace plant_;
  Eigen::VectorXd x_;
  double rest_input_ = 0.0;
  Eigen::VectorXd next_;  // scratch of Advance: a step allocates nothing
  std::vector<std::pair<double, lti::DiscreteStateSpace>> cache_;  // (dt, ZOH)
};

}  // namespace qlcc::verify
