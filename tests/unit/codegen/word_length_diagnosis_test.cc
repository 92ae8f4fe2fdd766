#include "compiler/codegen/word_length_diagnosis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/unit/static_gain_controller.h"

namespace qlcc::codegen {
namespace {

// Plant x+ = a x + b v, y = x; controller u = k (r - y), no states: the
// closed loop is x+ = (a - b k) x + (injection), so the l1 gain from an error
// sequence to y is |b_inj| / (1 - |a - b k|) (a geometric series of one sign
// for 0 < a - b k < 1), with b_inj = b for u, -b k for y and b k for r.
TEST(WordLengthDiagnosis, GeometricSeriesOfAFirstOrderLoop) {
  constexpr double a = 0.9, b = 0.1, k = 2.0;  // a - b k = 0.7
  DiscretePlant plant{Eigen::MatrixXd::Constant(1, 1, a), Eigen::VectorXd::Constant(1, b),
                      Eigen::RowVectorXd::Constant(1, 1.0)};
  const DiscreteController c = qlcc::StaticGain(k, 1.0, {-1e9, 1e9});
  FixedPointRealization fx;
  fx.word_bits = 16;
  fx.y.frac_bits = 14;
  fx.r.frac_bits = 14;
  fx.u.frac_bits = 6;
  const double needed = 1e-4;
  const WordLengthDiagnosis d = DiagnoseWordLength(plant, c, fx, needed);
  ASSERT_EQ(d.signals.size(), 3u);
  // u has the coarsest LSB: 2^-6 / 2 * (0.1 / 0.3) = 2.604e-3, first.
  EXPECT_EQ(d.signals[0].signal, "u");
  EXPECT_NEAR(d.signals[0].gain_to_y, b / (1.0 - (a - b * k)), 1e-12);
  EXPECT_NEAR(d.signals[0].y_bound, std::ldexp(1.0, -7) * b / 0.3, 1e-14);
  // 2.604e-3 / 1e-4 = 26.04: 5 more fraction bits (2^5 = 32).
  EXPECT_EQ(d.signals[0].extra_bits, 5);
  EXPECT_EQ(d.needed_word_bits, 21);
  for (const SignalResolution& s : d.signals) {
    if (s.signal == "y" || s.signal == "r") {
      EXPECT_NEAR(s.gain_to_y, b * k / 0.3, 1e-12) << s.signal;
    }
  }
  // y: 2^-15 * 0.6667 = 2.03e-5 < 1e-4: it lacks nothing.
  EXPECT_EQ(d.signals.back().extra_bits, 0);
}

// A PI controller on a first-order plant: the l1 gains from the measurement
// and from the integrator state against the closed loop simulated sample by
// sample with the controller's own update (ControllerUpdate), an impulse
// injected into y_0 or into the state after the first update.
TEST(WordLengthDiagnosis, PiLoopAgainstItsSimulatedImpulseResponse) {
  constexpr double a = 0.95, b = 0.05, T = 0.1, kp = 1.5, ki = 0.8;
  DiscretePlant plant{Eigen::MatrixXd::Constant(1, 1, a), Eigen::VectorXd::Constant(1, b),
                      Eigen::RowVectorXd::Constant(1, 1.0)};
  DiscreteController c;
  c.sample_time = T;
  c.Ac = Eigen::MatrixXd::Identity(1, 1);
  c.Br = Eigen::VectorXd::Constant(1, T);
  c.By = Eigen::VectorXd::Constant(1, -T);
  c.Bv = Eigen::VectorXd::Constant(1, 0.02);  // some back-calculation
  c.Cc = Eigen::RowVectorXd::Constant(1, ki);
  c.Dr = kp;
  c.Dy = -kp;
  c.limits = {-1e9, 1e9};
  c.init_per_y = Eigen::VectorXd::Zero(1);
  FixedPointRealization fx;
  fx.word_bits = 16;
  fx.y.frac_bits = fx.r.frac_bits = fx.u.frac_bits = 10;
  FixedSignal state;
  state.name = "integral";
  state.frac_bits = 10;
  fx.states = {state};
  const WordLengthDiagnosis d = DiagnoseWordLength(plant, c, fx, 1e-3);
  auto simulated = [&](bool into_y) {
    ControllerState st = InitControllerState(c, 0.0);
    double x = 0.0, sum = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const double y = x;
      sum += std::abs(y);
      const double e = (k == 0 && into_y) ? 1.0 : 0.0;
      const double v = ControllerUpdate(c, &st, 0.0, y + e).v;
      if (k == 0 && !into_y) st.x(0) += 1.0;
      x = a * x + b * v;
    }
    return sum;
  };
  int compared = 0;
  for (const SignalResolution& s : d.signals) {
    if (s.signal == "y" || s.signal == "integral") {
      EXPECT_NEAR(s.gain_to_y, simulated(s.signal == "y"), 1e-9 * s.gain_to_y) << s.signal;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2);
}

}  // namespace
}  // namespace qlcc::codegen
