#include "compiler/spec/problem.h"

#include "compiler/lti/polynomial.h"
#include "compiler/spec/nonlinear_plant.h"

namespace qlcc {

namespace {

// G(s) = gain * prod(s - z_i) / prod(s - p_i); ParseSpec checked the
// conjugate pairs PolyFromRoots relies on.
lti::TransferFunction ExpandZpk(const ZpkSpec& zpk) {
  auto to_vector = [](const std::vector<std::complex<double>>& roots) {
    Eigen::VectorXcd v(static_cast<Eigen::Index>(roots.size()));
    for (std::size_t i = 0; i < roots.size(); ++i) v(static_cast<Eigen::Index>(i)) = roots[i];
    return v;
  };
  const lti::Polynomial num = lti::PolyScale(lti::PolyFromRoots(to_vector(zpk.zeros)), zpk.gain);
  const lti::Polynomial den = lti::PolyFromRoots(to_vector(zpk.poles));
  return lti::MakeTransferFunction(num, den);
}

}  // namespace

LowerResult Lower(const Spec& spec) {
  LowerResult result;
  Problem problem;
  problem.spec = spec;
  PlantSpec& plant = problem.spec.plant;
  switch (plant.kind) {
    case PlantSpec::Kind::kTf:
      problem.plant_tf = lti::MakeTransferFunction(plant.tf.num, plant.tf.den);
      problem.plant_ss = lti::ToStateSpace(problem.plant_tf);
      break;
    case PlantSpec::Kind::kZpk:
      problem.plant_tf = ExpandZpk(*plant.zpk);
      problem.plant_ss = lti::ToStateSpace(problem.plant_tf);
      break;
    case PlantSpec::Kind::kSs:
      problem.plant_ss = *plant.ss;
      problem.plant_tf = lti::ToTransferFunction(problem.plant_ss);
      break;
    case PlantSpec::Kind::kNonlinear: {
      // Issue 7: parse the equations, solve the equilibrium, linearize there
      // (deviation variables, output scaled by output_scale).
      LinearizationResult linearized = LinearizeNonlinearPlant(*plant.nonlinear);
      result.diagnostics.Append(linearized.diagnostics);
      if (!linearized.linearization) return result;
      problem.plant_ss = linearized.linearization->model;
      problem.plant_tf = lti::ToTransferFunction(problem.plant_ss);
      break;
    }
  }
  plant.tf = problem.plant_tf;
  problem.plant_dc = lti::ComputeDcGain(problem.plant_tf);
  result.problem = std::move(problem);
  return result;
}

}  // namespace qlcc
