#pragma once
// The plant as the discrete controller sees it at its samples: the exact ZOH
// of the plant at the sample time, with the one-sample input delay of
// implementation.computation_delay = 1 (lti::WithOneSampleInputDelay). Every
// discrete analysis of a design (closed-loop poles, quasilinear gain,
// signal ranges) is made on it.
#include "compiler/lti/discretize.h"
#include "compiler/spec/problem.h"

namespace qlcc::design {

lti::DiscreteStateSpace SampledPlant(const Problem& problem, double sample_time);

}  // namespace qlcc::design
