#pragma once
// The report tests' sample: a real compile, through the pipeline qlcc compile
// runs (driver::RunCompilePipeline), of a servo for G_P = 1/(s^2 + 0.4 s + 1)
// (qlc-theory.md section 3: P0 = 1, hi = 5, e_ss* = 1 % gives the bound 5.05)
// in q31, with a fixed PI as its baseline; and the same spec with a step of 6,
// beyond that bound. Each is compiled once per test process.
//
// The loci plots of a tf design are drawn from the seed's PI structure
// (22 s + 200)/s-like locus of 1 + K_e (s + 0.5)/s G_P, whose roots are those
// of s^3 + 0.4 s^2 + (1 + K_e) s + 0.5 K_e (a closed form, so the plot tests
// know every point), added to the sample's plot data by WithLoci.
// Header-only: shared by tests/unit/report and tests/report/.
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "compiler/driver/compile_pipeline.h"
#include "compiler/lti/polynomial.h"
#include "compiler/report/report_document.h"
#include "compiler/spec/parse_spec.h"
#include "compiler/spec/problem.h"

namespace qlcc::report::testing {

inline std::string SampleSpecText(double step) {
  return R"({"qlcc": 1, "name": "second-order-servo",
    "plant": {"tf": {"num": [1], "den": [1, 0.4, 1]}},
    "actuator": {"saturation": {"min": -5, "max": 5}},
    "reference": {"step": {"max": )" +
         std::to_string(step) + R"(}},
    "specs": {"overshoot_pct": 10, "settling_time_s": 6, "steady_state_error": 0.01},
    "controller": {"architecture": "servo"},
    "implementation": {"sample_time_s": 0.01, "numeric": "q31", "prefix": "servo"},
    "baselines": [{"name": "PI 2 + 1/s", "note": "a fixed PI | same plant", "tf": {"num": [2, 1], "den": [1, 0]}}]})";
}

struct Sample {
  Problem problem;
  driver::CompileRun run;
  nlohmann::json document;  // BuildReportDocument of the run
  PlotData plots;           // BuildPlotData of the run
};

// `measure_target_size`: whether the Cortex-M4 compiler is called (a missing
// one gives the report's "not measured" row).
inline Sample CompileSample(double step, const codegen::TargetSizeOptions& size = {}, bool measure = false) {
  Sample s;
  const ParseResult parsed = ParseSpec(SampleSpecText(step));
  LowerResult lowered = Lower(*parsed.spec);
  s.problem = *lowered.problem;
  driver::CompileOptions options;
  options.spec_file = "sample.json";
  options.spec_text = SampleSpecText(step);
  options.measure_target_size = measure;
  options.target_size = size;
  s.run = driver::RunCompilePipeline(s.problem, options);
  s.run.results.problem = &s.problem;
  s.document = BuildReportDocument(s.run.results);
  s.plots = BuildPlotData(s.run.results);
  return s;
}

// The servo that meets its specs, step 2 (u peaks near 90 % of the limits).
inline const Sample& GoodSample() {
  static const Sample sample = CompileSample(2.0);
  return sample;
}

// Step 6 > hi P0 / (1 - e_ss*) = 5 / 0.99 = 5.0505: no controller exists.
inline const Sample& InfeasibleSample() {
  static const Sample sample = CompileSample(6.0);
  return sample;
}

// Roots of s^3 + 0.4 s^2 + (1 + K_e) s + 0.5 K_e for K_e on a grid from 0 to
// k_max, sorted into continuous branches by nearest neighbour.
inline std::vector<std::vector<std::complex<double>>> PiLocusBranches(double k_max, int points) {
  std::vector<std::vector<std::complex<double>>> branches(3);
  for (int i = 0; i < points; ++i) {
    const double ke = k_max * std::pow(static_cast<double>(i) / (points - 1), 2.0);
    const Eigen::VectorXcd roots = lti::PolyRoots((Eigen::VectorXd(4) << 1, 0.4, 1 + ke, 0.5 * ke).finished());
    std::vector<std::complex<double>> r(roots.data(), roots.data() + roots.size());
    if (i == 0) {
      std::sort(r.begin(), r.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
      for (int b = 0; b < 3; ++b) branches[b].push_back(r[b]);
      continue;
    }
    std::vector<bool> used(3, false);
    for (int b = 0; b < 3; ++b) {
      int best = -1;
      for (int j = 0; j < 3; ++j)
        if (!used[j] && (best < 0 || std::abs(r[j] - branches[b].back()) < std::abs(r[best] - branches[b].back())))
          best = j;
      used[best] = true;
      branches[b].push_back(r[best]);
    }
  }
  return branches;
}

// The sample's plot data with an S-root locus (K_e* = 6.25, the design at
// K_e = 2, the region Re s <= -0.5, damping >= 0.5) and a tracking-error
// locus mu_e = r0 / (1 + K P0) of a proportional loop.
inline PlotData WithLoci(PlotData plots) {
  RootLocusPlotData locus;
  locus.classical_branches = PiLocusBranches(40.0, 400);
  locus.s_branches = PiLocusBranches(6.25, 200);
  for (const auto& b : locus.s_branches) locus.termination_points.push_back(b.back());
  locus.open_loop_poles = {{0, 0}, {-0.2, std::sqrt(0.96)}, {-0.2, -std::sqrt(0.96)}};
  locus.open_loop_zeros = {{-0.5, 0}};
  for (const auto& b : PiLocusBranches(2.0, 2)) locus.design_points.push_back(b.back());
  locus.admissible_region = AdmissibleRegionData{-0.5, 0.5};
  plots.root_locus = locus;
  TrackingErrorLocusPlotData te;
  for (int i = 0; i <= 60; ++i) {
    const double K = std::pow(10.0, -2.0 + 4.0 * i / 60.0);
    te.gain.push_back(K);
    te.mu_e.push_back(2.0 / (1.0 + K));
  }
  te.design_gain = 2.0;
  plots.tracking_error_locus = te;
  return plots;
}

}  // namespace qlcc::report::testing
