#include "compiler/lti/h2_norm.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

TEST(H2NormTest, ButterworthColoringFilterHasUnitNorm) {
  // qlc-theory.md section 2: F(s) = sqrt(3/W) W^3 / (s^3 + 2W s^2 + 2W^2 s + W^3), ||F||_2 = 1.
  for (double w : {0.1, 1.0, 3.828, 100.0, 1e4}) {
    const TransferFunction f =
        MakeTransferFunction(Polynomial{{std::sqrt(3.0 / w) * w * w * w}},
                             Polynomial{{1.0, 2.0 * w, 2.0 * w * w, w * w * w}});
    EXPECT_NEAR(H2Norm(f), 1.0, 1e-12) << "Omega = " << w;
  }
}

TEST(H2NormTest, FirstOrderClosedForm) {
  // ||1/(s + a)||_2 = 1/sqrt(2a).
  for (double a : {0.01, 0.5, 2.0, 1e3}) {
    const TransferFunction g = MakeTransferFunction(Polynomial{{1.0}}, Polynomial{{1.0, a}});
    EXPECT_NEAR(H2Norm(g), 1.0 / std::sqrt(2.0 * a), 1e-13 / std::sqrt(2.0 * a)) << "a = " << a;
  }
}

TEST(H2NormTest, SecondOrderClosedForm) {
  // ||wn^2/(s^2 + 2 zeta wn s + wn^2)||_2 = sqrt(wn / (4 zeta)).
  for (double wn : {0.3, 1.0, 5.830951894845301 /* sqrt(34), the F_d of section 4 */, 300.0}) {
    for (double zeta : {0.05, 0.6860, 1.0, 3.0}) {
      const TransferFunction g = MakeTransferFunction(
          Polynomial{{wn * wn}}, Polynomial{{1.0, 2.0 * zeta * wn, wn * wn}});
      const double expected = std::sqrt(wn / (4.0 * zeta));
      EXPECT_NEAR(H2Norm(g), expected, 1e-12 * expected) << "wn = " << wn << " zeta = " << zeta;
    }
  }
}

TEST(H2NormTest, StateSpaceAndTransferFunctionAgree) {
  // The physical maglev with a stabilizing shift of its A is not a plant of
  // the project, just a badly scaled non-normal test system; its norm from
  // the transfer function and from the state space must agree.
  StateSpace sys = testing::MaglevPhysical();
  sys.A -= 40.0 * Eigen::MatrixXd::Identity(3, 3);
  const double from_ss = H2Norm(sys);
  const double from_tf = H2Norm(ToTransferFunction(sys));
  EXPECT_GT(from_ss, 0.0);
  EXPECT_NEAR(from_ss, from_tf, 1e-10 * from_ss);
}

TEST(H2NormTest, UnstableSystemThrowsNamingThePole) {
  try {
    H2Norm(testing::MaglevTf());
    FAIL() << "the maglev is unstable";
  } catch (const NumericalError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("unstable"), std::string::npos) << message;
    EXPECT_NE(message.find("31.305"), std::string::npos) << message;  // sqrt(980)
  }
  // A free integrator is not asymptotically stable either.
  EXPECT_THROW(H2Norm(MakeTransferFunction(Polynomial{{10.0}}, Polynomial{{1.0, 10.0, 0.0}})),
               NumericalError);
}

TEST(H2NormTest, NonStrictlyProperThrows) {
  const TransferFunction g = MakeTransferFunction(Polynomial{{1.0, 1.0}}, Polynomial{{1.0, 2.0}});
  try {
    H2Norm(g);
    FAIL() << "(s + 1)/(s + 2) is not strictly proper";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not strictly proper"), std::string::npos) << e.what();
  }
  EXPECT_THROW(H2Norm(ToStateSpace(g)), NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
