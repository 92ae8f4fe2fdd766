#include "compiler/codegen/quantized_loop_check.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::codegen {

ClosedLoopRunner MakeDiscretePlantRunner(DiscretePlant plant, std::vector<LoopScenario> scenarios) {
  return [plant = std::move(plant), scenarios = std::move(scenarios)](const ControllerCallable& ctrl) {
    const Eigen::Index np = plant.A.rows();
    std::vector<LoopTrace> traces;
    for (const auto& sc : scenarios) {
      // Rest at y0: [I - A, -B; C, 0] [x; v] = [0; y0].
      Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(np + 1, np + 1);
      lhs.topLeftCorner(np, np) = Eigen::MatrixXd::Identity(np, np) - plant.A;
      lhs.topRightCorner(np, 1) = -plant.B;
      lhs.bottomLeftCorner(1, np) = plant.C;
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(np + 1);
      rhs(np) = sc.y0;
      const Eigen::VectorXd rest = lhs.completeOrthogonalDecomposition().solve(rhs);
      if ((lhs * rest - rhs).norm() > 1e-9 * (1.0 + std::abs(sc.y0))) {
        throw NumericalError(fmt::format("the plant has no equilibrium with output {}", sc.y0),
                             "start the verification runs at y0 = 0");
      }
      Eigen::VectorXd x = rest.head(np);
      LoopTrace t;
      t.name = sc.name;
      ctrl.init(sc.y0);
      for (int k = 0; k < sc.steps; ++k) {
        const double y = plant.C.dot(x);
        const double v = ctrl.step(sc.r, y);
        t.r.push_back(sc.r);
        t.y.push_back(y);
        t.u.push_back(v);
        x = plant.A * x + plant.B * v;
      }
      traces.push_back(std::move(t));
    }
    return traces;
  };
}

std::vector<LoopScenario> DefaultLoopScenarios(const Reference& reference, int steps) {
  double hi = reference.step_max;
  double lo = reference.step_min.value_or(-reference.step_max);
  if (reference.kind == Reference::Kind::kRandom) {
    hi = reference.random.mean + 2.0 * reference.random.sigma;
    lo = reference.random.mean - 2.0 * reference.random.sigma;
  }
  return {{"step to the largest reference", 0.0, hi, steps},
          {"step to the most negative reference", 0.0, lo, steps},
          {"step of 1 % of the largest reference", 0.0, 0.01 * hi, steps}};
}

Eigen::MatrixXd ClosedLoopMatrix(const DiscretePlant& p, const DiscreteController& c) {
  const Eigen::Index np = p.A.rows();
  const Eigen::Index nc = c.order();
  Eigen::MatrixXd A(np + nc, np + nc);
  // v = u = Cc x + Dy C x_p (r = 0).
  A.topLeftCorner(np, np) = p.A + p.B * c.Dy * p.C;
  A.topRightCorner(np, nc) = p.B * c.Cc;
  A.bottomLeftCorner(nc, np) = (c.By + c.Bv * c.Dy) * p.C;
  A.bottomRightCorner(nc, nc) = c.Ac + c.Bv * c.Cc;
  return A;
}

double ClosedLoopSpectralRadius(const DiscretePlant& p, const DiscreteController& c) {
  const Eigen::MatrixXd A = ClosedLoopMatrix(p, c);
  if (A.rows() == 0) return 0.0;
  return lti::SchurEigenvalues(A).cwiseAbs().maxCoeff();
}

QuantizedLoopReport CheckQuantizedLoop(const ClosedLoopRunner& runner,
                                       const ControllerCallable& reference,
                                       const ControllerCallable& candidate,
                                       const std::function<int()>& state_saturations,
                                       const DiscreteController& reference_coefficients,
                                       const DiscreteController& quantized_coefficients,
                                       const std::optional<DiscretePlant>& plant,
                                       const QuantizedLoopOptions& options) {
  QuantizedLoopReport report;
  const std::vector<LoopTrace> ref = runner(reference);
  const std::vector<LoopTrace> cand = runner(candidate);
  const Saturation& lim = reference_coefficients.limits;
  report.u_deviation_limit = options.max_u_deviation_fraction * (lim.max - lim.min);
  for (size_t i = 0; i < ref.size() && i < cand.size(); ++i) {
    double worst = 0.0;
    for (size_t k = 0; k < ref[i].u.size() && k < cand[i].u.size(); ++k) {
      const double d = std::abs(cand[i].u[k] - ref[i].u[k]);
      if (d > worst) worst = d;
      if (d > report.worst_u_deviation) {
        report.worst_u_deviation = d;
        report.worst_run = ref[i].name;
        report.worst_step = static_cast<int>(k);
      }
    }
    report.run_names.push_back(ref[i].name);
    report.run_u_deviation.push_back(worst);
  }
  if (state_saturations) report.state_saturations = state_saturations();
  if (plant) {
    report.poles_checked = true;
    report.spectral_radius_reference = ClosedLoopSpectralRadius(*plant, reference_coefficients);
    report.spectral_radius_quantized = ClosedLoopSpectralRadius(*plant, quantized_coefficients);
  }
  if (report.poles_checked && !(report.spectral_radius_quantized < 1.0)) {
    report.passed = false;
    report.failure = fmt::format(
        "the closed loop with the quantized coefficients is unstable (spectral radius {:.9g}, "
        "{:.9g} with the float64 coefficients)",
        report.spectral_radius_quantized, report.spectral_radius_reference);
  } else if (report.state_saturations > 0) {
    report.passed = false;
    report.failure = fmt::format(
        "{} stores of a controller state saturated in the quantized loop: a state bound is too small",
        report.state_saturations);
  }
  return report;
}

}  // namespace qlcc::codegen
