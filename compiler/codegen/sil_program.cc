#include "compiler/codegen/sil_program.h"

#include <algorithm>
#include <string>

#include "compiler/codegen/number_format.h"

namespace qlcc::codegen {

using nlohmann::json;

namespace {

json Values(const Eigen::MatrixXd& m) {
  json list = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) list.push_back({{"value", FormatDoubleLiteral(m(i, j))}});
  return list;
}

// A spec limit, or "no spec" for the program's table.
json Limit(const std::optional<double>& limit) {
  if (!limit) return {{"value", "0.0"}, {"given", "0"}};
  return {{"value", FormatDoubleLiteral(*limit)}, {"given", "1"}};
}

}  // namespace

void AddSilViewModel(const SilScenario& sil, const DiscreteController& controller, json& model) {
  const DiscretePlant& p = sil.fine_plant;
  model["has_sil"] = true;
  model["sil_plant_order"] = std::to_string(p.A.rows());
  model["sil_ad"] = Values(p.A);
  model["sil_bd"] = Values(p.B);
  model["sil_cd"] = Values(p.C);
  model["sil_sub_steps"] = std::to_string(sil.sub_steps);
  model["sil_sample_time"] = FormatDoubleLiteral(controller.sample_time);
  model["sil_sub_step"] = FormatDoubleLiteral(controller.sample_time / sil.sub_steps);
  model["sil_y0"] = FormatDoubleLiteral(controller.offsets.y0);
  model["sil_u0"] = FormatDoubleLiteral(controller.offsets.u0);
  json runs = json::array();
  long longest = 1;
  for (const SilRun& r : sil.runs) {
    runs.push_back({{"from", FormatDoubleLiteral(r.from)},
                    {"to", FormatDoubleLiteral(r.to)},
                    {"step", FormatDoubleLiteral(r.step)},
                    {"first", std::to_string(r.first_sample)},
                    {"samples", std::to_string(r.samples)}});
    longest = std::max(longest, r.samples);
  }
  model["sil_runs"] = runs;
  model["sil_run_count"] = std::to_string(sil.runs.size());
  model["sil_max_fine"] = std::to_string(longest * sil.sub_steps + 1);
  model["sil_limits"] = json::array({Limit(sil.specs.overshoot_pct), Limit(sil.specs.settling_time_s),
                                     Limit(sil.specs.rise_time_s), Limit(sil.specs.steady_state_error)});
  model["sil_require_unsaturated"] = sil.require_unsaturated ? "1" : "0";
  model["sil_settling_band"] = FormatDoubleLiteral(sil.settling_band);
  model["sil_rise_low"] = FormatDoubleLiteral(sil.rise_low);
  model["sil_rise_high"] = FormatDoubleLiteral(sil.rise_high);
  model["sil_final_window"] = FormatDoubleLiteral(sil.final_window);
}

}  // namespace qlcc::codegen
