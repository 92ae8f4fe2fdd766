#include "compiler/verify/nonlinear_plant_simulator.h"

#include <cassert>
#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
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
  rest_input_ = 0.0;
  integrator_.ResetStepSize();
}

bool NonlinearPlantSimulator::ResetToOutput(double y) {
  const int n = static_cast<int>(x0_.size());
  std::vector<double> values(n + 1);
  // [f(x, u); output_scale (h(x) - h(x0)) - target] at z = [x; u].
  const auto residual = [&](const Eigen::VectorXd& z, double target) {
    for (int k = 0; k <= n; ++k) values[k] = z(k);
    Eigen::VectorXd r(n + 1);
    for (int k = 0; k < n; ++k) r(k) = derivatives_[k].Evaluate(values.data());
    r(n) = output_scale_ * (output_.Evaluate(values.data()) - y0_) - target;
    return r;
  };
  constexpr int kParts = 10, kIterations = 60;
  Eigen::VectorXd z(n + 1);
  z << x0_, u0_;
  for (int part = 1; part <= kParts; ++part) {
    const double target = y * part / kParts;
    bool converged = false;
    for (int it = 0; it < kIterations && !converged; ++it) {
      const Eigen::VectorXd r = residual(z, target);
      if (!r.allFinite()) return false;
      Eigen::MatrixXd J(n + 1, n + 1);
      for (int j = 0; j <= n; ++j) {
        const double h = 1e-7 * std::max(std::abs(z(j)), 1e-3);
        Eigen::VectorXd zp = z, zm = z;
        zp(j) += h;
        zm(j) -= h;
        J.col(j) = (residual(zp, target) - residual(zm, target)) / (2.0 * h);
      }
      if (!J.allFinite() || !lti::FullPivLuInvertible(J)) return false;
      const Eigen::VectorXd dz = lti::FullPivLuSolve(J, Eigen::VectorXd(-r));
      // Halve the step until the residual decreases (or the step is tiny).
      double lambda = 1.0;
      Eigen::VectorXd next = z + dz;
      while (lambda > 1e-4 && !(residual(next, target).norm() < r.norm())) {
        lambda *= 0.5;
        next = z + lambda * dz;
      }
      converged = (next - z).lpNorm<Eigen::Infinity>() <= 1e-13 * (1.0 + z.lpNorm<Eigen::Infinity>());
      z = next;
    }
    if (!converged) return false;
  }
  const Eigen::VectorXd r = residual(z, y);
  if (!r.allFinite() || std::abs(r(n)) > 1e-9 * (1.0 + std::abs(y))) return false;
  x_ = z.head(n);
  rest_input_ = z(n) - u0_;
  t_ = 0.0;
  integrator_.ResetStepSize();
  return true;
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
