#include "compiler/design/baselines.h"

#include <algorithm>
#include <cmath>

#include "compiler/design/adrc_design.h"
#include "compiler/design/integrator_rest_state.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {
namespace {

BaselineRow Measure(const std::string& name, const std::string& note, const Problem& problem,
                    const DiscreteController& c) {
  BaselineRow row;
  row.name = name;
  row.note = note;
  // Judged by the same specs as the design, its load steps among them.
  verify::VerifyOptions o = verify::VerifyOptionsForSpec(problem.spec);
  o.require_unsaturated = false;  // measure, do not judge the effort
  o.effort_margin = 0.0;
  o.keep_trajectories = false;
  // A fixed settling time of 0.2 s stands in when the spec has none.
  o.duration_s = std::max(kBaselineMinDuration,
                          kBaselineSettlingMultiple * problem.spec.specs.settling_time_s.value_or(0.2));
  try {
    const verify::Verification v = verify::VerifyDesign(
        problem.plant_ss, c, verify::StepsToVerify(problem.spec.reference), problem.spec.specs, o);
    row.stable = v.sampled_loop.stable;
    for (const auto& run : v.runs) {
      row.overshoot_pct = std::max(row.overshoot_pct, run.response.overshoot_pct);
      row.settling_time_s = std::max(row.settling_time_s, run.response.settling_time_s);
      row.rise_time_s = std::max(row.rise_time_s, run.response.rise_time_s);
      row.steady_state_error = std::max(row.steady_state_error, run.response.steady_state_error);
      row.max_abs_u = std::max(row.max_abs_u, run.effort.max_abs_u);
      row.saturated_fraction = std::max(row.saturated_fraction, run.effort.saturated_fraction);
    }
    row.meets_specs = v.meets_specs;
  } catch (const NumericalError& e) {
    row.stable = false;
    row.note += std::string("; diverges: ") + e.what();
  }
  row.random_load = MeasureUnderRandomLoad(problem, c);
  return row;
}

// u = G_C (r - y), Tustin; at rest the integrator holds the rest input.
DiscreteController UnityFeedbackController(const lti::TransferFunction& gc, double T,
                                           const Saturation& limits, double rest_u_per_y) {
  const lti::DiscreteStateSpace d = lti::DiscretizeTustin(lti::ToStateSpace(gc), T);
  DiscreteController c;
  c.architecture = Architecture::kTf;
  c.sample_time = T;
  c.limits = limits;
  c.Ac = d.A;
  c.Br = d.B.col(0);
  c.By = -d.B.col(0);
  c.Bv = Eigen::VectorXd::Zero(d.order());
  c.Cc = d.C.row(0);
  c.Dr = d.D(0, 0);
  c.Dy = -d.D(0, 0);
  // Rest: e = 0, x = Ad x, Cc x = u0.
  c.init_per_y = IntegratorRestState(d.A, c.Cc, rest_u_per_y);
  for (int i = 0; i < d.order(); ++i) c.state_names.push_back("x" + std::to_string(i + 1));
  return c;
}

BaselineRow MeasureAdrc(const Problem& problem, const BaselineSpec& b) {
  const double T = problem.spec.implementation->sample_time_s;
  AdrcOptions o;
  o.b0 = b.b0;
  o.observer_bandwidth_ratio = b.observer_bandwidth_ratio;
  o.max_observer_bandwidth_ratio = b.observer_bandwidth_ratio;
  const double wc = b.wc.value_or(DominantPairFromSpecs(problem.spec.specs).wn);
  try {
    const AdrcDesign a = DesignAdrc(problem.plant_tf, problem.plant_ss, T, problem.spec.saturation, wc, o);
    return Measure(b.name, b.note, problem, a.controller);
  } catch (const NumericalError& e) {
    BaselineRow row;
    row.name = b.name;
    row.note = b.note + ": " + e.what();
    row.stable = false;
    return row;
  }
}

BaselineRow MeasureArchitecture(const Problem& problem, const BaselineSpec& b, const DesignResult& main) {
  const std::string prefix = b.note.empty() ? "" : b.note + "; ";
  // The same design already made as one of the main design's alternatives.
  for (const DesignResult::Alternative& a : main.alternatives) {
    if (a.architecture == b.architecture && a.intent == Intent::kInactive && a.controller &&
        problem.spec.controller.intent == Intent::kInactive) {
      Problem p = problem;
      p.spec.controller.architecture = b.architecture;
      return Measure(b.name, prefix + "limited by " + a.limiting_constraint, p, *a.controller);
    }
  }
  std::optional<DesignResult> other;
  Problem p = problem;
  if (b.architecture != problem.spec.controller.architecture) {
    p.spec.controller.architecture = b.architecture;
    DesignOptions o;
    o.design_alternatives = false;
    other = DesignController(p, o);
  }
  const DesignResult& r = other ? *other : main;
  if (!r.controller) {
    BaselineRow row;
    row.name = b.name;
    row.note = prefix + r.reason;
    row.stable = false;
    return row;
  }
  return Measure(b.name, prefix + "limited by " + r.limiting_constraint, p, *r.controller);
}

}  // namespace

std::vector<BaselineRow> MeasureBaselines(const Problem& problem, const DesignResult& main) {
  std::vector<BaselineRow> rows;
  const double T = problem.spec.implementation->sample_time_s;
  const double rest_u = problem.plant_dc.infinite ? 0.0 : 1.0 / problem.plant_dc.value;
  for (const BaselineSpec& b : problem.spec.baselines) {
    switch (b.kind) {
      case BaselineSpec::Kind::kTransferFunction:
        rows.push_back(Measure(b.name, b.note, problem,
                               UnityFeedbackController(*b.tf, T, problem.spec.saturation, rest_u)));
        break;
      case BaselineSpec::Kind::kAdrc:
        rows.push_back(MeasureAdrc(problem, b));
        break;
      case BaselineSpec::Kind::kArchitecture:
        rows.push_back(MeasureArchitecture(problem, b, main));
        break;
    }
  }
  // qlcc's own PID, in every table: what a plain tuned PID reaches on the
  // same runs, beside the design.
  const bool has_pid = std::any_of(problem.spec.baselines.begin(), problem.spec.baselines.end(), [](const auto& b) {
    return b.kind == BaselineSpec::Kind::kArchitecture && b.architecture == Architecture::kPid;
  });
  if (!has_pid) {
    BaselineSpec pid;
    pid.kind = BaselineSpec::Kind::kArchitecture;
    pid.architecture = Architecture::kPid;
    pid.name = "qlcc PID";
    pid.note = "always measured";
    rows.push_back(MeasureArchitecture(problem, pid, main));
  }
  return rows;
}

}  // namespace qlcc::design
