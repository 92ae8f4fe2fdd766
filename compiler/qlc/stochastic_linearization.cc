#include "compiler/qlc/stochastic_linearization.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }
double NormalSf(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }
double NormalPdf(double x) {
  return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
}

StochasticLinearization LinearizeSaturation(double lo, double hi, double mu, double sigma) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(mu) || !std::isfinite(sigma)) {
    throw NumericalError(
        fmt::format("stochastic linearization: non-finite argument (lo {}, hi {}, mu {}, sigma {})",
                    lo, hi, mu, sigma),
        "check the saturation limits and that the loop is stable");
  }
  if (!(lo < hi)) {
    throw NumericalError(
        fmt::format("stochastic linearization: saturation limits must satisfy lo < hi (lo {}, hi {})",
                    lo, hi));
  }
  if (sigma < 0.0) {
    throw NumericalError(fmt::format("stochastic linearization: sigma {} is negative", sigma));
  }
  StochasticLinearization r;
  if (sigma == 0.0) {
    // Deterministic limit: u = mu almost surely.
    r.N = (mu > lo && mu < hi) ? 1.0 : ((mu == lo || mu == hi) ? 0.5 : 0.0);
    r.M = std::min(std::max(mu, lo), hi);
    r.m = r.M - r.N * mu;
    r.asymmetry = (mu > hi ? 1.0 : 0.0) - (mu < lo ? 1.0 : 0.0) +
                  (mu == hi ? 0.5 : 0.0) - (mu == lo ? 0.5 : 0.0);
    r.dM_dmu = r.N;
    return r;
  }
  const double a = (lo - mu) / sigma;
  const double b = (hi - mu) / sigma;
  const double Phi_a = NormalCdf(a);  // P(u <= lo)
  const double Q_b = NormalSf(b);     // P(u >= hi)
  // N = P(lo < u < hi), taken from the side that avoids cancellation.
  if (a > 0.0) {
    r.N = NormalSf(a) - Q_b;
  } else if (b < 0.0) {
    r.N = NormalCdf(b) - Phi_a;
  } else {
    r.N = 1.0 - Phi_a - Q_b;
  }
  const double phi_a = NormalPdf(a);
  const double phi_b = NormalPdf(b);
  r.M = lo * Phi_a + hi * Q_b + mu * r.N + sigma * (phi_a - phi_b);
  r.m = r.M - r.N * mu;
  r.asymmetry = Q_b - Phi_a;
  r.dN_dmu = (phi_a - phi_b) / sigma;
  r.dN_dsigma = (a * phi_a - b * phi_b) / sigma;
  r.dM_dmu = r.N;
  r.dM_dsigma = phi_a - phi_b;
  return r;
}

double MeanForSaturatedMean(double lo, double hi, double sigma, double target) {
  if (!(target > lo && target < hi))
    return target > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  double a = lo - 10.0 * sigma - 1.0, b = hi + 10.0 * sigma + 1.0;
  while (LinearizeSaturation(lo, hi, a, sigma).M > target) a = 2.0 * a - b;
  while (LinearizeSaturation(lo, hi, b, sigma).M < target) b = 2.0 * b - a;
  for (int i = 0; i < 200 && b - a > 1e-14 * (1.0 + std::abs(a) + std::abs(b)); ++i) {
    const double c = 0.5 * (a + b);
    if (LinearizeSaturation(lo, hi, c, sigma).M < target)
      a = c;
    else
      b = c;
  }
  return 0.5 * (a + b);
}

}  // namespace qlcc::qlc
