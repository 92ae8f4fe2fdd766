// Stochastic linearization against numerical integration of the Gaussian
// expectations (composite Simpson, done here) and finite differences.
#include "compiler/qlc/stochastic_linearization.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {
namespace {

double Simpson(const std::function<double(double)>& f, double a, double b, int intervals) {
  if (b <= a) return 0.0;
  const double h = (b - a) / intervals;
  double s = f(a) + f(b);
  for (int i = 1; i < intervals; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

struct Expectations {
  double N, M, cov_sat_u, p_hi, p_lo;
};

// E[...] of u ~ N(mu, sigma^2) over mu +- 12 sigma, split at the kinks of sat
// so that every Simpson panel integrates a smooth function.
Expectations Integrate(double lo, double hi, double mu, double sigma) {
  const double a = mu - 12.0 * sigma, b = mu + 12.0 * sigma;
  auto pdf = [&](double u) {
    const double z = (u - mu) / sigma;
    return std::exp(-0.5 * z * z) / (sigma * std::sqrt(2.0 * std::numbers::pi));
  };
  auto sat = [&](double u) { return std::clamp(u, lo, hi); };
  const double l = std::clamp(lo, a, b), h = std::clamp(hi, a, b);
  const int n = 20000;
  Expectations e{};
  auto over = [&](const std::function<double(double)>& g) {
    return Simpson(g, a, l, n) + Simpson(g, l, h, n) + Simpson(g, h, b, n);
  };
  e.N = Simpson(pdf, l, h, n);
  e.M = over([&](double u) { return sat(u) * pdf(u); });
  e.cov_sat_u = over([&](double u) { return (sat(u) - e.M) * (u - mu) * pdf(u); });
  e.p_hi = Simpson(pdf, h, b, n);
  e.p_lo = Simpson(pdf, a, l, n);
  return e;
}

struct Case {
  double lo, hi, mu, sigma;
};
const Case kCases[] = {
    {-1.0, 1.0, 0.0, 1.0562},  {-0.5, 1.5, -0.8862, 1.9705}, {-0.2, 1.8, -3.9003, 3.6218},
    {-1.0, 3.0, 0.3, 0.2},     {-2.0, 2.0, 5.0, 1.0},        {-1.0, 1.0, 0.0, 50.0},
    {0.0, 30.0, -1.2, 4.0},    {-1.0, 1.0, 0.999, 1e-3},
};

TEST(StochasticLinearization, MatchesNumericalIntegration) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(::testing::Message() << "lo " << c.lo << " hi " << c.hi << " mu " << c.mu
                                      << " sigma " << c.sigma);
    const StochasticLinearization s = LinearizeSaturation(c.lo, c.hi, c.mu, c.sigma);
    const Expectations e = Integrate(c.lo, c.hi, c.mu, c.sigma);
    EXPECT_NEAR(s.N, e.N, 1e-10);
    EXPECT_NEAR(s.M, e.M, 1e-10 * (1.0 + std::abs(c.mu)));
    EXPECT_NEAR(s.m, e.M - e.N * c.mu, 1e-10 * (1.0 + std::abs(c.mu)));
    EXPECT_NEAR(s.asymmetry, e.p_hi - e.p_lo, 1e-10);
    // N is also the least-squares slope cov(sat(u), u) / var(u) (the
    // minimiser of E[(sat(u) - N u - m)^2]).
    EXPECT_NEAR(s.N, e.cov_sat_u / (c.sigma * c.sigma), 1e-8);
    EXPECT_GE(s.N, 0.0);
    EXPECT_LE(s.N, 1.0);
  }
}

TEST(StochasticLinearization, DerivativesMatchFiniteDifferences) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(::testing::Message() << "mu " << c.mu << " sigma " << c.sigma);
    const StochasticLinearization s = LinearizeSaturation(c.lo, c.hi, c.mu, c.sigma);
    const double hs = 1e-6 * c.sigma, hm = 1e-6 * std::max(c.sigma, 1e-3);
    const auto sp = LinearizeSaturation(c.lo, c.hi, c.mu, c.sigma + hs);
    const auto sm = LinearizeSaturation(c.lo, c.hi, c.mu, c.sigma - hs);
    const auto mp = LinearizeSaturation(c.lo, c.hi, c.mu + hm, c.sigma);
    const auto mm = LinearizeSaturation(c.lo, c.hi, c.mu - hm, c.sigma);
    auto tol = [](double ref) { return 1e-6 * (1.0 + std::abs(ref)); };
    EXPECT_NEAR(s.dN_dsigma, (sp.N - sm.N) / (2 * hs), tol(s.dN_dsigma) / c.sigma);
    EXPECT_NEAR(s.dN_dmu, (mp.N - mm.N) / (2 * hm), tol(s.dN_dmu) / std::max(c.sigma, 1e-3));
    EXPECT_NEAR(s.dM_dsigma, (sp.M - sm.M) / (2 * hs), tol(s.dM_dsigma));
    EXPECT_NEAR(s.dM_dmu, (mp.M - mm.M) / (2 * hm), tol(s.dM_dmu));
  }
}

TEST(StochasticLinearization, SymmetricZeroMeanIsErf) {
  for (double sigma : {0.1, 0.5, 1.0, 1.0562, 3.0, 100.0}) {
    const auto s = LinearizeSaturation(-1.5, 1.5, 0.0, sigma);
    EXPECT_NEAR(s.N, std::erf(1.5 / (std::numbers::sqrt2 * sigma)), 1e-15);
    EXPECT_NEAR(s.M, 0.0, 1e-15);
    EXPECT_NEAR(s.asymmetry, 0.0, 1e-15);
    EXPECT_NEAR(s.dN_dmu, 0.0, 1e-15);
  }
}

TEST(StochasticLinearization, SmallSigmaLimit) {
  // sigma -> 0 approaches the deterministic values continuously.
  for (double mu : {-0.9, 0.0, 0.4, 2.0, -3.0}) {
    const auto s0 = LinearizeSaturation(-1.0, 1.0, mu, 0.0);
    const auto s1 = LinearizeSaturation(-1.0, 1.0, mu, 1e-9);
    EXPECT_EQ(s0.N, (std::abs(mu) < 1.0) ? 1.0 : 0.0);
    EXPECT_NEAR(s1.N, s0.N, 1e-12);
    EXPECT_NEAR(s1.M, std::clamp(mu, -1.0, 1.0), 1e-12);
    EXPECT_NEAR(s1.M, s0.M, 1e-12);
    EXPECT_NEAR(s1.dN_dsigma, 0.0, 1e-12);
    EXPECT_NEAR(s1.dM_dsigma, 0.0, 1e-12);
    EXPECT_NEAR(s1.dM_dmu, s0.dM_dmu, 1e-12);
  }
}

TEST(StochasticLinearization, BadInputsThrow) {
  EXPECT_THROW(LinearizeSaturation(1.0, -1.0, 0.0, 1.0), NumericalError);
  EXPECT_THROW(LinearizeSaturation(-1.0, 1.0, 0.0, -1.0), NumericalError);
  EXPECT_THROW(LinearizeSaturation(-1.0, 1.0, NAN, 1.0), NumericalError);
}

}  // namespace
}  // namespace qlcc::qlc
