// The loci of a `tf` design for the report (compiler/design/tf_loci.h).
// The design is a hand-built TfGainDesign (only the fields the loci read), on
// the seed's example 5.2 plant G_P = 1/(s^2 + 0.4 s + 1) with its structure
// G_C = (22 s + 200)/(0.01 s + 1) (examples/seed/tf-e52-*.json), so every
// expectation is a closed form or a property:
//  - every point of a classical branch is a root of den + K_e num with a real
//    K_e >= 0 (K_e = -den(s)/num(s)), the branches start at the open-loop poles;
//  - the S-branches lie on the classical locus with K_e inside the effective
//    gains the design's grid reaches;
//  - K0 of the truncation points solves I0(K0) = 0.4 (qlc::AmplitudeTruncationIndicator);
//  - the tracking-error locus: at small K the loop is linear and
//    mu_e = mu_r / (1 + K C0 P0); with C0 = inf it is 0 for every K (qlc-theory.md section 5).
#include "compiler/design/tf_loci.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/qlc/quasilinear_loop.h"
#include "compiler/qlc/quasilinear_gain.h"
#include "compiler/spec/parse_spec.h"
#include "compiler/spec/problem.h"

namespace qlcc::design {
namespace {

Problem MakeProblem(double alpha, const char* controller_num, const char* controller_den) {
  const std::string text = std::string(R"({"qlcc": 1, "name": "t",
    "plant": {"tf": {"num": [1], "den": [1, 0.4, 1]}},
    "actuator": {"saturation": {"min": -)") + std::to_string(alpha) + R"(, "max": )" + std::to_string(alpha) +
                           R"(}},
    "reference": {"step": {"max": 1}},
    "specs": {"overshoot_pct": 5, "settling_time_s": 1, "steady_state_error": 0.01},
    "controller": {"architecture": "tf", "tf": {"num": )" + controller_num + R"(, "den": )" + controller_den +
                           R"(}, "intent": "boost"},
    "implementation": {"sample_time_s": 0.001, "prefix": "t"}})";
  const ParseResult parsed = ParseSpec(text);
  for (const Diagnostic& d : parsed.diagnostics.items()) ADD_FAILURE() << d.pointer << ": " << d.message;
  LowerResult lowered = Lower(*parsed.spec);
  EXPECT_TRUE(lowered.problem.has_value());
  return *lowered.problem;
}

// The fields ComputeTfLoci reads, with a locus grid solved here with the
// same quasilinear solver the design uses.
TfGainDesign MakeDesign(const Problem& p, double k_min, double k_max) {
  TfGainDesign d;
  d.k_min = k_min;
  d.k_max = k_max;
  d.reference_class = {1.0, 0.0, 3.789315801374016};  // sigma_r = |r0|, Omega_a of 34/(s^2+8s+34) (qlc-theory.md section 4)
  d.region = {-4.0, 0.6901067305598217};
  d.termination_gain = std::nan("");
  const qlc::QuasilinearLoop loop =
      qlc::BuildQuasilinearLoop(p.plant_tf, *p.spec.controller.tf, d.reference_class, std::nullopt);
  for (int i = 0; i <= 24; ++i) {
    SLocusPoint pt;
    pt.K = k_min * std::pow(k_max / k_min, i / 24.0);
    try {
      for (const auto& s : qlc::SolveQuasilinearGain(loop, p.spec.saturation, pt.K).solutions) pt.N.push_back(s.N);
    } catch (const NumericalError&) {
    }
    if (!pt.N.empty()) pt.effective_gain = pt.K * pt.N.back();
    d.locus.push_back(pt);
  }
  return d;
}

TEST(TfLoci, ClassicalBranchesAreTheRootLocus) {
  const Problem p = MakeProblem(25, "[22, 200]", "[0.01, 1]");
  const TfGainDesign d = MakeDesign(p, 1e-3, 1e2);
  const TfLoci loci = ComputeTfLoci(p, *p.spec.controller.tf, d);
  const lti::Polynomial den = lti::PolyMultiply(p.spec.controller.tf->den, p.plant_tf.den);
  const lti::Polynomial num = lti::PolyMultiply(p.spec.controller.tf->num, p.plant_tf.num);
  ASSERT_EQ(loci.root_locus.classical_branches.size(), 3u);  // order of den_C den_P
  ASSERT_EQ(loci.root_locus.open_loop_poles.size(), 3u);
  ASSERT_EQ(loci.root_locus.open_loop_zeros.size(), 1u);
  EXPECT_NEAR(loci.root_locus.open_loop_zeros[0].real(), -200.0 / 22.0, 1e-12);
  for (const auto& branch : loci.root_locus.classical_branches) {
    ASSERT_GT(branch.size(), 100u);
    // Starts at an open-loop pole (K_e = 0).
    double nearest = 1e300;
    for (const auto& pole : loci.root_locus.open_loop_poles) nearest = std::min(nearest, std::abs(branch[0] - pole));
    EXPECT_LT(nearest, 1e-9);
    for (std::size_t i = 1; i < branch.size(); ++i) {
      const std::complex<double> ke = -lti::PolyEvaluate(den, branch[i]) / lti::PolyEvaluate(num, branch[i]);
      EXPECT_GT(ke.real(), 0.0);
      EXPECT_LT(std::abs(ke.imag()), 1e-6 * std::abs(ke)) << "point " << branch[i];
    }
  }
  // S-branches: on the classical locus, K_e within the reached effective gains.
  double ke_max = 0.0;
  for (const auto& pt : d.locus) ke_max = std::max(ke_max, pt.effective_gain);
  ASSERT_FALSE(loci.root_locus.s_branches.empty());
  for (const auto& branch : loci.root_locus.s_branches)
    for (const auto& s : branch) {
      const std::complex<double> ke = -lti::PolyEvaluate(den, s) / lti::PolyEvaluate(num, s);
      EXPECT_LE(ke.real(), ke_max * (1 + 1e-6));
    }
  ASSERT_TRUE(loci.root_locus.admissible_region.has_value());
  EXPECT_EQ(loci.root_locus.admissible_region->max_real_part, -4.0);
}

TEST(TfLoci, WhereTheSLocusIsInTheAdmissibleRegion) {
  // alpha = 25: the seed's feasible case, the locus enters the region; every
  // S-pole at the interval's ends lies in it.
  const Problem wide = MakeProblem(25, "[22, 200]", "[0.01, 1]");
  const TfGainDesign d = MakeDesign(wide, 1e-3, 1e2);
  const TfLoci in = ComputeTfLoci(wide, *wide.spec.controller.tf, d);
  ASSERT_FALSE(in.region_effective_gains.empty());
  const lti::Polynomial den = lti::PolyMultiply(wide.spec.controller.tf->den, wide.plant_tf.den);
  const lti::Polynomial num = lti::PolyMultiply(wide.spec.controller.tf->num, wide.plant_tf.num);
  for (const auto& [lo, hi] : in.region_effective_gains) {
    EXPECT_LE(lo, hi);
    EXPECT_LE(hi, in.max_effective_gain);
    for (double g : {lo, hi}) {
      const Eigen::VectorXcd s = lti::PolyRoots(lti::PolyAdd(den, lti::PolyScale(num, g)));
      for (Eigen::Index i = 0; i < s.size(); ++i) EXPECT_TRUE(d.region.contains(s(i))) << g << ": " << s(i);
    }
  }
  // alpha = 10: N(K) shrinks as fast as K grows (the termination gain of the
  // seed's alpha = 10 case is 0.029), the dominant pair never reaches
  // Re s <= -4, and the locus says so.
  const Problem narrow = MakeProblem(10, "[22, 200]", "[0.01, 1]");
  const TfLoci out = ComputeTfLoci(narrow, *narrow.spec.controller.tf, MakeDesign(narrow, 1e-3, 1e2));
  EXPECT_TRUE(out.region_effective_gains.empty());
  EXPECT_GT(out.max_effective_gain, 0.0);
  EXPECT_LT(out.max_effective_gain, 0.03);
}

TEST(TfLoci, TruncationPointSolvesI0EqualsTheLevel) {
  // alpha = 2, sigma_r = 1: |1/(K0 C0) + P0| = 1/(0.4 * 2) gives K0 = 1/(200 * 0.25) = 0.02.
  const Problem p = MakeProblem(2, "[22, 200]", "[0.01, 1]");
  const TfGainDesign d = MakeDesign(p, 1e-3, 1e2);
  const TfLoci loci = ComputeTfLoci(p, *p.spec.controller.tf, d);
  ASSERT_TRUE(loci.truncation_gain.has_value());
  EXPECT_NEAR(*loci.truncation_gain, 0.02, 1e-15);
  const qlc::QuasilinearLoop loop =
      qlc::BuildQuasilinearLoop(p.plant_tf, *p.spec.controller.tf, d.reference_class, std::nullopt);
  EXPECT_NEAR(qlc::AmplitudeTruncationIndicator(loop, p.spec.saturation, *loci.truncation_gain), 0.4, 1e-12);
  EXPECT_EQ(loci.root_locus.truncation_points.size(), 3u);
  // alpha = 25: I0 <= sigma_r / (P0 alpha) = 1 / (1 * 25) = 0.04 < 0.4, no truncation at any K.
  const Problem wide = MakeProblem(25, "[22, 200]", "[0.01, 1]");
  const TfLoci none = ComputeTfLoci(wide, *wide.spec.controller.tf, MakeDesign(wide, 1e-3, 1e2));
  EXPECT_FALSE(none.truncation_gain.has_value());
  EXPECT_NEAR(none.truncation_supremum, 0.04, 1e-15);
  EXPECT_FALSE(none.controller_integrates);
}

TEST(TfLoci, TrackingErrorLocusLinearAtSmallGainDecreasing) {
  const Problem p = MakeProblem(10, "[22, 200]", "[0.01, 1]");
  const TfLoci loci = ComputeTfLoci(p, *p.spec.controller.tf, MakeDesign(p, 1e-4, 1e2));
  ASSERT_TRUE(loci.tracking_error.has_value()) << loci.tracking_error_note;
  const auto& te = *loci.tracking_error;
  ASSERT_GT(te.gain.size(), 20u);
  EXPECT_EQ(te.reference_mean, 1.0);
  EXPECT_EQ(te.permissible_error, 0.01);  // e_ss* r0
  // K = 1e-4: u stays far inside the limits (N = 1 to rounding), the static
  // error of the linear loop mu_r / (1 + K C0 P0) = 1 / 1.02.
  EXPECT_NEAR(te.gain[0], 1e-4, 1e-18);
  EXPECT_NEAR(te.mu_e[0], 1.0 / (1.0 + 1e-4 * 200.0), 1e-6);
  // mu_e(inf) < mu_e(0): a decreasing locus, and
  // inside mu_r - P0 hi <= mu_e <= mu_r - P0 lo (property 3).
  for (std::size_t i = 1; i < te.mu_e.size(); ++i) EXPECT_LE(te.mu_e[i], te.mu_e[i - 1] + 1e-9) << te.gain[i];
  for (double e : te.mu_e) {
    EXPECT_GE(e, 1.0 - 10.0);
    EXPECT_LE(e, 1.0 + 10.0);
  }
}

TEST(TfLoci, TrackingErrorIsZeroWithIntegralAction) {
  // G_C = (s + 1)/s: C0 = inf, mu_e = mu_u / (K C0) = 0 for every K.
  const Problem p = MakeProblem(10, "[1, 1]", "[1, 0]");
  const TfLoci loci = ComputeTfLoci(p, *p.spec.controller.tf, MakeDesign(p, 1e-3, 1e1));
  ASSERT_TRUE(loci.tracking_error.has_value()) << loci.tracking_error_note;
  for (double e : loci.tracking_error->mu_e) EXPECT_EQ(e, 0.0);
  EXPECT_TRUE(loci.controller_integrates);
  EXPECT_FALSE(loci.truncation_gain.has_value());
}

}  // namespace
}  // namespace qlcc::design
