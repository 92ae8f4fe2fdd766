// The conventions block covers every figure the schema lets a run carry:
// the number-valued keys of a step run, a load step run, a random run and a
// comparison row in dsl-spec/report.schema.json.
#include "compiler/report/conventions.h"

#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace qlcc::report {
namespace {

using nlohmann::json;

json Schema() {
  const char* src = std::getenv("QLCC_SOURCE_DIR");
  std::ifstream in(std::string(src ? src : QLCC_SOURCE_DIR) + "/dsl-spec/report.schema.json");
  return json::parse(in);
}

// A property whose value may be a number ($defs/number, alone or in a oneOf).
bool IsFigure(const json& p) {
  if (p.contains("$ref") && p["$ref"] == "#/$defs/number") return true;
  if (p.contains("oneOf"))
    for (const json& alt : p["oneOf"])
      if (IsFigure(alt)) return true;
  return false;
}

TEST(Conventions, EveryFigureOfARunIsDefined) {
  const json schema = Schema();
  const json& v = schema["properties"]["verification"]["oneOf"][1]["properties"];
  const json& rows = schema["properties"]["comparison"]["oneOf"][1]["properties"]["rows"];
  const json metrics = ConventionsJson()["metrics"];
  std::set<std::string> figures;
  for (const json* items :
       {&v["runs"]["items"], &v["load_steps"]["items"], &v["random_runs"]["items"], &rows["items"]}) {
    for (const auto& [key, p] : (*items)["properties"].items()) {
      // A random run's statistics are objects {value, half_width_95}.
      if (IsFigure(p) || key == "sigma_u" || key == "mu_u" || key == "sigma_y" || key == "N") figures.insert(key);
    }
  }
  // Bookkeeping, not figures of merit: where a run is and what it is of.
  for (const char* key : {"from", "to", "step", "step_time_s", "level", "size", "start_s", "settle_s", "samples"})
    figures.erase(key);
  ASSERT_GT(figures.size(), 15u);
  for (const std::string& key : figures) {
    EXPECT_TRUE(metrics.contains(key)) << key << " has no definition in the conventions";
    if (metrics.contains(key)) {
      EXPECT_GT(metrics[key].get<std::string>().size(), 20u) << key;
    }
  }
  for (const char* key : {"run_lengths", "worst_figures", "margins", "predictions", "closed_loop_poles"})
    EXPECT_TRUE(ConventionsJson()[key].is_string()) << key;
}

}  // namespace
}  // namespace qlcc::report
