#include "compiler/qlc/gain_equations.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/scalar_root.h"

namespace qlcc::qlc {

MeanBalance MakeMeanBalance(const QuasilinearLoop& loop, double controller_gain) {
  const double mu_r = loop.reference ? loop.reference->mean : 0.0;
  const double mu_d = loop.disturbance ? loop.disturbance->mean : 0.0;
  MeanBalance mb;
  if (loop.plant_dc.infinite) {
    mb.target = -mu_d;
    return mb;
  }
  const double P0 = loop.plant_dc.value;
  if (P0 == 0.0) {
    throw NumericalError("quasilinear gain: the plant has a zero at s = 0, so the mean of y does not depend on u",
                         "the mean balance is undefined; remove the zero at the origin or use zero means");
  }
  mb.target = mu_r / P0 - mu_d;
  if (!loop.controller_dc.infinite) {
    const double C0 = controller_gain * loop.controller_dc.value;
    if (C0 == 0.0) {
      throw NumericalError("quasilinear gain: the controller has a zero at s = 0 (C0 = 0), the mean loop is open",
                           "remove the zero at the origin from the controller");
    }
    mb.kappa = 1.0 / (C0 * P0);
  }
  return mb;
}

GainEquationValue GainEquations::Evaluate(double N, double mu_u, bool with_jacobian) const {
  const double K = controller_gain;
  GainEquationValue v;
  v.variance = EvaluateLoopVariance(*loop, K * N, with_jacobian);
  v.variance.sigma_u *= K;
  v.variance.dsigma_u_dgain *= K * K;  // d(K S(K N))/dN
  v.sl = LinearizeSaturation(saturation.min, saturation.max, mu_u, v.variance.sigma_u);
  v.residual(0) = N - v.sl.N;
  v.residual(1) = v.sl.M + mean.kappa * mu_u - mean.target;
  if (with_jacobian) {
    const double ds = v.variance.dsigma_u_dgain;
    v.jacobian(0, 0) = 1.0 - v.sl.dN_dsigma * ds;
    v.jacobian(0, 1) = -v.sl.dN_dmu;
    v.jacobian(1, 0) = v.sl.dM_dsigma * ds;
    v.jacobian(1, 1) = v.sl.dM_dmu + mean.kappa;
  }
  return v;
}

std::vector<double> GainEquations::MeanFromBalance(double sigma_u) const {
  const double lo = saturation.min, hi = saturation.max;
  auto r2 = [&](double mu) {
    return LinearizeSaturation(lo, hi, mu, sigma_u).M + mean.kappa * mu - mean.target;
  };
  std::vector<double> roots;
  if (mean.kappa == 0.0) {
    // M is strictly increasing from lo to hi: a root iff lo < target < hi.
    if (!(mean.target > lo && mean.target < hi)) return roots;
    double a = -1.0, b = 1.0;
    const double scale = std::max({sigma_u, std::abs(lo), std::abs(hi)});
    a = -scale, b = scale;
    while (r2(a) > 0.0) a *= 2.0;
    while (r2(b) < 0.0) b *= 2.0;
    roots.push_back(FindRootBrent(r2, a, b, r2(a), r2(b)));
    return roots;
  }
  // M lies in [lo, hi], so every root lies in [(target - hi)/kappa, (target - lo)/kappa].
  double a = (mean.target - hi) / mean.kappa, b = (mean.target - lo) / mean.kappa;
  if (a > b) std::swap(a, b);
  if (mean.kappa > 0.0) {  // strictly increasing: one root
    roots.push_back(FindRootBrent(r2, a, b, r2(a), r2(b)));
    return roots;
  }
  const int n = 64;
  double xp = a, fp = r2(a);
  for (int i = 1; i <= n; ++i) {
    const double x = a + (b - a) * i / n, fx = r2(x);
    if (fx == 0.0) roots.push_back(x);
    else if ((fx > 0) != (fp > 0) && fp != 0.0) roots.push_back(FindRootBrent(r2, xp, x, fp, fx));
    xp = x, fp = fx;
  }
  return roots;
}

}  // namespace qlcc::qlc
