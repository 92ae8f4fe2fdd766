#include "compiler/design/seed_comparison.h"

#include <algorithm>
#include <cmath>

#include "compiler/design/adrc_design.h"
#include "compiler/design/design_controller.h"
#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {
namespace {

ComparisonRow Measure(const std::string& name, const std::string& note, const Problem& problem,
                      const DiscreteController& c) {
  ComparisonRow row;
  row.name = name;
  row.note = note;
  verify::VerifyOptions o;
  o.require_unsaturated = false;  // measure, do not judge the effort
  o.keep_trajectories = false;
  // Long enough for the seed controller's slow zero at s = -1.705 (time
  // constant ~0.6 s) to settle, so its steady-state error is not a transient.
  o.duration_s = std::max(5.0, 20.0 * problem.spec.specs.settling_time_s.value_or(0.2));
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
  // Rest: e = 0, x = Ad x, Cc x = u0: x along the null vector of I - Ad.
  const Eigen::MatrixXd I_A = Eigen::MatrixXd::Identity(d.order(), d.order()) - d.A;
  const Eigen::MatrixXd null = lti::FullPivLuKernel(I_A);
  c.init_per_y = Eigen::VectorXd::Zero(d.order());
  if (null.cols() >= 1 && std::abs((c.Cc * null.col(0))(0)) > 0.0) {
    c.init_per_y = null.col(0) * (rest_u_per_y / (c.Cc * null.col(0))(0));
  }
  for (int i = 0; i < d.order(); ++i) c.state_names.push_back("x" + std::to_string(i + 1));
  return c;
}

}  // namespace

std::vector<ComparisonRow> CompareWithSeed(const Problem& problem,
                                           const SeedComparisonOptions& options) {
  std::vector<ComparisonRow> rows;
  const double T = problem.spec.implementation->sample_time_s;
  const double rest_u = problem.plant_dc.infinite ? 0.0 : 1.0 / problem.plant_dc.value;

  // Seed loop shaping (its equation 2.32).
  const lti::Polynomial num = lti::PolyScale(
      lti::PolyMultiply((Eigen::VectorXd(2) << 1, 1.705).finished(),
                        (Eigen::VectorXd(2) << 1, 5.15).finished()),
      -1.086e5 * options.gain_scale);
  const lti::Polynomial den = (Eigen::VectorXd(3) << 1, 7821, 0).finished();
  rows.push_back(Measure("seed loop shaping", "G_C of the seed's eq. 2.32, Tustin, no anti-windup",
                         problem,
                         UnityFeedbackController(lti::MakeTransferFunction(num, den), T,
                                                 problem.spec.saturation, rest_u)));

  // Saturation-unaware ADRC with the seed's b0.
  {
    const DominantPair pair = DominantPairFromSpecs(problem.spec.specs);
    AdrcOptions o;
    o.b0 = options.seed_b0;
    o.observer_bandwidth_ratio = 5.0;
    o.max_observer_bandwidth_ratio = 5.0;
    ComparisonRow row;
    try {
      const AdrcDesign a = DesignAdrc(problem.plant_tf, problem.plant_ss, T,
                                      problem.spec.saturation, pair.wn, o);
      row = Measure("seed ADRC, b0 = 1", "b0 = 1 per metre, wc = wn, wo = 5 wc", problem,
                    a.controller);
    } catch (const NumericalError& e) {
      row.name = "seed ADRC, b0 = 1";
      row.note = std::string("b0 = 1 per metre, wc = wn, wo = 5 wc: ") + e.what();
      row.stable = false;
    }
    rows.push_back(row);
  }

  for (Architecture arch : {Architecture::kServo, Architecture::kAdrc}) {
    Problem p = problem;
    p.spec.controller.architecture = arch;
    const DesignResult r = DesignController(p);
    const std::string name = arch == Architecture::kServo ? "qlcc servo" : "qlcc ADRC";
    if (!r.controller) {
      ComparisonRow row;
      row.name = name;
      row.note = r.reason;
      row.stable = false;
      rows.push_back(row);
      continue;
    }
    rows.push_back(Measure(name, "limited by " + r.limiting_constraint, p, *r.controller));
  }
  return rows;
}

nlohmann::json ToJson(const std::vector<ComparisonRow>& rows) {
  auto num = [](double x) -> nlohmann::json {
    if (!std::isfinite(x)) return nullptr;
    return x;
  };
  nlohmann::json a = nlohmann::json::array();
  for (const ComparisonRow& r : rows) {
    a.push_back({{"name", r.name},
                 {"note", r.note},
                 {"stable", r.stable},
                 {"overshoot_pct", r.stable ? num(r.overshoot_pct) : nullptr},
                 {"settling_time_s", r.stable ? num(r.settling_time_s) : nullptr},
                 {"rise_time_s", r.stable ? num(r.rise_time_s) : nullptr},
                 {"steady_state_error", r.stable ? num(r.steady_state_error) : nullptr},
                 {"max_abs_u", r.stable ? num(r.max_abs_u) : nullptr},
                 {"saturated_fraction", r.stable ? num(r.saturated_fraction) : nullptr},
                 {"meets_specs", r.meets_specs}});
  }
  return a;
}

}  // namespace qlcc::design
