#include "compiler/codegen/step_cost.h"

#include <cassert>

namespace qlcc::codegen {

namespace {

bool Unrolled(ImplementationSpec::Layout layout) { return layout == ImplementationSpec::Layout::kUnrolled; }

int64_t Bound(const StepCostConstants& k, int macs, int rows) {
  return static_cast<int64_t>(k.margin) * (static_cast<int64_t>(k.mac_instructions) * macs +
                                           static_cast<int64_t>(k.store_instructions) * rows + k.fixed_overhead);
}

nlohmann::json ConstantsJson(const StepCostConstants& k) {
  return {{"instructions_per_mac", k.mac_instructions},
          {"instructions_per_row", k.store_instructions},
          {"fixed_overhead", k.fixed_overhead},
          {"margin", k.margin}};
}

}  // namespace

StepCostConstants StepCostConstantsFor(Numeric numeric, ImplementationSpec::Layout layout) {
  if (!IsFixedPoint(numeric)) return {2, 1, 12, 2};
  if (Unrolled(layout)) return {numeric == Numeric::kQ31 ? 4 : 6, 12, 24, 1};
  return {numeric == Numeric::kQ31 ? 8 : 13, 24, 12, 2};
}

std::optional<StepCostConstants> CortexM4ConstantsFor(Numeric numeric, ImplementationSpec::Layout layout) {
  if (!IsFixedPoint(numeric)) return std::nullopt;
  if (Unrolled(layout)) return StepCostConstants{numeric == Numeric::kQ31 ? 3 : 4, 16, 40, 1};
  return StepCostConstants{numeric == Numeric::kQ31 ? 7 : 11, 40, 40, 2};
}

int StepMultiplyAccumulates(Numeric numeric, int order, const FixedPointRealization* fixed) {
  if (IsFixedPoint(numeric)) {
    assert(fixed != nullptr);
    int macs = static_cast<int>(fixed->u_row.terms.size());
    for (const auto& row : fixed->state_rows) macs += static_cast<int>(row.terms.size());
    return macs;
  }
  return (order + 2) + order * (order + 3);
}

StepCost EstimateStepCost(Numeric numeric, ImplementationSpec::Layout layout, int order,
                          const FixedPointRealization* fixed) {
  StepCost c;
  c.macs = StepMultiplyAccumulates(numeric, order, fixed);
  c.stored_rows = order + 1;
  c.constants = StepCostConstantsFor(numeric, layout);
  c.instruction_bound = Bound(c.constants, c.macs, c.stored_rows);
  c.cortex_m4 = CortexM4ConstantsFor(numeric, layout);
  if (c.cortex_m4) c.cortex_m4_bound = Bound(*c.cortex_m4, c.macs, c.stored_rows);
  return c;
}

nlohmann::json StepCost::ToJson() const {
  nlohmann::json j = ConstantsJson(constants);
  j["macs"] = macs;
  j["stored_rows"] = stored_rows;
  j["instruction_bound"] = instruction_bound;
  j["formula"] = "instructions per step <= m (w M + s R + F)";
  j["measured"] = "callgrind instructions per step of the host build: make bench (bench/step_instructions.sh DIR)";
  if (cortex_m4) {
    nlohmann::json t = ConstantsJson(*cortex_m4);
    t["instruction_bound"] = cortex_m4_bound;
    t["measured"] =
        "instructions executed per step under qemu-system-arm (mps2-an386, one instruction per translation "
        "block): make bench (bench/cortex_m4_step_instructions.sh DIR)";
    j["cortex_m4"] = t;
  } else {
    j["cortex_m4"] = nullptr;
  }
  return j;
}

}  // namespace qlcc::codegen
