#pragma once
// The quasilinear gain equations in (N, mu_u) for a loop with controller
// K G_C (qlc-theory.md section 2; K = 1 outside the S-root locus):
//
//   r1 = N - F_N(sigma_u(N), mu_u) = 0,   sigma_u(N) = K S(K N),
//   r2 = F_M(sigma_u(N), mu_u) + kappa mu_u - target = 0   (mean balance, units of v)
//
// where S(g) is the unit-gain sigma_u of quasilinear_loop.h and the mean
// balance mu_u = K C0 (mu_r - P0 (M + mu_d)) is written as
//   P0 finite:   target = mu_r/P0 - mu_d, kappa = 1/(K C0 P0) (0 when C0 = inf)
//   P0 infinite: target = -mu_d,          kappa = 0.
#include <vector>

#include <Eigen/Dense>

#include "compiler/qlc/quasilinear_loop.h"
#include "compiler/qlc/stochastic_linearization.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

struct MeanBalance {
  double target = 0.0;
  double kappa = 0.0;
};
// Throws NumericalError when the mean loop is undefined (P0 = 0 or C0 = 0
// with a non-zero mean demand).
MeanBalance MakeMeanBalance(const QuasilinearLoop& loop, double controller_gain);

struct GainEquationValue {
  Eigen::Vector2d residual;  // (r1, r2)
  Eigen::Matrix2d jacobian;  // d(r1, r2)/d(N, mu_u), when asked for
  LoopVariance variance;     // at gain K N, scaled to sigma_u of K G_C
  StochasticLinearization sl;
};

struct GainEquations {
  const QuasilinearLoop* loop = nullptr;
  Saturation saturation;
  double controller_gain = 1.0;  // K
  MeanBalance mean;
  // The caller guarantees K N lies in a stable interval.
  GainEquationValue Evaluate(double N, double mu_u, bool with_jacobian) const;
  // Roots mu_u of r2 at a given sigma_u, increasing (usually one).
  std::vector<double> MeanFromBalance(double sigma_u) const;
};

}  // namespace qlcc::qlc
