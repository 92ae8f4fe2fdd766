// The conventions block defines every number report.json can hold: each
// number-valued pointer of dsl-spec/report.schema.json (outside the spec's
// echo), each number of the golden reports and of the sample compile, by the
// block's own lookup rule; and it defines nothing the schema lacks.
#include "compiler/report/conventions.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/unit/report/sample_report.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

std::string SourceDir() {
  const char* src = std::getenv("QLCC_SOURCE_DIR");
  return src ? src : QLCC_SOURCE_DIR;
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string Join(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& t : path) out += "/" + t;
  return out;
}

// Every pointer at which the schema lets a number stand (a JSON number, a
// number constant or $defs/number), array items written "*" and a map's
// values "*".
class SchemaNumbers {
 public:
  explicit SchemaNumbers(const json& schema) : defs_(schema.at("$defs")) {
    std::vector<std::string> path;
    Walk(schema, path, {});
  }
  const std::set<std::vector<std::string>>& paths() const { return paths_; }

 private:
  static bool IsNumberType(const json& type) {
    if (type.is_string()) return type == "number" || type == "integer";
    if (type.is_array())
      for (const json& t : type)
        if (IsNumberType(t)) return true;
    return false;
  }

  // The keywords this walk understands; a schema that uses another one
  // (patternProperties, if, a tuple of items, ...) fails the test instead of
  // hiding numbers from it.
  static bool Known(const std::string& keyword) {
    static const std::set<std::string> known = {"$ref",
                                                "$schema",
                                                "$id",
                                                "$defs",
                                                "title",
                                                "description",
                                                "type",
                                                "properties",
                                                "items",
                                                "oneOf",
                                                "anyOf",
                                                "allOf",
                                                "additionalProperties",
                                                "required",
                                                "enum",
                                                "const",
                                                "minItems",
                                                "maxItems",
                                                "minimum",
                                                "maximum",
                                                "exclusiveMinimum",
                                                "pattern",
                                                "format",
                                                "default",
                                                "examples",
                                                "minLength",
                                                "maxLength"};
    return known.contains(keyword);
  }

  void Walk(const json& node, std::vector<std::string>& path, std::set<std::string> seen) {
    if (!node.is_object()) return;
    if (path.size() == 1 && path[0] == "spec") return;
    for (const auto& [keyword, value] : node.items())
      EXPECT_TRUE(Known(keyword)) << Join(path) << ": schema keyword " << keyword << " is not walked";
    if (node.contains("enum")) {
      for (const json& v : node["enum"]) EXPECT_FALSE(v.is_number()) << Join(path) << ": a numeric enum";
    }
    if (node.contains("items")) {
      EXPECT_TRUE(node["items"].is_object()) << Join(path) << ": items as a tuple";
    }
    if (node.contains("$ref")) {
      const std::string ref = node["$ref"].get<std::string>();
      EXPECT_TRUE(ref.starts_with("#/$defs/")) << Join(path) << ": $ref " << ref;
      const std::string name = ref.substr(std::string("#/$defs/").size());
      if (name == "number") {
        paths_.insert(path);
      } else if (seen.insert(name).second) {
        Walk(defs_[name], path, seen);
      }
    }
    if (node.contains("type") && IsNumberType(node["type"])) paths_.insert(path);
    if (node.contains("const") && node["const"].is_number()) paths_.insert(path);
    for (const char* alternatives : {"oneOf", "anyOf", "allOf"})
      if (node.contains(alternatives))
        for (const json& alt : node[alternatives]) Walk(alt, path, seen);
    if (node.contains("properties")) {
      for (const auto& [key, p] : node["properties"].items()) {
        if (path.empty() && key == "conventions") continue;
        path.push_back(key);
        Walk(p, path, seen);
        path.pop_back();
      }
    }
    for (const char* element : {"items", "additionalProperties"}) {
      if (node.contains(element) && node[element].is_object()) {
        path.push_back("*");
        Walk(node[element], path, seen);
        path.pop_back();
      }
    }
  }

  const json defs_;
  std::set<std::vector<std::string>> paths_;
};

const SchemaNumbers& Schema() {
  static const SchemaNumbers numbers(ReadJson(SourceDir() + "/dsl-spec/report.schema.json"));
  return numbers;
}

TEST(Conventions, EveryNumberTheSchemaAllowsIsDefined) {
  const json block = ConventionsJson();
  ASSERT_GT(Schema().paths().size(), 500u);
  for (const std::vector<std::string>& path : Schema().paths())
    EXPECT_NE(DefinitionOf(block, path), "") << Join(path) << " has no definition in the conventions";
}

// No entry of `fields` names a pointer the schema lacks (a renamed key would
// leave its definition behind), and every definition says something.
TEST(Conventions, EveryFieldDefinesANumberOfTheSchema) {
  const json block = ConventionsJson();
  std::set<std::string> used;
  for (const std::vector<std::string>& path : Schema().paths()) used.insert(DefinitionOf(block, path));
  for (const auto& [pattern, text] : block["fields"].items()) {
    EXPECT_TRUE(used.contains("fields" + pattern)) << pattern << " defines no number of the schema";
    EXPECT_GE(text.get<std::string>().size(), 20u) << pattern;
    for (char c : text.get<std::string>()) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << pattern << ": not plain ASCII";
  }
  for (const auto& [key, text] : block["metrics"].items()) EXPECT_GE(text.get<std::string>().size(), 20u) << key;
  for (const char* key : {"lookup", "run_lengths", "worst_figures", "margins", "predictions", "closed_loop_poles"})
    EXPECT_TRUE(block[key].is_string()) << key;
}

// The lookup rule as the block states it, on pointers whose definition is
// known: a run set's pointer reads as /verification's, a statistic's value and
// a complex number's parts are defined by their container, and a key that is
// not a number of the schema has no definition.
TEST(Conventions, LookupFollowsTheStatedRule) {
  const json block = ConventionsJson();
  EXPECT_EQ(DefinitionOf(block, {"verification", "runs", "*", "overshoot_pct"}), "metrics/overshoot_pct");
  EXPECT_EQ(DefinitionOf(block, {"verification", "float64_reference", "runs", "*", "overshoot_pct"}),
            "metrics/overshoot_pct");
  EXPECT_EQ(DefinitionOf(block, {"verification", "random_runs", "*", "sigma_u", "half_width_95"}), "metrics/sigma_u");
  EXPECT_EQ(DefinitionOf(block, {"plant", "poles", "*", "re"}), "fields/plant/poles");
  EXPECT_EQ(DefinitionOf(block, {"design", "predicted_quasilinear", "N"}), "fields/design/predicted_quasilinear/N");
  EXPECT_EQ(DefinitionOf(block, {"verification", "nonlinear", "float64_extreme_steps", "runs", "*", "max_abs_u"}),
            "metrics/max_abs_u");
  EXPECT_EQ(DefinitionOf(block, {"design", "gains", "K1"}), "fields/design/gains/*");
  EXPECT_EQ(DefinitionOf(block, {"quasilinear", "monte_carlo", "sigma_u", "mean"}),
            "fields/quasilinear/monte_carlo/sigma_u/mean");
  // A token with "/" or "~" is escaped as a JSON pointer writes it.
  EXPECT_EQ(DefinitionOf(json{{"fields", {{"/a~1b/c~0d", "x"}}}}, {"a/b", "c~d"}), "fields/a~1b/c~0d");
  // A block without its parts defines nothing (and does not fail).
  EXPECT_EQ(DefinitionOf(json::object(), {"plant", "order"}), "");
  EXPECT_EQ(DefinitionOf(block, {"plant", "no_such_key"}), "");
  EXPECT_EQ(DefinitionOf(block, {"verification", "runs", "*", "no_such_key"}), "");
}

// A report's block keeps the definitions of the numbers it holds, and each of
// them has one: the sample compile (a design, verified, emitted), the
// infeasible one, and every golden report.
void ExpectEveryNumberDefined(const json& report, const std::string& name) {
  ASSERT_TRUE(report.contains("conventions")) << name;
  const json& block = report["conventions"];
  size_t numbers = 0;
  ForEachNumber(report, [&](const std::vector<std::string>& path) {
    ++numbers;
    EXPECT_NE(DefinitionOf(block, path), "") << name << ": " << Join(path);
  });
  EXPECT_GT(numbers, 10u) << name;
}

TEST(Conventions, EveryNumberOfAReportIsDefinedInItsBlock) {
  ExpectEveryNumberDefined(testing::GoodSample().document, "sample");
  ExpectEveryNumberDefined(testing::InfeasibleSample().document, "infeasible sample");
  // The block is the full one restricted to what the report holds.
  const json& block = testing::GoodSample().document["conventions"];
  EXPECT_LT(block["fields"].size(), ConventionsJson()["fields"].size());
  EXPECT_EQ(block["metrics"], ConventionsJson()["metrics"]);
  size_t goldens = 0;
  for (const auto& dir : std::filesystem::directory_iterator(SourceDir() + "/tests/compile/golden")) {
    const std::filesystem::path path = dir.path() / "report.json";
    if (!std::filesystem::exists(path)) continue;
    ExpectEveryNumberDefined(ReadJson(path.string()), path.string());
    ++goldens;
  }
  EXPECT_GE(goldens, 15u);
}

}  // namespace
}  // namespace qlcc::report
