#include "compiler/lti/polynomial.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {
namespace {

std::vector<double> SortedReal(const Eigen::VectorXcd& roots) {
  std::vector<double> r;
  for (Eigen::Index i = 0; i < roots.size(); ++i) r.push_back(roots(i).real());
  std::sort(r.begin(), r.end());
  return r;
}

TEST(PolynomialTest, TrimAndDegree) {
  EXPECT_EQ(PolyTrim(Polynomial{{0.0, 0.0, 2.0, 1.0}}), (Polynomial{{2.0, 1.0}}));
  EXPECT_EQ(PolyTrim(Polynomial{{0.0, 0.0}}), Polynomial::Zero(1));
  EXPECT_EQ(PolyDegree(Polynomial{{0.0, 3.0, 0.0, 0.0}}), 2);
  EXPECT_EQ(PolyDegree(Polynomial{{0.0}}), 0);
  EXPECT_TRUE(PolyIsZero(Polynomial{{0.0, 0.0}}));
  EXPECT_FALSE(PolyIsZero(Polynomial{{0.0, 1e-300}}));
}

TEST(PolynomialTest, AddAlignsConstantTermsAndTrims) {
  // (s^2 + 2s + 3) + (4s + 5) = s^2 + 6s + 8, by hand.
  EXPECT_EQ(PolyAdd(Polynomial{{1.0, 2.0, 3.0}}, Polynomial{{4.0, 5.0}}),
            (Polynomial{{1.0, 6.0, 8.0}}));
  // (s^2 + 1) + (-s^2 + s) = s + 1: the cancelled leading term is trimmed.
  EXPECT_EQ(PolyAdd(Polynomial{{1.0, 0.0, 1.0}}, Polynomial{{-1.0, 1.0, 0.0}}),
            (Polynomial{{1.0, 1.0}}));
}

TEST(PolynomialTest, ProductOfMaglevFactors) {
  // (s^2 - 980)(s + 212.615) = s^3 + 212.615 s^2 - 980 s - 208362.7 (qlc-theory.md section 8).
  const Polynomial p = PolyMultiply(Polynomial{{1.0, 0.0, -980.0}}, Polynomial{{1.0, 212.615}});
  const Polynomial expected{{1.0, 212.615, -980.0, -208362.7}};
  ASSERT_EQ(p.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p(i), expected(i), 1e-12 * std::abs(expected(i)));
}

TEST(PolynomialTest, ScaleAndEvaluate) {
  const Polynomial p{{1.0, 2.0, 5.0}};
  EXPECT_EQ(PolyScale(p, 2.0), (Polynomial{{2.0, 4.0, 10.0}}));
  EXPECT_EQ(PolyScale(p, 0.0), Polynomial::Zero(1));
  // p(-1 + 2i) = 0: the roots of s^2 + 2s + 5 are -1 +- 2i.
  EXPECT_NEAR(std::abs(PolyEvaluate(p, {-1.0, 2.0})), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(PolyEvaluate(p, 3.0).real(), 20.0);  // 9 + 6 + 5
}

TEST(PolynomialTest, RootsOfMaglevDenominator) {
  // Closed form: -212.615 and +-sqrt(980) (qlc-theory.md: -212.615, +31.305, -31.305).
  const std::vector<double> roots =
      SortedReal(PolyRoots(Polynomial{{1.0, 212.615, -980.0, -208362.7}}));
  ASSERT_EQ(roots.size(), 3u);
  EXPECT_NEAR(roots[0], -212.615, 1e-12 * 212.615);
  EXPECT_NEAR(roots[1], -std::sqrt(980.0), 1e-12 * 31.3);
  EXPECT_NEAR(roots[2], std::sqrt(980.0), 1e-12 * 31.3);
}

TEST(PolynomialTest, RootsWithWideCoefficientSpread) {
  // (s + 0.01)(s + 1)(s + 100)(s + 1e4): roots spread over six decades; a
  // balanced companion matrix keeps each root to high relative accuracy.
  Polynomial p = Polynomial::Ones(1);
  for (double r : {0.01, 1.0, 100.0, 1e4}) p = PolyMultiply(p, Polynomial{{1.0, r}});
  const std::vector<double> roots = SortedReal(PolyRoots(p));
  const std::vector<double> expected{-1e4, -100.0, -1.0, -0.01};
  ASSERT_EQ(roots.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], expected[i], 1e-9 * std::abs(expected[i]));
}

TEST(PolynomialTest, RootsAtOriginAreExact) {
  // s^2 (s + 3): two exact zeros.
  const Eigen::VectorXcd roots = PolyRoots(Polynomial{{1.0, 3.0, 0.0, 0.0}});
  ASSERT_EQ(roots.size(), 3);
  const std::vector<double> r = SortedReal(roots);
  EXPECT_NEAR(r[0], -3.0, 1e-14);
  EXPECT_EQ(r[1], 0.0);
  EXPECT_EQ(r[2], 0.0);
  EXPECT_EQ(PolyRoots(Polynomial{{4.0}}).size(), 0);
}

TEST(PolynomialTest, FromRootsRoundTrip) {
  Eigen::VectorXcd roots(3);
  roots << std::complex<double>(-1.0, 2.0), std::complex<double>(-1.0, -2.0), -3.0;
  // (s^2 + 2s + 5)(s + 3) = s^3 + 5 s^2 + 11 s + 15, by hand.
  const Polynomial p = PolyFromRoots(roots);
  const Polynomial expected{{1.0, 5.0, 11.0, 15.0}};
  ASSERT_EQ(p.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p(i), expected(i), 1e-14 * 15.0);
  const Eigen::VectorXcd back = PolyRoots(p);
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    double gap = INFINITY;
    for (Eigen::Index j = 0; j < back.size(); ++j) gap = std::min(gap, std::abs(back(j) - roots(i)));
    EXPECT_LT(gap, 1e-13);
  }
}

TEST(PolynomialTest, FromRootsRejectsUnpairedComplexRoot) {
  Eigen::VectorXcd roots(2);
  roots << std::complex<double>(-1.0, 2.0), -3.0;
  EXPECT_THROW(PolyFromRoots(roots), NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
