#pragma once
// The quasilinear loop as one state-space model affine in the equivalent
// gain g (g = N, or K N for the S-root locus), built once and reused for
// every evaluation (qlc-theory.md section 2):
//
//   r = sigma_r F_Omega w_r,  d = sigma_d F_Omega_d w_d   (w unit white noise)
//   e = r - y,  u = G_C e,  y = G_P (g u + d)
//
//   x = [x_Fr; x_Fd; x_C; x_P],   x' = (A0 + g b c_u) x + B_w w,
//   u = c_u x,  e = c_e x          (both strictly proper in w)
//
// so sigma_u(g)^2 = c_u P c_u' and sigma_e(g)^2 = c_e P c_e' with
// A(g) P + P A(g)' + B_w B_w' = 0, and differentiating the Lyapunov equation,
// A(g) P' + P' A(g)' + (b c_u P + P c_u' b') = 0 gives d(sigma_u^2)/dg =
// c_u P' c_u'. Only Lyapunov equations of the loop's order (filter +
// controller + plant) are solved.
//
// The closed-loop poles are the filters' poles and the roots of
// den_C den_P + g num_C num_P (kept here for the stability analysis).
// The plant must be strictly proper (a physical plant; otherwise the loop
// would be an algebraic loop in g); the controller proper.
#include <optional>

#include <Eigen/Dense>

#include "compiler/lti/polynomial.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

struct QuasilinearLoop {
  Eigen::MatrixXd A0;     // closed loop at g = 0
  Eigen::VectorXd b;      // where g u enters (the plant input)
  Eigen::RowVectorXd c_u; // u = c_u x
  Eigen::RowVectorXd c_e; // e = r - y = c_e x
  Eigen::MatrixXd BBt;    // B_w B_w'
  lti::Polynomial char_den;  // den_C den_P
  lti::Polynomial char_num;  // num_C num_P
  lti::DcGain plant_dc, controller_dc;
  std::optional<RandomSignal> reference, disturbance;
  int order() const { return static_cast<int>(A0.rows()); }
};

// Throws NumericalError for an improper controller, a plant that is not
// strictly proper, no random input at all, sigma <= 0 or bandwidth <= 0.
QuasilinearLoop BuildQuasilinearLoop(const lti::TransferFunction& plant,
                                     const lti::TransferFunction& controller,
                                     const std::optional<RandomSignal>& reference,
                                     const std::optional<RandomSignal>& disturbance);

struct LoopVariance {
  double sigma_u = 0.0;         // of the unit-gain controller output u = c_u x
  double sigma_e = 0.0;
  double dsigma_u_dgain = 0.0;  // only when asked for
};

// The caller guarantees A0 + g b c_u is Hurwitz (see loop_stability.h): the
// Lyapunov solution of an unstable system is not a variance. Throws
// NumericalError when the equation is singular (a pole on the axis).
LoopVariance EvaluateLoopVariance(const QuasilinearLoop& loop, double gain, bool with_derivative);

}  // namespace qlcc::qlc
