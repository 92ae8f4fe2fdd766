#pragma once
// Stochastic linearization of an asymmetric saturation (qlc-theory.md
// section 1). For u ~ Normal(mu, sigma^2) and v = sat(u) with limits
// lo < hi, the best affine approximation v_hat = N u + m in the mean-square
// sense has
//
//   N = E[sat'(u)] = Phi(b) - Phi(a),            a = (lo - mu)/sigma,
//   M = E[sat(u)]  = lo Phi(a) + hi (1 - Phi(b))  b = (hi - mu)/sigma,
//                    + mu N + sigma (phi(a) - phi(b)),
//   m = M - N mu,
//
// and the partial derivatives (analytic, from phi' = -z phi)
//
//   dN/dmu    = (phi(a) - phi(b)) / sigma
//   dN/dsigma = (a phi(a) - b phi(b)) / sigma
//   dM/dmu    = N                      (E[sat'(u)], Stein's lemma)
//   dM/dsigma = phi(a) - phi(b)
//
// Asymmetry indicator (qlc-theory.md section 1): A = P(u >= hi) - P(u <= lo) in (-1, 1).
//
// sigma = 0 is the deterministic limit: N = 1 inside (lo, hi), 0 outside,
// 1/2 on a limit; M = sat(mu); every derivative is 0 except dM/dmu = N.
// Throws NumericalError when lo >= hi, sigma < 0 or an argument is not finite.
namespace qlcc::qlc {

struct StochasticLinearization {
  double N = 1.0;  // equivalent gain, in [0, 1]
  double M = 0.0;  // E[sat(u)]
  double m = 0.0;  // quasilinear bias M - N mu
  double asymmetry = 0.0;  // P(u >= hi) - P(u <= lo)
  double dN_dsigma = 0.0, dN_dmu = 0.0;
  double dM_dsigma = 0.0, dM_dmu = 0.0;
};

StochasticLinearization LinearizeSaturation(double lo, double hi, double mu, double sigma);

// The mean mu with E[sat(u)] = M(mu, sigma) = target, by bisection (M
// increases with mu): the mean balance of a loop with integral action, whose
// saturated mean input must equal what holds the plant. +inf (-inf) when the
// target lies at or beyond hi (lo): no mean inside the limits delivers it.
double MeanForSaturatedMean(double lo, double hi, double sigma, double target);

// Standard normal CDF and its complement, accurate in both tails.
double NormalCdf(double x);
double NormalSf(double x);  // 1 - Phi(x)
double NormalPdf(double x);

}  // namespace qlcc::qlc
