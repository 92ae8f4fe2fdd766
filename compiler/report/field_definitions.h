#pragma once
// report.json's `conventions.fields`: the definition of every number of the
// report that is not a figure of a run (those are `conventions.metrics`),
// keyed by the pattern of its JSON pointer (array indices and map keys "*";
// the pointers of the verification's run set written under /verification).
#include <nlohmann/json.hpp>

namespace qlcc::report {

// {pattern: definition}, for every number-valued pointer of
// dsl-spec/report.schema.json outside `spec`.
const nlohmann::json& FieldDefinitions();

}  // namespace qlcc::report
