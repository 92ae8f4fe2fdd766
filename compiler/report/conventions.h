#pragma once
// report.json's `conventions`: what every number of the report means, in
// words a reviewer can recompute from with report.json and qlc-theory.md, so
// that no definition lives only in the source. The definitions restate what
// the verify, design, qlc and codegen stages compute.
//
// A number is found by its JSON pointer (DefinitionOf): `fields` defines it
// by a pattern of its pointer, `metrics` by its key inside one of the objects
// `metrics_scope` lists (the figures of a run mean the same in every run).
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qlcc::report {

// The whole block: {"lookup", "run_sets", "metrics_scope", "metrics", "fields",
// "run_lengths", "worst_figures", "margins", "predictions", "closed_loop_poles"},
// `fields` holding the definition of every number the schema allows.
nlohmann::json ConventionsJson();

// The block for one report: `fields` restricted to the entries that define a
// number `report` holds (outside its `spec` echo, which the spec's own schema
// defines).
nlohmann::json ConventionsJson(const nlohmann::json& report);

// The entry of `conventions` that defines the number at `path` (the tokens of
// its JSON pointer, array indices written "*"): "fields/<pattern>" or
// "metrics/<key>"; empty when the block defines no such number.
std::string DefinitionOf(const nlohmann::json& conventions, const std::vector<std::string>& path);

// Calls `visit(path)` for every number of `report` outside `spec` and
// `conventions`: a JSON number or "inf", "-inf", "nan", with array indices in
// `path` written "*".
void ForEachNumber(const nlohmann::json& report, const std::function<void(const std::vector<std::string>&)>& visit);

}  // namespace qlcc::report
