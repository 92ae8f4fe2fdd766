#pragma once
// report.json's `conventions`: what each figure of the runs, the margins and
// the pole lists means, in words a reviewer can recompute from, so that no
// definition lives only in the source. The definitions restate those of
// verify/step_metrics.h, verify/verify_design.h, verify/sampled_loop_analysis.h
// and design/random_load_comparison.h, where the code that computes them is.
#include <nlohmann/json.hpp>

namespace qlcc::report {

// {"metrics": {key: definition}, "run_lengths": ..., "worst_figures": ...,
//  "margins": ..., "predictions": ..., "closed_loop_poles": ...}: every figure key of a step run, a load step
// run, a random run and the comparison rows is in "metrics".
nlohmann::json ConventionsJson();

}  // namespace qlcc::report
