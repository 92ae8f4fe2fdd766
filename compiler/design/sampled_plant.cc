#include "compiler/design/sampled_plant.h"

namespace qlcc::design {

lti::DiscreteStateSpace SampledPlant(const Problem& problem, double sample_time) {
  const lti::DiscreteStateSpace zoh = lti::DiscretizeZoh(problem.plant_ss, sample_time);
  const bool delayed = problem.spec.implementation && problem.spec.implementation->computation_delay == 1;
  return delayed ? lti::WithOneSampleInputDelay(zoh) : zoh;
}

}  // namespace qlcc::design
