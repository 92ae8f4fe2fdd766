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
  const auto jacobian = [&](const Eigen::VectorXd& z, double target) {
    Eigen::MatrixXd J(n + 1, n + 1);
    for (int j = 0; j <= n; ++j) {
      const double h = 1e-7 * std::max(std::abs(z(j)), 1e-3);
      Eigen::VectorXd zp = z, zm = z;
      zp(j) += h;
      zm(j) -= h;
      J.col(j) = (residual(zp, target) - residual(zm, target)) / (2.0 * h);
    }
    return J;
  };
  // Newton from z towards the equilibrium with output `target`: true when
  // the full step becomes negligible and every equation holds against the
  // scale of its terms (|J| |z|), z moved there; false (z unchanged) when a
  // line search fails or it does not converge.
  const auto solve = [&](Eigen::VectorXd& z, double target) {
    Eigen::VectorXd w = z;
    for (int it = 0; it < 60; ++it) {
      const Eigen::VectorXd r = residual(w, target);
      const Eigen::MatrixXd J = jacobian(w, target);
      if (!r.allFinite() || !J.allFinite() || !lti::FullPivLuInvertible(J)) return false;
      const Eigen::VectorXd dz = lti::FullPivLuSolve(J, Eigen::VectorXd(-r));
      const double scale = (J.cwiseAbs() * w.cwiseAbs()).maxCoeff() + std::abs(target) + 1e-300;
      if (dz.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + w.lpNorm<Eigen::Infinity>()) &&
          r.lpNorm<Eigen::Infinity>() <= 1e-9 * scale) {
        z = w;
        return true;
      }
      double lambda = 1.0;
      Eigen::VectorXd next = w + dz;
      while (!(residual(next, target).norm() < r.norm())) {
        lambda *= 0.5;
        if (lambda < 1e-4) return false;
        next = w + lambda * dz;
      }
      w = next;
    }
    return false;
  };
  // Continuation from the operating point: a part that fails is halved, one
  // that succeeds lets the next grow, so that each solve starts near its
  // root and the path follows one branch of equilibria.
  Eigen::VectorXd z(n + 1);
  z << x0_, u0_;
  double reached = 0.0, part = y / 10.0;
  while (reached != y) {
    if (std::abs(part) < 1e-6 * std::abs(y)) return false;
    const double target = std::abs(y - reached) <= std::abs(part) ? y : reached + part;
    if (solve(z, target)) {
      reached = target;
      part *= 1.5;
    } else {
      part *= 0.5;
    }
  }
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
