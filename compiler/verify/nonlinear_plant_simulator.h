#pragma once
// The nonlinear plant of a spec (plant.nonlinear) behind the
// PlantSimulator interface: x' = f(x, u0 + input) integrated by adaptive
// Dormand-Prince 5(4) (verify/runge_kutta.h) with the input held constant
// over each Advance (ZOH; saturation is applied by the caller). In the
// deviation variables of the linearization (spec/nonlinear_plant.h):
//
//   Reset():   x = x0 (the operating point)
//   Output():  output_scale * (h(x) - h(x0))
//   Advance(input, dt): integrate over dt with u = u0 + input
//
// so for small inputs it matches LinearPlantSimulator on the linearized
// model. The expressions come compiled from the spec stage
// (spec/compiled_expression.h).
#include <Eigen/Dense>

#include "compiler/spec/compiled_expression.h"
#include "compiler/spec/nonlinear_plant.h"
#include "compiler/verify/plant_simulator.h"
#include "compiler/verify/runge_kutta.h"

namespace qlcc::verify {

struct NonlinearSimulatorOptions {
  // Tolerances of the integration, relative and absolute (in the units of
  // the states: the maglev's gap is 0.02 m, so 1e-12 is a picometre).
  RungeKuttaOptions integration = {.relative_tolerance = 1e-9, .absolute_tolerance = 1e-12};
};

class NonlinearPlantSimulator final : public PlantSimulator {
 public:
  // Throws NumericalError when the output depends on the input (the loop
  // simulation needs a strictly proper plant), or an expression cannot be
  // evaluated in real arithmetic.
  explicit NonlinearPlantSimulator(const Linearization& linearization, NonlinearSimulatorOptions options = {});

  void Reset() override;
  double Output() const override;
  // The equilibrium f(x, u) = 0 with output y (deviation units): damped
  // Newton on [f(x, u); output_scale (h(x) - h(x0)) - y] in (x, u), central-
  // difference Jacobian, continued from the operating point in parts (a
  // tenth of y at first, halved when a solve fails). False, state unchanged,
  // when the parts become too small. An equilibrium of the equations need
  // not be physical (the maglev's has a negative gap beyond h = 0): callers
  // bound the rest input by the actuator (LoopScenario::rest_input_limits).
  bool ResetToOutput(double y) override;
  double RestInput() const override { return rest_input_; }
  // Throws NumericalError when the state leaves the domain of the equations
  // (e.g. the maglev's gap reaches 0) or the step size underflows.
  void Advance(double input, double dt) override;

  // The absolute state x (not the deviation), and the time since Reset().
  const Eigen::VectorXd& state() const { return x_; }
  double time() const { return t_; }
  const RungeKuttaStats& stats() const { return integrator_.stats(); }

 private:
  std::vector<CompiledExpression> derivatives_;
  CompiledExpression output_;
  Eigen::VectorXd x0_;
  double u0_ = 0.0;
  double y0_ = 0.0;
  double output_scale_ = 1.0;
  DormandPrince45 integrator_;
  Eigen::VectorXd x_;
  double t_ = 0.0;
  double rest_input_ = 0.0;     // deviation from u0 of the last rest state
  std::vector<double> values_;  // [x; u] scratch for the compiled expressions
};

}  // namespace qlcc::verify
