#pragma once
// Hand-made controllers for the codegen tests (the design stage's output is
// not needed): each is a DiscreteController in the form of
// discrete_controller.h for the discrete plant
//   x+ = a x + b v, y = x,  a = exp(-Ts), b = 1 - a   (ZOH of 1/(s+1), Ts = 0.01)
// with closed forms written out below, so their numbers can be checked by hand.
#include <cmath>
#include <string>

#include "compiler/codegen/generate_code.h"
#include "compiler/codegen/quantized_loop_check.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen::testing {

inline constexpr double kTs = 0.01;

inline DiscretePlant FirstOrderPlant() {
  DiscretePlant p;
  const double a = std::exp(-kTs);
  p.A = Eigen::MatrixXd::Constant(1, 1, a);
  p.B = Eigen::VectorXd::Constant(1, 1.0 - a);
  p.C = Eigen::RowVectorXd::Constant(1, 1.0);
  return p;
}

inline Saturation Limits() { return {-1.5, 1.5}; }

// PI with back-calculation: u = kp (r - y) + ki z,
//   z+ = z + Ts (r - y) + Ts kt (v - u)
// Folding u into the update: Ac = 1 - Ts kt ki = 0.6 (Schur: the l1 gain is
// finite), Br = Ts (1 - kt kp), By = -Ts (1 - kt kp), Bv = Ts kt.
// At rest at y0 (r = y0, v = u = y0 because the plant's DC gain is 1):
// z0 = y0 / ki.
inline DiscreteController PiBackCalculation() {
  const double kp = 2.0, ki = 20.0, kt = 2.0;
  DiscreteController c;
  c.architecture = Architecture::kServo;
  c.sample_time = kTs;
  c.Ac = Eigen::MatrixXd::Constant(1, 1, 1.0 - kTs * kt * ki);
  c.Br = Eigen::VectorXd::Constant(1, kTs * (1.0 - kt * kp));
  c.By = Eigen::VectorXd::Constant(1, -kTs * (1.0 - kt * kp));
  c.Bv = Eigen::VectorXd::Constant(1, kTs * kt);
  c.Cc = Eigen::RowVectorXd::Constant(1, ki);
  c.Dr = kp;
  c.Dy = -kp;
  c.limits = Limits();
  c.init_per_y = Eigen::VectorXd::Constant(1, 1.0 / ki);
  c.state_names = {"integrator"};
  return c;
}

// Observer-based servo with a plain integrator (no back-calculation): the
// integrator's eigenvalue of Ac is exactly 1 (marginal), the observer's is
// a - L. States (xhat, z):
//   u = -K xhat + ki z
//   xhat+ = (a - L) xhat + b v + L y,   z+ = z + Ts (r - y)
// At rest at y0: xhat0 = y0, v0 = y0 -> z0 = (1 + K) y0 / ki.
inline DiscreteController ObserverServoMarginal() {
  const double a = std::exp(-kTs), b = 1.0 - a, L = 0.2, K = 1.0, ki = 10.0;
  DiscreteController c;
  c.architecture = Architecture::kServo;
  c.sample_time = kTs;
  c.Ac = Eigen::MatrixXd::Zero(2, 2);
  c.Ac(0, 0) = a - L;
  c.Ac(1, 1) = 1.0;
  c.Br = Eigen::Vector2d(0.0, kTs);
  c.By = Eigen::Vector2d(L, -kTs);
  c.Bv = Eigen::Vector2d(b, 0.0);
  c.Cc = Eigen::RowVector2d(-K, ki);
  c.Dr = 0.0;
  c.Dy = 0.0;
  c.limits = Limits();
  c.init_per_y = Eigen::Vector2d(1.0, (1.0 + K) / ki);
  c.state_names = {"xhat", "integrator"};
  return c;
}

// ADRC of the first-order plant (b0 = 1): extended state observer (z1 ~ y,
// z2 ~ total disturbance f = -x) with a double pole p = exp(-wo Ts), wo = 50:
//   z1+ = (1 - l1) z1 + Ts z2 + Ts b0 v + l1 y,  z2+ = -l2 z1 + z2 + l2 y
//   l1 = 2 - 2p, l2 = (1 - p)^2 / Ts   (char. polynomial (lambda - p)^2)
//   u = (kp (r - z1) - z2) / b0,  kp = 10
// At rest at y0: z1 = y0, z2 = -y0 (f = -x), u = y0.
inline DiscreteController AdrcFirstOrder() {
  const double b0 = 1.0, kp = 10.0, p = std::exp(-50.0 * kTs);
  const double l1 = 2.0 - 2.0 * p, l2 = (1.0 - p) * (1.0 - p) / kTs;
  DiscreteController c;
  c.architecture = Architecture::kAdrc;
  c.sample_time = kTs;
  c.Ac = Eigen::MatrixXd(2, 2);
  c.Ac << 1.0 - l1, kTs, -l2, 1.0;
  c.Br = Eigen::Vector2d(0.0, 0.0);
  c.By = Eigen::Vector2d(l1, l2);
  c.Bv = Eigen::Vector2d(kTs * b0, 0.0);
  c.Cc = Eigen::RowVector2d(-kp / b0, -1.0 / b0);
  c.Dr = kp / b0;
  c.Dy = 0.0;
  c.limits = Limits();
  c.init_per_y = Eigen::Vector2d(1.0, -1.0);
  c.state_names = {"z1_output", "z2_disturbance"};
  return c;
}

// A static gain (order 0): u = 0.8 (r - y). Exercises the zero-dimension guards.
inline DiscreteController StaticGain() {
  DiscreteController c;
  c.architecture = Architecture::kServo;
  c.sample_time = kTs;
  c.Ac = Eigen::MatrixXd(0, 0);
  c.Br = c.By = c.Bv = c.init_per_y = Eigen::VectorXd(0);
  c.Cc = Eigen::RowVectorXd(0);
  c.Dr = 0.8;
  c.Dy = -0.8;
  c.limits = Limits();
  return c;
}

inline Spec TestSpec(const std::string& prefix, Numeric numeric) {
  Spec spec;
  spec.name = "codegen_test_" + prefix;
  spec.saturation = Limits();
  spec.reference.kind = Reference::Kind::kStep;
  spec.reference.step_max = 1.0;
  spec.specs.steady_state_error = 0.01;
  ImplementationSpec impl;
  impl.sample_time_s = kTs;
  impl.numeric = numeric;
  impl.prefix = prefix;
  spec.implementation = impl;
  return spec;
}

inline CodegenInput TestInput(const DiscreteController& c, const std::string& prefix, Numeric numeric,
                              ImplementationSpec::Layout layout = ImplementationSpec::Layout::kTables) {
  CodegenInput in;
  in.controller = c;
  in.spec = TestSpec(prefix, numeric);
  in.spec.implementation->layout = layout;
  in.spec_text = "{\"test\": \"" + prefix + "\"}";
  in.plant = FirstOrderPlant();
  return in;
}

struct NamedController {
  std::string name;
  DiscreteController (*make)();
};

inline std::vector<NamedController> AllTestControllers() {
  return {{"pi", PiBackCalculation}, {"obs", ObserverServoMarginal}, {"adrc", AdrcFirstOrder},
          {"gain", StaticGain}};
}

// Every hand-made controller in every numeric type, the fixed-point ones in
// both layouts: prefix <name>_<numeric>, and <name>_<numeric>_unrolled.
struct TestCase {
  std::string prefix;
  DiscreteController (*make)();
  Numeric numeric;
  ImplementationSpec::Layout layout;
  CodegenInput Input() const { return TestInput(make(), prefix, numeric, layout); }
};

inline std::vector<TestCase> AllTestCases() {
  std::vector<TestCase> cases;
  for (const auto& tc : AllTestControllers()) {
    for (Numeric numeric : {Numeric::kFloat32, Numeric::kFloat64, Numeric::kQ15, Numeric::kQ31}) {
      const std::string prefix = tc.name + "_" + NumericName(numeric);
      cases.push_back({prefix, tc.make, numeric, ImplementationSpec::Layout::kTables});
      if (IsFixedPoint(numeric))
        cases.push_back({prefix + "_unrolled", tc.make, numeric, ImplementationSpec::Layout::kUnrolled});
    }
  }
  return cases;
}

}  // namespace qlcc::codegen::testing
