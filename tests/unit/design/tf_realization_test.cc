#include "compiler/design/tf_realization.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "tests/unit/transfer_function_literal.h"

namespace qlcc::design {
namespace {

using Complex = std::complex<double>;

Complex EvaluateZ(const lti::DiscreteStateSpace& d, Complex z) {
  const int n = d.order();
  if (n == 0) return d.D(0, 0);
  const Eigen::MatrixXcd M = z * Eigen::MatrixXcd::Identity(n, n) - d.A.cast<Complex>();
  return (d.C.cast<Complex>() * lti::LuSolve(M, Eigen::VectorXcd(d.B.col(0).cast<Complex>())))(0, 0) + d.D(0, 0);
}

// Output of a discrete state-space model for the input sequence w (x0 = 0).
std::vector<double> RunStateSpace(const lti::DiscreteStateSpace& d, const std::vector<double>& w) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.order());
  std::vector<double> y;
  for (double wk : w) {
    y.push_back((d.C * x)(0) + d.D(0, 0) * wk);
    x = (d.A * x + d.B.col(0) * wk).eval();
  }
  return y;
}

// Output of an SOS cascade (direct form I per section) for the input w.
std::vector<double> RunSos(const SosCascade& sos, const std::vector<double>& w) {
  std::vector<double> s(w.size());
  for (size_t k = 0; k < w.size(); ++k) s[k] = sos.gain * w[k];
  for (const SecondOrderSection& sec : sos.sections) {
    std::vector<double> out(s.size());
    for (size_t k = 0; k < s.size(); ++k) {
      const double x1 = k >= 1 ? s[k - 1] : 0.0, x2 = k >= 2 ? s[k - 2] : 0.0;
      const double y1 = k >= 1 ? out[k - 1] : 0.0, y2 = k >= 2 ? out[k - 2] : 0.0;
      out[k] = sec.b0 * s[k] + sec.b1 * x1 + sec.b2 * x2 - sec.a1 * y1 - sec.a2 * y2;
    }
    s = out;
  }
  return s;
}

// The seed's lead controller (eq. 5.2) and a PI controller.
const lti::TransferFunction kLead = Tf({22, 200}, {0.01, 1});
const lti::TransferFunction kPi = Tf({2, 30}, {1, 0});  // 2 + 30/s, zero at s = -15
const lti::TransferFunction kPrefilter = Tf({33.6}, {1, 8, 33.6});

TEST(DiscretizeTustinPrewarped, ExactAtThePrewarpingFrequency) {
  // The defining property of prewarping: H(e^{j wp T}) = G(j wp).
  const lti::TransferFunction g = Tf({1, 3, 200}, {1, 20, 116, 0});
  const lti::StateSpace ss = lti::ToStateSpace(g);
  const double T = 0.01, wp = 40.0;
  const lti::DiscreteStateSpace d = DiscretizeTustinPrewarped(ss, T, wp);
  const Complex h = EvaluateZ(d, std::exp(Complex(0.0, wp * T)));
  const Complex expected = lti::Evaluate(g, Complex(0.0, wp));
  EXPECT_NEAR(std::abs(h - expected), 0.0, 1e-10 * std::abs(expected));
  // Without prewarping it is the plain bilinear map: compare with lti's.
  const lti::DiscreteStateSpace plain = DiscretizeTustinPrewarped(ss, T, 0.0);
  const lti::DiscreteStateSpace ref = lti::DiscretizeTustin(ss, T);
  for (double theta : {0.01, 0.3, 1.0, 2.5}) {
    const Complex z = std::exp(Complex(0.0, theta));
    EXPECT_NEAR(std::abs(EvaluateZ(plain, z) - EvaluateZ(ref, z)), 0.0, 1e-10 * std::abs(EvaluateZ(ref, z)));
  }
  // The integrator goes to z = 1 exactly (bilinear map of s = 0).
  bool at_one = false;
  const Eigen::VectorXcd ev = lti::SchurEigenvalues(d.A);
  for (Eigen::Index i = 0; i < ev.size(); ++i) at_one |= std::abs(ev(i) - 1.0) < 1e-12;
  EXPECT_TRUE(at_one);
  EXPECT_THROW(DiscretizeTustinPrewarped(ss, T, std::numbers::pi / T), NumericalError);
}

TEST(GainCrossoverFrequency, ClosedForm) {
  // |10 / (jw (jw + 1))| = 1  <=>  w^2 (w^2 + 1) = 100.
  const double expected = std::sqrt((-1.0 + std::sqrt(401.0)) / 2.0);
  EXPECT_NEAR(GainCrossoverFrequency(Tf({10}, {1, 1, 0}), Tf({1}, {1}), 1e-3, 1e3), expected,
              1e-9 * expected);
}

// The realization's linear update (v = u) is the cascade of the two
// discretized blocks: r_f = F_d(z) r, u = C(z) (r_f - y).
void ExpectCascade(const lti::TransferFunction& controller) {
  const double T = 0.002;
  TfRealizationOptions o;
  o.prewarp_frequency = 30.0;
  const TfRealization real = RealizeTfController(controller, kPrefilter, T, {-1e9, 1e9}, o);
  const int K = 400;
  std::vector<double> r(K), y(K);
  for (int k = 0; k < K; ++k) {
    r[k] = 1.0 + 0.3 * std::sin(0.05 * k);
    y[k] = 0.5 * std::sin(0.11 * k) + 0.2 * std::cos(0.023 * k);
  }
  const std::vector<double> rf = RunStateSpace(real.prefilter_z, r);
  std::vector<double> e(K);
  for (int k = 0; k < K; ++k) e[k] = rf[k] - y[k];
  const std::vector<double> u_ref = RunStateSpace(real.controller_z, e);
  ControllerState state = InitControllerState(real.controller, 0.0);
  for (int k = 0; k < K; ++k) {
    const ControllerStep step = ControllerUpdate(real.controller, &state, r[k], y[k]);
    ASSERT_NEAR(step.u, u_ref[k], 1e-9 * (1.0 + std::abs(u_ref[k]))) << "sample " << k;
    EXPECT_EQ(step.u, step.v);  // wide limits: never saturated
  }
}

TEST(RealizeTfController, LinearUpdateIsPrefilterThenController) {
  ExpectCascade(kLead);
  ExpectCascade(kPi);  // with anti-windup: inactive while v = u
  ExpectCascade(Tf({5}, {1}));  // a static gain
}

TEST(RealizeTfController, StateLayoutAndBumplessStart) {
  const TfRealization real = RealizeTfController(kLead, kPrefilter, 0.001, {-25, 25});
  EXPECT_EQ(real.controller.order(), 3);
  EXPECT_EQ(real.controller.state_names,
            (std::vector<std::string>{"prefilter_0", "prefilter_1", "controller_0"}));
  EXPECT_EQ(real.anti_windup, "none");  // a stable lead: no integrator to wind up
  EXPECT_EQ(real.controller_method, "tustin");
  // At rest with r = y0 the pre-filter outputs y0 and the controller output
  // is 0, up to rounding of terms of size |Dy| y0 (about 2200 x 0.7).
  const double scale = std::abs(real.controller.Dy) * 0.7;
  ControllerState s = InitControllerState(real.controller, 0.7);
  const ControllerStep step = ControllerUpdate(real.controller, &s, 0.7, 0.7);
  EXPECT_NEAR(step.u, 0.0, 1e-13 * scale);
  const ControllerStep again = ControllerUpdate(real.controller, &s, 0.7, 0.7);
  EXPECT_NEAR(again.u, 0.0, 1e-13 * scale);
}

TEST(RealizeTfController, SelfConditionedAntiWindupOfAPi) {
  const double T = 0.01;
  const TfRealization real = RealizeTfController(kPi, Tf({1}, {1}), T, {-1, 1});
  ASSERT_EQ(real.anti_windup, "self-conditioned");
  // Hanus: eig(Ak - L Ck) is the Tustin image of the controller zero s = -15.
  const double c = 2.0 / T;
  ASSERT_EQ(real.anti_windup_poles_z.size(), 1);
  EXPECT_NEAR(real.anti_windup_poles_z(0).real(), (c - 15.0) / (c + 15.0), 1e-12);
  // A large error keeps u saturated; without anti-windup the integral state
  // would grow by 30 T e per sample. With it, when the error reverses the
  // output leaves the limit within a few samples (no wind-up), whereas the
  // wound-up PI would stay saturated for ~ (integral / 30) / (T e) samples.
  ControllerState s = InitControllerState(real.controller, 0.0);
  for (int k = 0; k < 1000; ++k) ControllerUpdate(real.controller, &s, 5.0, 0.0);  // e = +5
  int samples_saturated = 0;
  for (int k = 0; k < 50; ++k) {
    const ControllerStep st = ControllerUpdate(real.controller, &s, -0.2, 0.0);  // e = -0.2
    if (st.u >= 1.0) ++samples_saturated;
  }
  EXPECT_LE(samples_saturated, 1);
  // The same PI realized without anti-windup winds up: integral ~ 30 * 5 * 10 s.
  TfRealizationOptions no_aw;
  no_aw.anti_windup = false;
  const TfRealization raw = RealizeTfController(kPi, Tf({1}, {1}), T, {-1, 1}, no_aw);
  ControllerState w = InitControllerState(raw.controller, 0.0);
  for (int k = 0; k < 1000; ++k) ControllerUpdate(raw.controller, &w, 5.0, 0.0);
  const ControllerStep after = ControllerUpdate(raw.controller, &w, -0.2, 0.0);
  EXPECT_GT(after.u, 1000.0);
}

TEST(RealizeTfController, BackCalculationForAStrictlyProperIntegrator) {
  // 4 / (s (s + 10)): Tustin makes Dk != 0 but puts the zeros at z = -1,
  // outside the Hanus radius, so the eigenvalues are placed at exp(-w T).
  const double T = 0.005;
  TfRealizationOptions o;
  o.prewarp_frequency = 2.0;
  const TfRealization real = RealizeTfController(Tf({4}, {1, 10, 0}), Tf({1}, {1}), T, {-1, 1}, o);
  ASSERT_EQ(real.anti_windup, "back-calculation");
  ASSERT_EQ(real.anti_windup_poles_z.size(), 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::abs(real.anti_windup_poles_z(i) - std::exp(-2.0 * T)), 0.0, 1e-5);
  }
}

TEST(SecondOrderSections, MatchTheStateSpaceController) {
  // A 3rd-order controller with a complex pole pair, a real pole and an
  // integrator-free lead, Tustin-discretized.
  const lti::TransferFunction g = Tf({22, 200, 10}, {0.01, 1.2, 30, 100});
  const lti::DiscreteStateSpace d = DiscretizeTustinPrewarped(lti::ToStateSpace(g), 0.002, 15.0);
  const SosCascade sos = ToSecondOrderSections(d);
  ASSERT_EQ(sos.sections.size(), 2u);
  for (const SecondOrderSection& s : sos.sections) {
    const double first = s.b0 != 0.0 ? s.b0 : (s.b1 != 0.0 ? s.b1 : s.b2);
    EXPECT_NEAR(first, 1.0, 1e-15);
  }
  for (double theta : {0.001, 0.05, 0.4, 1.3, 3.0}) {
    const Complex z = std::exp(Complex(0.0, theta));
    EXPECT_NEAR(std::abs(EvaluateSos(sos, z) - EvaluateZ(d, z)), 0.0, 1e-8 * std::abs(EvaluateZ(d, z)));
  }
  // Impulse responses by the two difference equations.
  std::vector<double> w(200, 0.0);
  w[0] = 1.0;
  const std::vector<double> a = RunStateSpace(d, w), b = RunSos(sos, w);
  for (size_t k = 0; k < w.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-8 * (1.0 + std::abs(a[0])));
}

TEST(SecondOrderSections, StrictlyProperPrefilterHasDelays) {
  // The ZOH pre-filter is strictly proper in z: its numerator starts with a delay.
  const TfRealization real = RealizeTfController(kLead, kPrefilter, 0.001, {-25, 25});
  const TfControllerSections s = SecondOrderSectionsOf(real);
  ASSERT_EQ(s.prefilter.sections.size(), 1u);
  EXPECT_EQ(s.prefilter.sections[0].b0, 0.0);
  EXPECT_NEAR(s.prefilter.sections[0].b1, 1.0, 1e-15);
  // Unit DC gain at z = 1.
  EXPECT_NEAR(std::abs(EvaluateSos(s.prefilter, 1.0)), 1.0, 1e-9);
  // The lead controller's DC gain 200 survives.
  EXPECT_NEAR(EvaluateSos(s.controller, 1.0).real(), 200.0, 1e-8);
  ASSERT_EQ(s.controller.sections.size(), 1u);
  EXPECT_EQ(s.controller.sections[0].a2, 0.0);  // first order
}

}  // namespace
}  // namespace qlcc::design
