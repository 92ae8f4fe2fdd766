#include "compiler/codegen/step_cost.h"

#include <cassert>

namespace qlcc::codegen {

StepCostConstants StepCostConstantsFor(Numeric numeric) {
  if (numeric == Numeric::kQ15 || numeric == Numeric::kQ31) return {13, 24, 12};
  return {2, 1, 12};
}

int StepMultiplyAccumulates(Numeric numeric, int order, const FixedPointRealization* fixed) {
  if (numeric == Numeric::kQ15 || numeric == Numeric::kQ31) {
    assert(fixed != nullptr);
    int macs = static_cast<int>(fixed->u_row.terms.size());
    for (const auto& row : fixed->state_rows) macs += static_cast<int>(row.terms.size());
    return macs;
  }
  return (order + 2) + order * (order + 3);
}

StepCost EstimateStepCost(Numeric numeric, int order, const FixedPointRealization* fixed) {
  StepCost c;
  c.macs = StepMultiplyAccumulates(numeric, order, fixed);
  c.stored_rows = order + 1;
  c.constants = StepCostConstantsFor(numeric);
  c.instruction_bound = 2 * (static_cast<int64_t>(c.constants.mac_instructions) * c.macs +
                             static_cast<int64_t>(c.constants.store_instructions) * c.stored_rows +
                             c.constants.fixed_overhead);
  return c;
}

nlohmann::json StepCost::ToJson() const {
  return {{"macs", macs},
          {"stored_rows", stored_rows},
          {"instructions_per_mac", constants.mac_instructions},
          {"instructions_per_row", constants.store_instructions},
          {"fixed_overhead", constants.fixed_overhead},
          {"instruction_bound", instruction_bound},
          {"formula", "instructions per step <= 2 (w M + s R + F)"},
          {"measured", "callgrind instructions per step of the host build: make bench "
                       "(bench/step_instructions.sh DIR)"}};
}

}  // namespace qlcc::codegen
