#pragma once
// Plants and problems shared by the design tests.
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/problem.h"

namespace qlcc::design::testing {

// qlc-theory.md section 8, output in mm: -3473120 / (s^3 + 212.615 s^2 - 980 s - 208362.7).
inline lti::TransferFunction MaglevMm() {
  return lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, -3473120.0),
                                   (Eigen::VectorXd(4) << 1, 212.615, -980, -208362.7).finished());
}

// A Problem built directly (no parser): the plant, limits, steps +-step, specs.
inline Problem MakeProblem(const lti::TransferFunction& g, Saturation limits, double step,
                           double overshoot_pct, double settling_s, double sample_time,
                           Architecture architecture) {
  Problem p;
  p.plant_tf = g;
  p.plant_ss = lti::ToStateSpace(g);
  p.plant_dc = lti::ComputeDcGain(g);
  p.spec.plant.tf = g;
  p.spec.saturation = limits;
  p.spec.reference.kind = Reference::Kind::kStep;
  p.spec.reference.step_max = step;
  p.spec.specs.overshoot_pct = overshoot_pct;
  p.spec.specs.settling_time_s = settling_s;
  p.spec.specs.steady_state_error = 0.01;
  p.spec.controller.architecture = architecture;
  ImplementationSpec im;
  im.sample_time_s = sample_time;
  p.spec.implementation = im;
  return p;
}

inline Problem MaglevProblem(Architecture architecture) {
  return MakeProblem(MaglevMm(), {-1.2, 10.8}, 2.0, 5.0, 0.15, 0.0002, architecture);
}

}  // namespace qlcc::design::testing
