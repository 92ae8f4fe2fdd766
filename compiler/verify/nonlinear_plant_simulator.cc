#include "compiler/verify/nonlinear_plant_simulator.h"

#include <cassert>
#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {

NonlinearPlantSimulator::NonlinearPlantSimulator(const Linearization& linearization,
                                                 NonlinearSimulatorOptions options)
    : x0_(linearization.operating_point.x),
      u0_(linearization.operating_point.u),
      y0_(linearization.operating_point.y),
      output_scale_(linearization.plant.output_scale),
      integrator_(options.integration) {
  const NonlinearEquations& plant = linearization.plant;
  if (plant.output_depends_on_input)
    throw NumericalError("verification: the nonlinear plant's output depends on its input, which closes an "
                         "algebraic loop with the controller",
                         "measure a state (or a function of the states only)");
  derivatives_ = plant.derivatives;
  output_ = plant.output;
  values_.assign(plant.order() + 1, 0.0);
  Reset();
}

void NonlinearPlantSimulator::Reset() {
  x_ = x0_;
  t_ = 0.0;
  integrator_.ResetStepSize();
}

double NonlinearPlantSimulator::Output() const {
  // values_ may hold a stage of the last integration; the output uses x only.
  std::vector<double> values(x_.data(), x_.data() + x_.size());
  values.push_back(u0_);
  return output_scale_ * (output_.Evaluate(values.data()) - y0_);
}

void NonlinearPlantSimulator::Advance(double input, double dt) {
  assert(dt > 0.0);
  const int n = static_cast<int>(x_.size());
  values_[n] = u0_ + input;  // held over the interval (ZOH)
  const OdeFunction f = [this, n](double, const Eigen::VectorXd& x, Eigen::VectorXd& dxdt) {
    for (int k = 0; k < n; ++k) values_[k] = x(k);
    for (int k = 0; k < n; ++k) dxdt(k) = derivatives_[k].Evaluate(values_.data());
  };
  try {
    integrator_.Integrate(f, t_, t_ + dt, &x_);
  } catch (const NumericalError& e) {
    std::string state;
    for (int k = 0; k < n; ++k) state += fmt::format("{}{:.6g}", k ? ", " : "", x_(k));
    throw NumericalError(fmt::format("verification: nonlinear plant simulation failed near t = {:.6g} s "
                                     "(state [{}], input {:.6g}): {}",
                                     t_, state, u0_ + input, e.what()),
                         e.hint());
  }
  t_ += dt;
}

}  // namespace qlcc::verify
