#include "compiler/design/architecture_search.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::design {
namespace {

// The slower speeds tried when the fastest admissible one misses a spec:
// each 10 % slower than the last.
constexpr double kBackOffFactor = 0.9;

}  // namespace

verify::VerifyOptions SearchVerifyOptions(const ControllerSpec& controller) {
  verify::VerifyOptions o = verify::VerifyOptionsForController(controller);
  o.keep_trajectories = false;
  o.simulation.sub_steps = 2;
  o.sampled_loop.frequency_points = 200;
  return o;
}

// Effort inside the limits with the margin, for every run.
bool EffortInside(const verify::Verification& v, double margin) {
  for (const verify::StepRun& run : v.runs) {
    if (run.effort.saturated_fraction > 0.0 || run.effort.limit_usage > 1.0 - margin) return false;
  }
  return true;
}

std::string Failures(const verify::Verification& v) {
  std::string s;
  for (const std::string& f : v.failures) s += (s.empty() ? "" : "; ") + f;
  return s;
}

double WorstSettling(const verify::Verification& v) {
  double ts = 0.0;
  for (const auto& run : v.runs) ts = std::max(ts, run.response.settling_time_s);
  return ts;
}

double MaxPoleModulus(const Eigen::VectorXcd& p) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) m = std::max(m, std::abs(p(i)));
  return m;
}

Evaluated Check(const Problem& problem, const DiscreteController& c,
                const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& ref,
                const std::vector<double>& steps) {
  Evaluated e;
  const ControllerSpec& cs = problem.spec.controller;
  if (!lti::IsSchur(SampledClosedLoop(plant_zoh, c, 1.0).A)) {
    e.candidate = {false, true, Constraint::kStability, ""};
    return e;
  }
  e.ql = SolveSampledQuasilinearGain(plant_zoh, c, ref, problem.plant_dc);
  if (e.ql->principal.N < cs.n_min) {
    e.candidate = {false, true, Constraint::kQuasilinearGain, ""};
    return e;
  }
  const verify::Verification v =
      verify::VerifyDesign(problem.plant_ss, c, steps, problem.spec.specs, SearchVerifyOptions(cs));
  if (!EffortInside(v, cs.effort_margin)) {
    e.candidate = {false, true, Constraint::kEffort, ""};
    return e;
  }
  e.candidate = {true, true, Constraint::kStability, ""};
  return e;
}

void Finish(const Problem& problem, const DiscreteController& c,
            const lti::DiscreteStateSpace& plant_zoh, const std::vector<double>& steps,
            DesignResult* r) {
  r->controller = c;
  r->quasilinear = SolveSampledQuasilinearGain(plant_zoh, c, r->reference_class, problem.plant_dc);
  r->verification = verify::VerifyDesign(problem.plant_ss, c, steps, problem.spec.specs,
                                         verify::VerifyOptionsForController(problem.spec.controller));
  r->feasible = r->verification->meets_specs;
  if (!r->feasible) {
    r->reason = fmt::format(
        "at the fastest speed that keeps the effort inside the limits (limited by {}) the "
        "simulated loop misses the specs: {}; fastest settling time reached inside the limits: "
        "{:.6g} s",
        r->limiting_constraint, Failures(*r->verification), WorstSettling(*r->verification));
  }
}

// When the fastest admissible speed misses a spec (e.g. the overshoot of a
// non-minimum-phase loop grows with speed), slower speeds are tried in
// geometric steps for the fastest one that meets every spec while staying
// admissible. Returns that speed, or nullopt.
std::optional<double> SlowerSpeedMeetingSpecs(
    const Problem& problem, double fastest, double slowest,
    const std::function<DiscreteController(double)>& build,
    const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& ref,
    const std::vector<double>& steps) {
  for (double s = fastest * kBackOffFactor; s >= slowest; s *= kBackOffFactor) {
    try {
      const DiscreteController c = build(s);
      if (!Check(problem, c, plant_zoh, ref, steps).candidate.admissible) continue;
      const verify::Verification v = verify::VerifyDesign(
          problem.plant_ss, c, steps, problem.spec.specs, SearchVerifyOptions(problem.spec.controller));
      if (v.meets_specs) return s;
    } catch (const NumericalError&) {
      continue;
    }
  }
  return std::nullopt;
}

}  // namespace qlcc::design
