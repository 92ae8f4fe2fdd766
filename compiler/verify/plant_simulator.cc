#include "compiler/verify/plant_simulator.h"

#include <cassert>
#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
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

void LinearPlantSimulator::Reset() {
  x_ = Eigen::VectorXd::Zero(plant_.order());
  rest_input_ = 0.0;
}

bool LinearPlantSimulator::ResetToOutput(double y) {
  const Eigen::Index n = plant_.order();
  Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(n + 1, n + 1);
  lhs.topLeftCorner(n, n) = plant_.A;
  lhs.topRightCorner(n, 1) = plant_.B.col(0);
  lhs.bottomLeftCorner(1, n) = plant_.C.row(0);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = y;
  const Eigen::VectorXd rest = lti::SvdSolve(lhs, rhs).x;
  // A residual at the rounding level of the product, relative to its size.
  if (!rest.allFinite() || (lhs * rest - rhs).norm() > 1e-10 * (lhs.norm() * rest.norm() + std::abs(y))) return false;
  x_ = rest.head(n);
  rest_input_ = rest(n);
  return true;
}

// 0.0 + the dot product: what Eigen computes for the 1 x n by n x 1 product
// (C x)(0, 0), without allocating the 1 x 1 result.
double LinearPlantSimulator::Output() const { return 0.0 + plant_.C.row(0).dot(x_); }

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
  // The same operations as x_ = A x_ + B input, into a buffer kept between
  // steps: the product first, then the input term, element by element.
  next_.resize(x_.size());
  next_.noalias() = d.A * x_;
  next_ += d.B.col(0) * input;
  x_.swap(next_);
}

}  // namespace qlcc::verify
