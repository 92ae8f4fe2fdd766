#include "compiler/verify/plant_simulator.h"

#include <cassert>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {

LinearPlantSimulator::LinearPlantSimulator(const lti::StateSpace& plant) : plant_(plant) {
  if (plant.B.cols() != 1 || plant.C.rows() != 1) {
    throw NumericalError(fmt::format("verification: the plant must be SISO (it has {} inputs and "
                                     "{} outputs)",
                                     plant.B.cols(), plant.C.rows()),
                         "select one input and one measured output");
  }
  if (plant.D.size() > 0 && plant.D(0, 0) != 0.0) {
    throw NumericalError("verification: the plant has a direct feedthrough D = " +
                             fmt::format("{}", plant.D(0, 0)) +
                             ", which closes an algebraic loop with the controller",
                         "model the actuator or sensor dynamics so that the plant is strictly "
                         "proper");
  }
  Reset();
}

void LinearPlantSimulator::Reset() { x_ = Eigen::VectorXd::Zero(plant_.order()); }

double LinearPlantSimulator::Output() const { return (plant_.C * x_)(0, 0); }

const lti::DiscreteStateSpace& LinearPlantSimulator::Discretization(double dt) {
  // Exact match on dt: a run reuses the same one or two values.
  for (const auto& [step, d] : cache_)
    if (step == dt) return d;
  cache_.emplace_back(dt, lti::DiscretizeZoh(plant_, dt));
  return cache_.back().second;
}

void LinearPlantSimulator::Advance(double input, double dt) {
  assert(dt > 0.0);
  const lti::DiscreteStateSpace& d = Discretization(dt);
  x_ = d.A * x_ + d.B.col(0) * input;
}

}  // namespace qlcc::verify
