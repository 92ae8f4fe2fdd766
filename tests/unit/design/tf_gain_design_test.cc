#include "compiler/design/tf_gain_design.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/design/design_controller.h"
#include "compiler/design/prefilter.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/qlc/adjoint_bandwidth.h"
#include "compiler/spec/parse_spec.h"
#include "compiler/spec/problem.h"
#include "tests/unit/transfer_function_literal.h"

namespace qlcc::design {
namespace {

// Seed chapter 5, example 1 (E5.1): G_P = 1/(s^2 + 0.4 s + 1), OS <= 5 %,
// ts <= 1 s, e_ss <= 1 %, unit steps of both signs. The controller structure
// is the seed's (5.2), (22 s + 200)/(0.01 s + 1); its (5.12) prints 0.1 s + 1,
// which has no admissible K (test below).
const lti::TransferFunction kPlant1 = Tf({1}, {1, 0.4, 1});
const lti::TransferFunction kLead1 = Tf({22, 200}, {0.01, 1});
// Example 2 (E5.13): G_P = 116/((s^2 + 20 s + 116)(0.02 s + 1)), e_ss <= 2.5 %.
const lti::TransferFunction kPlant2 = Tf({116}, {0.02, 1.4, 22.32, 116});
const lti::TransferFunction kLead2 = Tf({1, 30}, {0.01, 1});
// A structure for example 2 that has admissible gains: PI action with the
// plant's complex pair cancelled, K (s^2 + 20 s + 116) / (s (s + 30)).
const lti::TransferFunction kCancel2 = Tf({1, 20, 116}, {1, 30, 0});

PerformanceSpecs Specs(double e_ss) {
  PerformanceSpecs s;
  s.overshoot_pct = 5.0;
  s.settling_time_s = 1.0;
  s.steady_state_error = e_ss;
  return s;
}

TfGainDesignOptions Options(bool saturation_accepted) {
  TfGainDesignOptions o;
  o.points_per_decade = 6;
  o.verify.require_unsaturated = !saturation_accepted;
  o.verify.effort_margin = saturation_accepted ? 0.0 : 0.1;
  return o;
}

const TfGainConstraint& ConstraintNamed(const TfGainDesign& d, const std::string& name) {
  for (const TfGainConstraint& c : d.constraints)
    if (c.name() == std::string(name)) return c;
  ADD_FAILURE() << "no constraint " << name;
  return d.constraints.front();
}

bool InAny(const std::vector<KInterval>& v, double k) {
  for (const KInterval& i : v)
    if (i.contains(k)) return true;
  return false;
}

// What every feasible design must show: K admissible, its S-poles in the
// region, N in (0, 1], every simulated run meeting every spec.
void ExpectSoundDesign(const TfGainDesign& d) {
  ASSERT_TRUE(d.feasible) << d.reason;
  EXPECT_TRUE(InAny(d.admissible, d.K)) << d.K << " not in " << FormatIntervals(d.admissible);
  for (const TfGainConstraint& c : d.constraints) EXPECT_TRUE(c.holds_at(d.K)) << c.name();
  ASSERT_GT(d.s_poles.size(), 0);
  for (Eigen::Index i = 0; i < d.s_poles.size(); ++i) {
    EXPECT_TRUE(d.region.contains(d.s_poles(i))) << d.s_poles(i);
  }
  EXPECT_GT(d.N, 0.0);
  EXPECT_LE(d.N, 1.0);
  EXPECT_NEAR(d.effective_gain, d.K * d.N, 1e-12 * d.effective_gain);
  ASSERT_TRUE(d.verification.has_value());
  EXPECT_TRUE(d.verification->meets_specs);
  EXPECT_EQ(d.verification->runs.size(), 2u);
  for (const verify::StepRun& run : d.verification->runs) {
    EXPECT_TRUE(run.meets_specs);
    EXPECT_LE(run.response.overshoot_pct, 5.0);
    EXPECT_LE(run.response.settling_time_s, 1.0);
  }
  EXPECT_LT(d.max_pole_modulus, 1.0);
}

TEST(NormalizedSettlingTime, IsTheLastExitFromTheBand) {
  for (double zeta : {0.3, 0.69, 0.9, 1.0}) {
    const double ts = NormalizedSettlingTime(zeta);
    EXPECT_NEAR(std::abs(qlc::SecondOrderStep(zeta, 1.0, ts) - 1.0), 0.02, 1e-9) << zeta;
    // Inside the band afterwards (fine scan), outside just before.
    for (double t = ts + 1e-3; t < ts + 40.0; t += 1e-3) {
      ASSERT_LE(std::abs(qlc::SecondOrderStep(zeta, 1.0, t) - 1.0), 0.02 + 1e-12) << zeta << " " << t;
    }
    EXPECT_GT(std::abs(qlc::SecondOrderStep(zeta, 1.0, ts - 1e-6) - 1.0), 0.02);
  }
}

TEST(DesignPrefilter, OwnStepUsesTheSpecFraction) {
  const Prefilter p = DesignPrefilter(Specs(0.01));
  EXPECT_NEAR(p.overshoot_pct, 4.0, 1e-9);  // 0.8 x 5 %
  EXPECT_NEAR(p.settling_time_s, 0.8, 1e-9);  // 0.8 x 1 s, exact 2 % settling
  EXPECT_EQ(p.binding, "settling_time");
  EXPECT_NEAR(p.tf.den(1), 2.0 * p.zeta * p.wn, 1e-12);
  EXPECT_NEAR(p.omega_a, qlc::AdjointBandwidthOf(p.zeta, p.wn), 1e-12);
  PerformanceSpecs none;
  EXPECT_THROW(DesignPrefilter(none), NumericalError);
}

TEST(IntersectIntervals, SortedDisjointLists) {
  const std::vector<KInterval> a = {{1, 3}, {5, 8}}, b = {{2, 6}, {7, 9}};
  const std::vector<KInterval> c = IntersectIntervals(a, b);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].lower, 2);
  EXPECT_EQ(c[0].upper, 3);
  EXPECT_EQ(c[1].lower, 5);
  EXPECT_EQ(c[1].upper, 6);
  EXPECT_EQ(c[2].lower, 7);
  EXPECT_EQ(c[2].upper, 8);
  EXPECT_EQ(FormatIntervals({}), "none");
}

TEST(DesignTfGain, SeedExample1Alpha25) {
  const TfGainDesign d =
      DesignTfGain(kPlant1, kLead1, {-25, 25}, {1.0, -1.0}, Specs(0.01), 0.001, Options(true));
  ExpectSoundDesign(d);
  // The analysis prototype is the seed's (5.11) up to rounding: Omega_a = 3.8.
  EXPECT_NEAR(d.prototype.omega_a, 3.8, 0.05);
  EXPECT_NEAR(d.reference_class.sigma, 1.0, 0.0);
  // Steady state: 1/(1 + 200 K) <= 0.01  <=>  K >= 99/200 (closed form).
  const TfGainConstraint& ss = ConstraintNamed(d, "steady_state_error");
  ASSERT_FALSE(ss.intervals.empty());
  EXPECT_NEAR(ss.intervals.front().lower, 99.0 / 200.0, 1e-6);
  // The continuous loop is stable for every K (Routh: 1.004 (1.4 + 22 K) >
  // 0.01 (1 + 200 K)), so the stability bound is the sampling's: the sampled
  // loop's largest pole modulus crosses 1 there.
  const KInterval st = ConstraintNamed(d, "stability").intervals.front();
  ASSERT_LT(st.upper, d.k_max);
  const lti::Polynomial cl = lti::PolyAdd(
      lti::PolyMultiply(kPlant1.den, kLead1.den),
      lti::PolyScale(lti::PolyMultiply(kPlant1.num, kLead1.num), 2.0 * st.upper));
  EXPECT_LT(lti::PolyRoots(cl).real().maxCoeff(), 0.0);
  EXPECT_TRUE(ConstraintNamed(d, "truncation").holds_at(d.K));
  // The seed's choice K = 1 lies in the admissible domain it describes.
  EXPECT_TRUE(ConstraintNamed(d, "admissible_region").holds_at(1.0));
  // Saturation is accepted here (the unsaturated case is the next test).
  EXPECT_GT(d.verification->runs[0].effort.limit_usage, 1.0);
  // The termination gain is beyond the admissible effective gains.
  EXPECT_GT(d.termination_gain, d.effective_gain);
}

TEST(DesignTfGain, SeedExample1UnsaturatedIsInfeasible) {
  // Keeping u inside the limits (intent "inactive") needs a K below the 0.495
  // that the 1 % steady-state error needs: no admissible K, and the reason says so.
  const TfGainDesign d =
      DesignTfGain(kPlant1, kLead1, {-25, 25}, {1.0, -1.0}, Specs(0.01), 0.001, Options(false));
  EXPECT_FALSE(d.feasible);
  EXPECT_TRUE(d.admissible.empty());
  // The closest gain is simulated and reported, never claimed: it violates
  // a constraint and its simulation is not a met design.
  ASSERT_TRUE(d.closest.has_value());
  ASSERT_TRUE(d.verification.has_value());
  EXPECT_FALSE(d.closest->violated.empty());
  EXPECT_NE(d.reason.find("closest gain K ="), std::string::npos) << d.reason;
  const TfGainConstraint& effort = ConstraintNamed(d, "effort");
  ASSERT_FALSE(effort.intervals.empty());
  EXPECT_LT(effort.intervals.back().upper, 99.0 / 200.0);
  EXPECT_NE(d.reason.find("no K in"), std::string::npos) << d.reason;
  EXPECT_NE(d.reason.find("effort"), std::string::npos) << d.reason;
}

TEST(DesignTfGain, SeedExample1SmallLimitsTerminateTheLocus) {
  // alpha = 10 and 5: the S-root locus ends (K N(K) -> K_e*) before its poles
  // reach the admissible region (the seed: "the S-root locus ends before
  // arriving the permissible area").
  for (double alpha : {10.0, 5.0}) {
    const TfGainDesign d = DesignTfGain(kPlant1, kLead1, {-alpha, alpha}, {1.0, -1.0}, Specs(0.01),
                                        0.001, Options(true));
    EXPECT_FALSE(d.feasible) << alpha;
    EXPECT_TRUE(ConstraintNamed(d, "admissible_region").intervals.empty()) << alpha;
    ASSERT_TRUE(std::isfinite(d.termination_gain)) << alpha;
    // Property of the termination: on the grid, K N(K) approaches K_e* from below.
    double largest = 0.0;
    for (const SLocusPoint& p : d.locus) largest = std::max(largest, p.effective_gain);
    EXPECT_LE(largest, d.termination_gain * (1.0 + 1e-6)) << alpha;
    EXPECT_GT(largest, 0.95 * d.termination_gain) << alpha;
    EXPECT_NE(d.reason.find("terminates"), std::string::npos) << d.reason;
    EXPECT_NE(d.reason.find("admissible_region"), std::string::npos) << d.reason;
  }
}

// Step 6 of tf_gain_design.h at alpha = 10: no K is admissible, the closest
// gain is the stable one whose simulated loop misses the specs least.
TEST(DesignTfGain, ClosestGainWhenNothingIsAdmissible) {
  const TfGainDesignOptions o = Options(true);
  const TfGainDesign d =
      DesignTfGain(kPlant1, kLead1, {-10, 10}, {1.0, -1.0}, Specs(0.01), 0.001, o);
  EXPECT_FALSE(d.feasible);
  ASSERT_TRUE(d.admissible.empty());
  ASSERT_TRUE(d.closest.has_value());
  const TfClosestGain& c = *d.closest;
  EXPECT_EQ(d.K, c.K);
  // Off the stability boundary by the choice margin (the range's lower end
  // is the searched range's, not a boundary).
  const KInterval st = ConstraintNamed(d, "stability").intervals.front();
  ASSERT_LT(st.upper, d.k_max);
  EXPECT_LE(c.K, st.upper / o.choice_margin * (1.0 + 1e-12));
  EXPECT_TRUE(ConstraintNamed(d, "stability").holds_at(c.K));
  EXPECT_FALSE(ConstraintNamed(d, "admissible_region").holds_at(c.K));
  // The selection property: no simulated grid point inside the allowed set
  // misses less (the same simulation options, deterministic).
  int compared = 0;
  for (const SLocusPoint& p : d.locus) {
    if (std::isnan(p.spec_miss) || p.K > st.upper / o.choice_margin) continue;
    EXPECT_LE(c.search_miss.worst, p.spec_miss) << "K = " << p.K;
    ++compared;
  }
  EXPECT_GT(compared, 10);
  // The reported figures are the verification's own, and it fails.
  ASSERT_TRUE(d.verification.has_value());
  ASSERT_TRUE(d.realization.has_value());
  EXPECT_FALSE(d.verification->meets_specs);
  const verify::SpecMiss again = verify::MeasureSpecMiss(*d.verification);
  EXPECT_EQ(again.worst, c.miss.worst);
  EXPECT_GT(c.miss.worst, 0.0);
  EXPECT_FALSE(c.simulation_meets_specs);
  EXPECT_EQ(d.K, c.K);
  EXPECT_NE(d.reason.find("closest gain K ="), std::string::npos) << d.reason;
  EXPECT_NE(d.choice.find("misses the specs least"), std::string::npos) << d.choice;
}

TEST(DesignTfGain, TranscribedStructure512HasNoAdmissibleGain) {
  // (22 s + 200)/(0.1 s + 1): two root-locus asymptotes at 90 degrees centred
  // at (-0.2 - 0.2 - 10 + 200/22)/2 = -0.65 > -zeta wn = -4, so the complex
  // S-poles never reach the region, whatever N does.
  const TfGainDesign d = DesignTfGain(kPlant1, Tf({22, 200}, {0.1, 1}), {-25, 25}, {1.0, -1.0},
                                      Specs(0.01), 0.001, Options(true));
  EXPECT_FALSE(d.feasible);
  EXPECT_TRUE(ConstraintNamed(d, "admissible_region").intervals.empty());
  EXPECT_NE(d.reason.find("admissible_region"), std::string::npos) << d.reason;
}

TEST(DesignTfGain, SeedExample2IsInconsistent) {
  // The seed's r0 = 1.5 with K (s + 30)/(0.01 s + 1): e_ss <= 2.5 % needs
  // 1/(1 + 30 K) <= 0.025, K >= 1.3; truncation I0 = 1.5/((1/(30 K) + 1) 1.5)
  // < 0.4 needs K < 1/45; and the loop loses stability before K = 1.3.
  const TfGainDesign d = DesignTfGain(kPlant2, kLead2, {-1.5, 1.5}, {1.5, -1.5}, Specs(0.025),
                                      0.001, Options(true));
  EXPECT_FALSE(d.feasible);
  EXPECT_TRUE(d.admissible.empty());
  EXPECT_NEAR(ConstraintNamed(d, "steady_state_error").intervals.front().lower, 1.3, 1e-6);
  EXPECT_NEAR(ConstraintNamed(d, "truncation").intervals.back().upper, 1.0 / 45.0, 1e-7);
  const double stable_upper = ConstraintNamed(d, "stability").intervals.back().upper;
  EXPECT_LT(stable_upper, 1.3);
  // Independent check: the continuous characteristic polynomial
  // (0.02 s^3 + 1.4 s^2 + 22.32 s + 116)(0.01 s + 1) + 116 K (s + 30) at K = 1.3.
  const double K = 1.3;
  const lti::Polynomial p = lti::PolyAdd(
      lti::PolyMultiply(kPlant2.den, kLead2.den),
      lti::PolyScale(lti::PolyMultiply(kPlant2.num, kLead2.num), K));
  EXPECT_GT(lti::PolyRoots(p).real().maxCoeff(), 0.0);
  EXPECT_NE(d.reason.find("steady_state_error"), std::string::npos) << d.reason;
  // The closest gain stays below stable_upper / 1.25, so its static error
  // 1/(1 + 30 K) (closed form; u_ss = 1.5 / (1/(30 K) + 1) < 1.5 leaves the
  // saturation inactive in steady state) exceeds 2.5 %, and the simulation
  // measures that error.
  ASSERT_TRUE(d.closest.has_value());
  EXPECT_LE(d.closest->K, stable_upper / 1.25 * (1.0 + 1e-12));
  const double static_error = 1.0 / (1.0 + 30.0 * d.closest->K);
  EXPECT_GT(static_error, 0.025);
  ASSERT_TRUE(d.verification.has_value());
  for (const verify::StepRun& run : d.verification->runs) {
    EXPECT_NEAR(run.response.steady_state_error, static_error, 1e-3 * static_error);
  }
}

TEST(DesignTfGain, Example2WithPiCancellation) {
  // r0 = 0.5 keeps I0 <= 0.5/1.5 < 0.4 (an integrator: I0 = r0 / (P0 alpha));
  // intent "inactive": u must stay inside the limits with a 10 % margin.
  const TfGainDesign d = DesignTfGain(kPlant2, kCancel2, {-1.5, 1.5}, {0.5, -0.5}, Specs(0.025),
                                      0.001, Options(false));
  ExpectSoundDesign(d);
  EXPECT_EQ(d.static_error, 0.0);  // integral action
  EXPECT_NEAR(d.truncation_indicator, 0.5 / 1.5, 1e-12);
  for (const verify::StepRun& run : d.verification->runs) {
    EXPECT_EQ(run.effort.saturated_fraction, 0.0);
    EXPECT_LE(run.effort.limit_usage, 0.9);
  }
  // The PI controller winds up: the realization carries the anti-windup.
  EXPECT_NE(d.realization->anti_windup, "none");
  // The choice rule: upper / 1.25 unless within 1.25 of the lower end.
  ASSERT_FALSE(d.admissible.empty());
}

TEST(AnalyzeFixedController, SimulationDecides) {
  // The seed's controller as given (K = 1) with alpha = 25: its S-poles are
  // admissible, but the simulated sampled loop with the pre-filter misses a
  // spec, so the design is reported as failing.
  const TfGainDesign fixed1 = AnalyzeFixedController(kPlant1, kLead1, {-25, 25}, {1.0, -1.0},
                                                     Specs(0.01), 0.001, Options(true));
  EXPECT_FALSE(fixed1.gain_designed);
  EXPECT_EQ(fixed1.K, 1.0);
  ASSERT_TRUE(fixed1.verification.has_value());
  EXPECT_EQ(fixed1.feasible, fixed1.verification->meets_specs);
  EXPECT_FALSE(fixed1.feasible);
  EXPECT_NE(fixed1.reason.find("misses the specs"), std::string::npos) << fixed1.reason;
  // The same structure with the gain the tf design chose passes.
  const TfGainDesign tf =
      DesignTfGain(kPlant1, kLead1, {-25, 25}, {1.0, -1.0}, Specs(0.01), 0.001, Options(true));
  ASSERT_TRUE(tf.feasible);
  const TfGainDesign fixed2 = AnalyzeFixedController(kPlant1, lti::Scale(kLead1, tf.K), {-25, 25},
                                                     {1.0, -1.0}, Specs(0.01), 0.001, Options(true));
  EXPECT_TRUE(fixed2.feasible) << fixed2.reason;
  EXPECT_TRUE(fixed2.notes.empty());
}

TEST(DesignController, DispatchesTheTfArchitecture) {
  // The pipeline entry with a Problem built by hand (as the parser would).
  Problem p;
  p.plant_tf = kPlant2;
  p.plant_ss = lti::ToStateSpace(kPlant2);
  p.plant_dc = lti::ComputeDcGain(kPlant2);
  p.spec.plant.tf = kPlant2;
  p.spec.saturation = {-1.5, 1.5};
  p.spec.reference.kind = Reference::Kind::kStep;
  p.spec.reference.step_max = 0.5;
  p.spec.specs = Specs(0.025);
  p.spec.controller.architecture = Architecture::kTf;
  p.spec.controller.tf = kCancel2;
  ImplementationSpec im;
  im.sample_time_s = 0.001;
  p.spec.implementation = im;
  const DesignResult r = DesignController(p);
  ASSERT_TRUE(r.tf() != nullptr);
  EXPECT_TRUE(r.feasible) << r.reason;
  ASSERT_TRUE(r.controller.has_value());
  EXPECT_EQ(r.controller->architecture, Architecture::kTf);
  ASSERT_TRUE(r.verification.has_value());
  EXPECT_TRUE(r.verification->meets_specs);
  EXPECT_EQ(r.architecture, Architecture::kTf);
  EXPECT_EQ(r.speed, r.tf()->K);
  EXPECT_EQ(r.tf()->constraints.size(), 5u);
}

// The seed examples of the tf and fixed architectures (examples/seed/).
std::optional<Problem> LoadExample(const std::string& name) {
  std::ifstream in(std::string(QLCC_SOURCE_DIR) + "/examples/seed/" + name);
  std::stringstream text;
  text << in.rdbuf();
  const ParseResult parsed = ParseSpec(text.str());
  EXPECT_TRUE(parsed.spec.has_value()) << name << "\n" << Render(name, parsed.diagnostics);
  if (!parsed.spec) return std::nullopt;
  LowerResult lowered = Lower(*parsed.spec);
  EXPECT_TRUE(lowered.problem.has_value()) << name;
  return lowered.problem;
}

TEST(SeedExamples, ParseAndTheFixedOneVerifies) {
  for (const char* name : {"tf-e52-alpha25.json", "tf-e52-alpha10.json", "tf-e52-alpha5.json",
                           "tf-e512-alpha25.json", "tf-e513.json", "tf-e513-pi.json",
                           "fixed-e52-alpha25.json"}) {
    const std::optional<Problem> p = LoadExample(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_TRUE(p->spec.controller.tf.has_value()) << name;
  }
  // fixed-e52-alpha25: 2.5 (22 s + 200)/(0.01 s + 1) inside the gains whose
  // simulation met every spec in SeedExample1Alpha25.
  const std::optional<Problem> p = LoadExample("fixed-e52-alpha25.json");
  ASSERT_TRUE(p.has_value());
  const DesignResult r = DesignController(*p);
  ASSERT_TRUE(r.tf() != nullptr);
  EXPECT_FALSE(r.tf()->gain_designed);
  EXPECT_TRUE(r.feasible) << r.reason;
}

}  // namespace
}  // namespace qlcc::design
