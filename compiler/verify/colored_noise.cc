#include "compiler/verify/colored_noise.h"

#include <cassert>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "compiler/lti/discretize.h"
#include "compiler/lti/lyapunov.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/coloring_filter.h"

namespace qlcc::verify {

namespace {

// PSD square root of a symmetric matrix (Qd is badly conditioned, Cholesky
// can fail on its smallest directions).
Eigen::Matrix3d PsdFactor(const Eigen::Matrix3d& q) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (q + q.transpose()));
  Eigen::Vector3d root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * root.asDiagonal();
}

}  // namespace

ColoredNoise::ColoredNoise(const RandomSignal& signal, double dt, std::uint64_t seed)
    : signal_(signal), gauss_(seed) {
  if (!(dt > 0.0)) throw NumericalError(fmt::format("colored noise: step {} <= 0", dt));
  Ad_.setIdentity();
  G_.setZero();
  C_.setZero();
  if (signal.sigma == 0.0) return;
  const double omega = signal.bandwidth;
  if (!(omega > 0.0) || !std::isfinite(omega)) {
    throw NumericalError(fmt::format("colored noise: bandwidth {} rad/s must be > 0", omega),
                         "give the random disturbance a positive bandwidth");
  }
  const lti::StateSpace f = qlc::ColoringFilterStateSpace(omega);
  assert(f.order() == 3);
  const Eigen::Matrix3d A = f.A;
  const Eigen::Vector3d B = f.B.col(0);
  C_ = f.C.row(0);
  const lti::StochasticDiscretization sd = lti::DiscretizeWhiteNoise(A, B, dt);
  Ad_ = sd.Ad;
  G_ = PsdFactor(sd.Qd);
  // Stationary start: x0 ~ N(0, P) with A P + P A^T + B B^T = 0.
  const Eigen::Matrix3d P = lti::SolveContinuousLyapunov(A, B * B.transpose());
  const Eigen::Matrix3d L = PsdFactor(P);
  Eigen::Vector3d n(gauss_.Next(), gauss_.Next(), gauss_.Next());
  x_ = L * n;
}

double ColoredNoise::Value() const { return signal_.mean + signal_.sigma * C_.dot(x_); }

void ColoredNoise::Advance() {
  if (signal_.sigma == 0.0) return;
  Eigen::Vector3d n(gauss_.Next(), gauss_.Next(), gauss_.Next());
  x_ = Ad_ * x_ + G_ * n;
}

}  // namespace qlcc::verify

