#pragma once
// Lifts what the stages' own ToJson layouts hold into the report's layout
// (dsl-spec/report.schema.json), so that the driver can pass them as they are:
//
//   design/design_controller.h ToJson under "design": existence, adjoint
//     bandwidth, gains (servo K, k_i, k_aw; ADRC b0, wc, wo, k), closed-loop
//     poles s and z, N, sample time, "feasible"/"reason";
//   verify/verify_design.h ToJson under "verification": "runs" -> steps and
//     checks ({metric, value, limit, pass} -> {name, value, required, met}),
//     "failures";
//   codegen/generate_code.h ReportJson under "codegen": fixed-point fraction
//     bits -> Q formats, macs_per_step.
//
// Only keys that are absent are filled; what the driver gave wins. Complex
// numbers given as [re, im] become {"re", "im"}.
#include <nlohmann/json.hpp>

namespace qlcc::report {

nlohmann::json LiftStageLayouts(const nlohmann::json& document);

}  // namespace qlcc::report
