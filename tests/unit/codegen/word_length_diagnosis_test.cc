#include "compiler/codegen/word_length_diagnosis.h"

#include <cmath>

#include <gtest/gtest.h>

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
  DiscreteController c;
  c.sample_time = 1.0;
  c.Ac.resize(0, 0);
  c.Br.resize(0);
  c.By.resize(0);
  c.Bv.resize(0);
  c.Cc.resize(0);
  c.Dr = k;
  c.Dy = -k;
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

}  // namespace
}  // namespace qlcc::codegen
