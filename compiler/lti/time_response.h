#pragma once
// Step and impulse responses on a uniform time grid, computed exactly by ZOH
// stepping (the input is constant between samples for a step).
#include <vector>

#include "compiler/lti/state_space.h"

namespace qlcc::lti {

struct TimeResponse {
  std::vector<double> t;
  std::vector<double> y;
};
TimeResponse StepResponse(const StateSpace& sys, double t_final, int samples);
TimeResponse ImpulseResponse(const StateSpace& sys, double t_final, int samples);

}  // namespace qlcc::lti
