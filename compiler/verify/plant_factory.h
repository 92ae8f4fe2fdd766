#pragma once
// The plant a spec's loop is simulated on, for every verification of it: the
// integrated nonlinear equations when the plant is given by them (in the
// deviation variables of their linearization), else the exact ZOH of the
// linear plant. A factory, because each run needs its own simulator state.
#include <functional>
#include <memory>

#include "compiler/spec/problem.h"
#include "compiler/verify/plant_simulator.h"

namespace qlcc::verify {

using PlantFactory = std::function<std::unique_ptr<PlantSimulator>()>;

PlantFactory MakePlantFactory(const Problem& problem);

}  // namespace qlcc::verify
