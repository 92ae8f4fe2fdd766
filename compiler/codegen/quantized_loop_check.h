#pragma once
// Re-verification of the loop with the controller the C actually runs: the
// bit-exact fixed-point model (or the float32 model) is run in closed loop
// next to the float64 reference, and the closed-loop poles are recomputed
// with the quantized coefficients.
//
// The closed loop is run by a ClosedLoopRunner, so the verification stage's
// simulator can be plugged in (it receives the controller as a callable);
// MakeDiscretePlantRunner() is a self-contained runner on a discrete plant
//   x_p+ = A x_p + B v,  y = C x_p   (strictly proper, at the sample time).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "compiler/codegen/signal_ranges.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct DiscretePlant {
  Eigen::MatrixXd A;  // np x np
  Eigen::VectorXd B;  // np
  Eigen::RowVectorXd C;  // 1 x np
};

struct LoopScenario {
  std::string name;
  double y0 = 0.0;  // the loop starts at rest at y0 (bumpless init)
  double r = 0.0;   // constant reference from k = 0
  int steps = 0;
};

// The controller as the simulator sees it: init at y0, then u = step(r, y).
struct ControllerCallable {
  std::function<void(double y0)> init;
  std::function<double(double r, double y)> step;
};

struct LoopTrace {
  std::string name;
  std::vector<double> r, y, u;  // u is the saturated command v
};

using ClosedLoopRunner = std::function<std::vector<LoopTrace>(const ControllerCallable&)>;

// Plant started at the equilibrium with output y0 (least squares of
// x = A x + B v, C x = y0). Throws NumericalError when no such equilibrium.
ClosedLoopRunner MakeDiscretePlantRunner(DiscretePlant plant, std::vector<LoopScenario> scenarios);

// Steps to the largest and the most negative reference, and a step of 1 % of
// the largest (resolution), each from rest at y = 0, for `steps` samples.
std::vector<LoopScenario> DefaultLoopScenarios(const Reference& reference, int steps);

struct QuantizedLoopOptions {
  // The reference the deviation |u - u_float64| is stated against, as a
  // fraction of (u_max - u_min). A figure of the report, not a pass
  // criterion: the shipped loop is judged by its own step figures.
  double max_u_deviation_fraction = 0.05;
};

struct QuantizedLoopReport {
  bool passed = true;
  std::string failure;  // why it failed, one line
  double worst_u_deviation = 0.0;  // max over runs and samples
  std::string worst_run;
  int worst_step = 0;
  double u_deviation_limit = 0.0;
  std::vector<double> run_u_deviation;  // per run
  std::vector<std::string> run_names;
  int state_saturations = 0;  // fixed point: state stores that saturated
  bool poles_checked = false;
  double spectral_radius_reference = 0.0;  // closed loop, float64 coefficients
  double spectral_radius_quantized = 0.0;  // closed loop, the C's coefficients
};

// The unsaturated closed loop (v = u, r = 0) of plant and controller, state
// z = [x_plant; x_controller]:
//   [A + B Dy C,        B Cc      ]
//   [(By + Bv Dy) C,    Ac + Bv Cc]
Eigen::MatrixXd ClosedLoopMatrix(const DiscretePlant& plant, const DiscreteController& c);
// Spectral radius of ClosedLoopMatrix.
double ClosedLoopSpectralRadius(const DiscretePlant& plant, const DiscreteController& c);

// Runs `reference` and `candidate` through the runner and compares their u;
// checks the poles when a plant is given. Fails when the quantized poles are
// unstable or a state store saturated. `state_saturations` is read after
// the runs (fixed point), may be null.
QuantizedLoopReport CheckQuantizedLoop(const ClosedLoopRunner& runner,
                                       const ControllerCallable& reference,
                                       const ControllerCallable& candidate,
                                       const std::function<int()>& state_saturations,
                                       const DiscreteController& reference_coefficients,
                                       const DiscreteController& quantized_coefficients,
                                       const std::optional<DiscretePlant>& plant,
                                       const QuantizedLoopOptions& options = {});

}  // namespace qlcc::codegen
