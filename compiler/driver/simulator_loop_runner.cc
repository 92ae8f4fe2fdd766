#include "compiler/driver/simulator_loop_runner.h"

#include <cmath>
#include <stdexcept>

#include "compiler/lti/numerical_error.h"

namespace qlcc::driver {

codegen::ClosedLoopRunner MakeSimulatorLoopRunner(PlantFactory make_plant, double sample_time,
                                                  std::vector<codegen::LoopScenario> scenarios, int computation_delay) {
  return [make_plant = std::move(make_plant), sample_time, scenarios = std::move(scenarios),
          computation_delay](const codegen::ControllerCallable& controller) {
    std::vector<codegen::LoopTrace> traces;
    for (const codegen::LoopScenario& s : scenarios) {
      std::unique_ptr<verify::PlantSimulator> plant = make_plant();
      plant->Reset();
      const double y_rest = plant->Output();
      if (std::abs(s.y0 - y_rest) > 1e-12 * (1.0 + std::abs(y_rest))) {
        throw std::invalid_argument("simulator loop runner: scenario " + s.name +
                                    " does not start at the plant's rest output");
      }
      codegen::LoopTrace t;
      t.name = s.name;
      controller.init(y_rest);
      double held = plant->RestInput();
      for (int k = 0; k < s.steps; ++k) {
        const double y = plant->Output();
        if (!std::isfinite(y)) {
          throw NumericalError("the quantized loop diverged in scenario " + s.name,
                               "use a wider numeric type");
        }
        const double v = controller.step(s.r, y);
        t.r.push_back(s.r);
        t.y.push_back(y);
        t.u.push_back(v);
        if (computation_delay == 0) held = v;
        plant->Advance(held, sample_time);
        held = v;
      }
      traces.push_back(std::move(t));
    }
    return traces;
  };
}

}  // namespace qlcc::driver
