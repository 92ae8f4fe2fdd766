#include "compiler/verify/plant_factory.h"

#include "compiler/spec/nonlinear_plant.h"
#include "compiler/verify/nonlinear_plant_simulator.h"

namespace qlcc::verify {

PlantFactory MakePlantFactory(const Problem& problem) {
  if (problem.spec.plant.kind == PlantSpec::Kind::kNonlinear) {
    const LinearizationResult lin = LinearizeNonlinearPlant(*problem.spec.plant.nonlinear);
    if (lin.linearization) {
      auto model = std::make_shared<Linearization>(*lin.linearization);
      return [model] { return std::make_unique<NonlinearPlantSimulator>(*model); };
    }
  }
  const lti::StateSpace plant = problem.plant_ss;
  return [plant] { return std::make_unique<LinearPlantSimulator>(plant); };
}

}  // namespace qlcc::verify
