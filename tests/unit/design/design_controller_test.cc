#include "compiler/design/design_controller.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/spec/uncertain_plants.h"
#include "compiler/verify/verify_design.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

// Every spec met in the simulated saturated sampled loop (compiler/verify),
// for both step signs, with the effort strictly inside the limits (margin 10 %).
void ExpectMeetsEverySpecInsideTheLimits(const DesignResult& r, double margin) {
  ASSERT_TRUE(r.feasible) << r.reason;
  ASSERT_TRUE(r.verification.has_value());
  const verify::Verification& v = *r.verification;
  ASSERT_EQ(v.runs.size(), 2u);
  EXPECT_LT(v.runs[0].step * v.runs[1].step, 0.0);  // non-zero steps of opposite signs
  for (const verify::StepRun& run : v.runs) {
    EXPECT_TRUE(run.meets_specs) << "step " << run.step;
    EXPECT_EQ(run.effort.saturated_fraction, 0.0);
    EXPECT_LE(run.effort.limit_usage, 1.0 - margin + 1e-12);
    EXPECT_LE(run.response.overshoot_pct, 5.0);
    EXPECT_LE(run.response.settling_time_s, 0.15);
    EXPECT_LE(run.response.steady_state_error, 0.01);
  }
  ASSERT_TRUE(r.quasilinear.has_value());
  EXPECT_GE(r.quasilinear->principal.N, 0.99);
}

TEST(DesignController, MaglevServoMeetsTheSpecsWithoutSaturating) {
  const DesignResult r = DesignController(testing::MaglevProblem(Architecture::kServo));
  ExpectMeetsEverySpecInsideTheLimits(r, 0.1);
  EXPECT_EQ(r.limiting_constraint, "effort");
  ASSERT_TRUE(r.servo() != nullptr);
  EXPECT_EQ(r.architecture, Architecture::kServo);
}

TEST(DesignController, MaglevAdrcMeetsTheSpecsWithoutSaturating) {
  const DesignResult r = DesignController(testing::MaglevProblem(Architecture::kAdrc));
  ExpectMeetsEverySpecInsideTheLimits(r, 0.1);
  ASSERT_TRUE(r.adrc() != nullptr);
  EXPECT_DOUBLE_EQ(r.adrc()->b0, -3473120.0);
  EXPECT_TRUE(r.adrc()->stable);
  // The initial kick of u is Dr r = k1 r / b0 = wc^3 r / b0: the effort bound
  // |wc^3 * 2 / b0| <= 0.9 * 1.2 caps wc (the search is limited by effort).
  EXPECT_LE(std::pow(r.adrc()->wc, 3) * 2.0 / 3473120.0, 0.9 * 1.2 + 1e-9);
}

// The worst settling time of the design's own verification.
double WorstSettlingOf(const DesignResult& r) {
  double ts = 0.0;
  for (const verify::StepRun& run : r.verification->runs) ts = std::max(ts, run.response.settling_time_s);
  return ts;
}

// A lightly damped plant 100/(s^2 + s + 100), steps of 0.5 within +-1,
// settling 1 s: the quasilinear proxy with sigma = the largest step (N about
// 0.8 near the fastest designs) would veto designs the saturated loop
// handles inside the limits; the simulated loop judges, and a design meets.
TEST(DesignController, LightlyDampedPlantMeetsTheSpecsInsideTheLimits) {
  const auto g =
      lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 100.0), (Eigen::VectorXd(3) << 1, 1, 100).finished());
  const DesignResult r = DesignController(testing::MakeProblem(g, {-1, 1}, 0.5, 5.0, 1.0, 0.002, Architecture::kServo));
  ASSERT_TRUE(r.feasible) << r.reason;
  for (const verify::StepRun& run : r.verification->runs) {
    EXPECT_LE(run.response.settling_time_s, 1.0);
    EXPECT_LE(run.response.overshoot_pct, 5.0);
    EXPECT_LE(run.effort.limit_usage, 0.9 + 1e-12);
  }
}

// A right-half-plane zero, (1 - s)/((s + 1)(s + 2)), limits +-2, step 0.5,
// settling 6 s: the specs' own pole shape misses at every scale (overshoot
// against settling), a better damped shape meets.
TEST(DesignController, NonMinimumPhasePlantMeetsWithABetterDampedShape) {
  const auto g =
      lti::MakeTransferFunction((Eigen::VectorXd(2) << -1, 1).finished(), (Eigen::VectorXd(3) << 1, 3, 2).finished());
  const DesignResult r = DesignController(testing::MakeProblem(g, {-2, 2}, 0.5, 5.0, 6.0, 0.01, Architecture::kServo));
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_LE(WorstSettlingOf(r), 6.0);
  EXPECT_NE(r.limiting_constraint.find("pole shape"), std::string::npos) << r.limiting_constraint;
}

// Tightening a spec down to what the looser design already achieved never
// turns it into "not found": the search finds the fastest design whatever
// the bound. Both architectures, on the maglev (settling 0.15 s) and the
// lightly damped plant (settling 1 s).
TEST(DesignController, TighteningASpecTheDesignAlreadyMeetsStillMeets) {
  const auto resonant =
      lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 100.0), (Eigen::VectorXd(3) << 1, 1, 100).finished());
  const std::vector<Problem> problems = {
      testing::MaglevProblem(Architecture::kServo), testing::MaglevProblem(Architecture::kAdrc),
      testing::MakeProblem(resonant, {-1, 1}, 0.5, 5.0, 1.0, 0.002, Architecture::kServo)};
  for (const Problem& loose : problems) {
    const DesignResult a = DesignController(loose);
    ASSERT_TRUE(a.feasible) << a.reason;
    Problem tight = loose;
    // 3 % above what the loose design reached: the search keeps 2 % slack.
    tight.spec.specs.settling_time_s = 1.03 * WorstSettlingOf(a);
    ASSERT_LT(*tight.spec.specs.settling_time_s, *loose.spec.specs.settling_time_s);
    const DesignResult b = DesignController(tight);
    EXPECT_TRUE(b.feasible) << ArchitectureKeyword(loose.spec.controller.architecture) << ": " << b.reason;
  }
}

// The seed's problem as stated (metres, unit step, |u| <= 18): infeasible;
// the largest trackable step is 18 P0 with P0 = 3473.12 / 208362.7 (section 8).
TEST(DesignController, SeedProblemIsInfeasibleWithLargestStep) {
  const auto g = lti::MakeTransferFunction(
      Eigen::VectorXd::Constant(1, -3473.12),
      (Eigen::VectorXd(4) << 1, 212.615, -980, -208362.7).finished());
  const Problem p = testing::MakeProblem(g, {-18, 18}, 1.0, 5.0, 0.4, 0.0002, Architecture::kServo);
  const DesignResult r = DesignController(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.existence.exists);
  const double P0 = 3473.12 / 208362.7;
  EXPECT_NEAR(r.existence.exact_tracking_max, 18.0 * P0, 1e-12);
  EXPECT_NEAR(r.existence.exact_tracking_max, 0.300, 5e-4);
  // With the 1 % steady-state error allowance of the test's specs: hi P0 / (1 - 0.01).
  EXPECT_NEAR(r.existence.largest_positive_step, 18.0 * P0 / 0.99, 1e-12);
  EXPECT_TRUE(r.diagnostics.HasErrors());
  EXPECT_NE(r.reason.find("largest trackable"), std::string::npos);
}

// Section 3's existence condition with a steady-state error allowance, on
// the seed's example 5.1.3: G_P = 116/((s^2+20s+116)(0.02s+1)), P0 = 1,
// limits +-1.5, e_ss* = 0.025. Closed form: r0* <= hi P0 / (1 - e_ss*) =
// 1.5 / 0.975 = 1.5384615...; the step 1.5 (= hi P0, outside the exact
// domain's open interval) exists. Just inside and just outside the bound.
TEST(CheckStepExistence, SteadyStateErrorAllowanceOnTheBoundary) {
  const auto g = lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 116.0),
                                           (Eigen::VectorXd(4) << 0.02, 1.4, 22.32, 116).finished());
  Problem p = testing::MakeProblem(g, {-1.5, 1.5}, 1.5, 5.0, 1.0, 0.001, Architecture::kTf);
  p.spec.specs.steady_state_error = 0.025;
  const double bound = 1.5 * 1.0 / (1.0 - 0.025);
  const StepExistence at_hi_p0 = CheckStepExistence(p);
  EXPECT_TRUE(at_hi_p0.exists) << at_hi_p0.reason;
  EXPECT_NEAR(at_hi_p0.largest_positive_step, bound, 1e-12);
  EXPECT_NEAR(at_hi_p0.largest_positive_step, 1.538, 5e-4);  // qlc-theory.md section 3's value
  EXPECT_NEAR(at_hi_p0.largest_negative_step, -bound, 1e-12);
  EXPECT_EQ(at_hi_p0.steady_state_error, 0.025);
  // The exact-tracking domain is hi P0.
  EXPECT_NEAR(at_hi_p0.exact_tracking_max, 1.5, 1e-12);

  p.spec.reference.step_max = bound * (1.0 - 1e-9);
  EXPECT_TRUE(CheckStepExistence(p).exists);
  p.spec.reference.step_max = bound * (1.0 + 1e-9);
  const StepExistence beyond = CheckStepExistence(p);
  EXPECT_FALSE(beyond.exists);
  EXPECT_NE(beyond.reason.find("largest trackable steps are 1.53846"), std::string::npos) << beyond.reason;

  // A negative step only beyond its mirror bound lo P0 / (1 - e_ss*).
  p.spec.reference.step_max = 1.0;
  p.spec.reference.step_min = -bound * (1.0 - 1e-9);
  EXPECT_TRUE(CheckStepExistence(p).exists);
  p.spec.reference.step_min = -bound * (1.0 + 1e-9);
  EXPECT_FALSE(CheckStepExistence(p).exists);

  // Without a steady-state spec the condition is e_ss* = 0: r0 <= hi P0.
  p.spec.specs.steady_state_error.reset();
  p.spec.reference.step_min.reset();
  p.spec.reference.step_max = 1.5 * (1.0 - 1e-9);
  EXPECT_TRUE(CheckStepExistence(p).exists);
  p.spec.reference.step_max = 1.5 * (1.0 + 1e-9);
  EXPECT_FALSE(CheckStepExistence(p).exists);
}

// A free integrator, G = 10/(s (s + 10)), symmetric limits.
TEST(DesignController, FreeIntegratorServo) {
  const auto g = lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 10.0),
                                           (Eigen::VectorXd(3) << 1, 10, 0).finished());
  const Problem p = testing::MakeProblem(g, {-1, 1}, 0.3, 5.0, 3.0, 0.01, Architecture::kServo);
  const DesignResult r = DesignController(p);
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_TRUE(std::isinf(r.existence.largest_positive_step));
  for (const auto& run : r.verification->runs) EXPECT_LE(run.effort.limit_usage, 0.9 + 1e-12);
}

// Intent "boost" (qlc-theory.md section 6): saturation accepted, gains
// boosted by 1/N, the pole scale searched for the fastest servo whose
// simulated saturated loop meets every spec. G = 10/(s (s + 10)), limits +-1,
// unit steps: far beyond what the inactive intent allows (0.3 above).
TEST(DesignController, BoostIntentSearchesTheFastestSimulatedServo) {
  const auto g = lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 10.0),
                                           (Eigen::VectorXd(3) << 1, 10, 0).finished());
  Problem p = testing::MakeProblem(g, {-1, 1}, 1.0, 5.0, 3.0, 0.01, Architecture::kServo);
  p.spec.controller.intent = Intent::kBoost;
  const DesignResult r = DesignController(p);
  ASSERT_TRUE(r.feasible) << r.reason;
  ASSERT_TRUE(r.verification.has_value());
  EXPECT_TRUE(r.verification->meets_specs);
  EXPECT_FALSE(r.verification->require_unsaturated);
  // Saturation is really accepted: the actuator saturates in the runs.
  double saturated = 0.0;
  for (const auto& run : r.verification->runs) saturated = std::max(saturated, run.effort.saturated_fraction);
  EXPECT_GT(saturated, 0.0);
  // The boost is the fixed point b = 1/N of the boosted loop's quasilinear solution.
  ASSERT_TRUE(r.quasilinear.has_value());
  EXPECT_GT(r.gain_boost, 1.0);
  EXPECT_NEAR(r.gain_boost * r.quasilinear->principal.N, 1.0, 1e-6);
  // A search ran (several simulated evaluations) and says what stopped it.
  EXPECT_GT(r.evaluations, 2);
  EXPECT_FALSE(r.limiting_constraint.empty());
  EXPECT_NE(r.limiting_constraint.find("boost"), std::string::npos) << r.limiting_constraint;
}

// Non-minimum phase, G = (2 - s)/((s + 1)(s + 3)), asymmetric limits [-1.5, 3].
// (With [-0.5, 1.5] the quasilinear criterion N >= 0.99 fails at every speed:
// sigma_u >= sigma_r / P0 = 0.3 at low frequency while N >= 0.99 needs
// sigma_u <~ 0.5 / 2.58.)
TEST(DesignController, NonMinimumPhaseServoWithAsymmetricLimits) {
  const auto g = lti::MakeTransferFunction((Eigen::VectorXd(2) << -1, 2).finished(),
                                           (Eigen::VectorXd(3) << 1, 4, 3).finished());
  // Steps +-0.2 need u_ss = +-0.3 (P0 = 2/3).
  Problem p = testing::MakeProblem(g, {-1.5, 3.0}, 0.2, 10.0, 6.0, 0.01, Architecture::kServo);
  const DesignResult r = DesignController(p);
  ASSERT_TRUE(r.feasible) << r.reason;
  for (const auto& run : r.verification->runs) {
    EXPECT_EQ(run.effort.saturated_fraction, 0.0);
    EXPECT_LE(run.effort.limit_usage, 0.9 + 1e-12);
  }
  // The step that needs u_ss = r0/P0 outside [-1.5, 3] is refused (P0 = 2/3).
  p.spec.reference.step_max = 1.2;  // -1.2 needs u = -1.8 < -1.5
  const DesignResult bad = DesignController(p);
  EXPECT_FALSE(bad.existence.exists);
  EXPECT_NEAR(bad.existence.exact_tracking_min, -1.5 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(bad.existence.exact_tracking_max, 3.0 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(bad.existence.largest_negative_step, -1.5 * 2.0 / 3.0 / 0.99, 1e-12);
}

TEST(DesignController, TfArchitectureNeedsAControllerTf) {
  // The tf design itself is tested in tf_gain_design_test.cc.
  Problem p = testing::MaglevProblem(Architecture::kTf);
  const DesignResult r = DesignController(p);
  EXPECT_FALSE(r.feasible);
  ASSERT_FALSE(r.diagnostics.items().empty());
  EXPECT_EQ(r.diagnostics.items().front().code, "missing");
  EXPECT_EQ(r.diagnostics.items().front().pointer, "/controller/tf");
}

// plant.uncertainty: the motor 10 / (s (0.1 s + 1)) with ADRC, |u| <= 12, a
// unit step, 5 % and 0.5 s. The nominal design is pushed until its effort
// reaches the margin; on the plant with 0.3 of the gain the same controller
// (its ESO's b0 now 3.3 times the plant's) overshoots by more than 10 %.
// Designed for k in [0.3, 3], the search slows down until every plant of the
// range meets every spec.
TEST(DesignController, GainUncertaintyIsDesignedForAtEveryPlantOfTheRange) {
  const lti::TransferFunction motor =
      lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 10.0), (Eigen::VectorXd(3) << 0.1, 1, 0).finished());
  Problem nominal = testing::MakeProblem(motor, {-12, 12}, 1.0, 5.0, 0.5, 0.001, Architecture::kAdrc);
  const DesignResult n = DesignController(nominal);
  ASSERT_TRUE(n.feasible) << n.reason;
  EXPECT_TRUE(n.uncertain_plants.empty());
  const Problem weak = ScaledPlant(nominal, 0.3);
  const verify::Verification on_weak = verify::VerifyDesign(
      weak.plant_ss, *n.controller, n.existence.steps, nominal.spec.specs, verify::VerifyOptionsForSpec(nominal.spec));
  EXPECT_FALSE(on_weak.meets_specs);
  double overshoot = 0.0;
  for (const verify::StepRun& run : on_weak.runs) overshoot = std::max(overshoot, run.response.overshoot_pct);
  EXPECT_GT(overshoot, 10.0);

  Problem robust = nominal;
  robust.spec.plant.gain_range = std::make_pair(0.3, 3.0);
  const DesignResult r = DesignController(robust);
  ASSERT_TRUE(r.feasible) << r.reason;
  ASSERT_EQ(r.uncertain_plants.size(), 2u + kGainSamples);
  EXPECT_EQ(r.uncertain_plants[0].gain, 0.3);
  EXPECT_EQ(r.uncertain_plants[1].gain, 3.0);
  for (const verify::PlantVerification& p : r.uncertain_plants) {
    EXPECT_TRUE(p.verification.meets_specs) << p.gain;
    EXPECT_GT(p.gain, 0.3 - 1e-15);
    EXPECT_LT(p.gain, 3.0 + 1e-15);
  }
  EXPECT_LT(r.speed, n.speed);  // slower than the nominal design
  // Its verification at k = 0.3, repeated here from the scaled plant.
  const verify::Verification again = verify::VerifyDesign(weak.plant_ss, *r.controller, r.existence.steps,
                                                          robust.spec.specs, verify::VerifyOptionsForSpec(robust.spec));
  EXPECT_TRUE(again.meets_specs);
  EXPECT_LE(verify::PeakLimitUsage(again), 0.9);
}

// A range whose weaker corner cannot hold the steps: no controller exists,
// at the range.
TEST(DesignController, GainRangeCornerThatCannotTrackTheStepsIsInfeasible) {
  // 1 / (s + 1), |u| <= 1, steps of 0.9: at k = 0.8 the largest step is 0.8.
  const lti::TransferFunction lag =
      lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 1.0), (Eigen::VectorXd(2) << 1, 1).finished());
  Problem p = testing::MakeProblem(lag, {-1, 1}, 0.9, 5.0, 1.0, 0.01, Architecture::kServo);
  p.spec.specs.steady_state_error.reset();
  p.spec.plant.gain_range = std::make_pair(0.8, 1.2);
  const DesignResult r = DesignController(p);
  EXPECT_FALSE(r.existence.exists);
  EXPECT_EQ(r.failure, DesignFailureCode::kInfeasible);
  EXPECT_EQ(r.existence.pointer, "/plant/uncertainty/gain");
}

}  // namespace
}  // namespace qlcc::design
