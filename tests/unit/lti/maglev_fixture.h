#pragma once
// The linearized maglev of qlc-theory.md section 8, shared by the LTI tests.
// States x = [h, h', i] (gap, its rate, coil current deviations), input the
// coil voltage, output the gap: h'' = k2 h - k1 i, i' = -k4 i + k3 v, with
// k1 = k2 = 980, k3 = 1/L = 3.544, k4 = R/L = 212.615, which gives
// H/U = -k1 k3 / ((s^2 - k2)(s + k4)) = -3473.12 / (s^3 + 212.615 s^2 - 980 s - 208362.7).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"

namespace qlcc::lti::testing {

inline StateSpace MaglevPhysical() {
  StateSpace sys;
  sys.A = Eigen::MatrixXd{{0.0, 1.0, 0.0}, {980.0, 0.0, -980.0}, {0.0, 0.0, -212.615}};
  sys.B = Eigen::MatrixXd{{0.0}, {0.0}, {3.544}};
  sys.C = Eigen::MatrixXd{{1.0, 0.0, 0.0}};
  sys.D = Eigen::MatrixXd::Zero(1, 1);
  return sys;
}

inline TransferFunction MaglevTf() {
  return MakeTransferFunction(Polynomial{{-3473.12}},
                              Polynomial{{1.0, 212.615, -980.0, -208362.7}});
}

// Poles by closed form: (s^2 - 980)(s + 212.615).
inline double MaglevUnstablePole() { return std::sqrt(980.0); }  // 31.30495...

// Servo augmentation of qlc-theory.md section 6: [x; eta]' = [A 0; -C 0] + [B; 0] u.
inline void AugmentWithIntegrator(const StateSpace& sys, Eigen::MatrixXd& A_aug,
                                  Eigen::MatrixXd& B_aug) {
  const Eigen::Index n = sys.order();
  A_aug = Eigen::MatrixXd::Zero(n + 1, n + 1);
  A_aug.topLeftCorner(n, n) = sys.A;
  A_aug.bottomLeftCorner(1, n) = -sys.C;
  B_aug = Eigen::MatrixXd::Zero(n + 1, 1);
  B_aug.topRows(n) = sys.B;
}

// Relative mismatch between two spectra, matching each wanted value to its
// nearest unused computed one.
inline double SpectrumMismatch(const Eigen::VectorXcd& computed, const Eigen::VectorXcd& wanted) {
  std::vector<bool> used(computed.size(), false);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < wanted.size(); ++i) {
    Eigen::Index best = -1;
    double gap = INFINITY;
    for (Eigen::Index j = 0; j < computed.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(computed(j) - wanted(i));
      if (d < gap) gap = d, best = j;
    }
    if (best < 0) return INFINITY;
    used[best] = true;
    worst = std::max(worst, gap / std::abs(wanted(i)));
  }
  return worst;
}

}  // namespace qlcc::lti::testing
