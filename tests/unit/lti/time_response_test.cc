#include "compiler/lti/time_response.h"

#include <cmath>

#include <gtest/gtest.h>

namespace qlcc::lti {
namespace {

TEST(TimeResponseTest, FirstOrderLagStep) {
  // 1/(tau s + 1): y(t) = 1 - exp(-t/tau).
  const double tau = 0.4;
  const StateSpace sys =
      ToStateSpace(MakeTransferFunction(Polynomial{{1.0}}, Polynomial{{tau, 1.0}}));
  const TimeResponse r = StepResponse(sys, 3.0, 301);
  ASSERT_EQ(r.t.size(), 301u);
  ASSERT_EQ(r.y.size(), 301u);
  EXPECT_EQ(r.t.front(), 0.0);
  EXPECT_NEAR(r.t.back(), 3.0, 1e-14);
  for (std::size_t k = 0; k < r.t.size(); ++k)
    EXPECT_NEAR(r.y[k], -std::expm1(-r.t[k] / tau), 1e-12) << "t = " << r.t[k];
}

TEST(TimeResponseTest, FirstOrderLagImpulse) {
  // 1/(tau s + 1): y(t) = exp(-t/tau) / tau.
  const double tau = 0.4;
  const StateSpace sys =
      ToStateSpace(MakeTransferFunction(Polynomial{{1.0}}, Polynomial{{tau, 1.0}}));
  const TimeResponse r = ImpulseResponse(sys, 2.0, 101);
  for (std::size_t k = 0; k < r.t.size(); ++k)
    EXPECT_NEAR(r.y[k], std::exp(-r.t[k] / tau) / tau, 1e-12) << "t = " << r.t[k];
}

TEST(TimeResponseTest, UnderdampedSecondOrderStep) {
  // 1/(s^2 + 0.4 s + 1): wn = 1, zeta = 0.2, wd = sqrt(1 - zeta^2),
  // y = 1 - e^{-zeta t} (cos wd t + zeta/sqrt(1 - zeta^2) sin wd t).
  const StateSpace sys =
      ToStateSpace(MakeTransferFunction(Polynomial{{1.0}}, Polynomial{{1.0, 0.4, 1.0}}));
  const double zeta = 0.2, wd = std::sqrt(1.0 - zeta * zeta);
  const TimeResponse r = StepResponse(sys, 30.0, 601);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    const double expected =
        1.0 - std::exp(-zeta * t) * (std::cos(wd * t) + zeta / wd * std::sin(wd * t));
    EXPECT_NEAR(r.y[k], expected, 1e-11) << "t = " << t;
  }
}

TEST(TimeResponseTest, FeedthroughAppearsInStep) {
  // (2 s + 3)/(s + 1) = 2 + 1/(s + 1): step = 3 - e^{-t}.
  const StateSpace sys =
      ToStateSpace(MakeTransferFunction(Polynomial{{2.0, 3.0}}, Polynomial{{1.0, 1.0}}));
  const TimeResponse r = StepResponse(sys, 5.0, 51);
  for (std::size_t k = 0; k < r.t.size(); ++k)
    EXPECT_NEAR(r.y[k], 3.0 - std::exp(-r.t[k]), 1e-13);
}

}  // namespace
}  // namespace qlcc::lti
