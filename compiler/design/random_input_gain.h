#pragma once
// Quasilinear gain of the sampled loop that holds a level against its random
// inputs (qlc-theory.md section 2 with every exogenous input): the sensor
// noise n added to the measurement and the random load d at the plant input,
// exactly as the verification's random run simulates them
// (verify/loop_simulation.h):
//
//   n_k   white samples of std sigma_n, or sigma_n (F_n w)(kT) (coloured, sampled exactly at T)
//   d(t)  mu_d + sigma_d (F_d w)(t_j), held over each of the `sub_steps` sub-steps of a sample
//   u_k   = Cc x_k + Dr r + Dy (y_k + n_k),   v_k = N u_k + m   (the saturation, linearized)
//
// With the plant and the load's filter over one sub-step Z+ = M Z + E v + W
// (M = [Ad, Bd sigma_d C_d; 0, A_d], E = [Bd; 0], W ~ N(0, diag(0, Q_d))),
// one sample is M^s Z + (sum_i M^i) E v + noise of covariance
// sum_i M^i Q_W M^i', then the computation delay (lti::WithOneSampleInputDelay)
// and the controller close the loop; the stationary covariance P of
// X = [Z; x_c; x_n] solves one discrete Lyapunov equation (its variances
// computed by lti::StationaryOutputVariances, on the balanced loop), and
//
//   sigma_u(N)^2 = c_u P c_u' + Dy^2 sigma_n^2 (white noise),  sigma_y(N)^2 = c_y P c_y'.
//
// The mean balance of a loop with integral action (the servo, the ESO's
// disturbance estimate, the PID's integrator; a tf controller without one
// gets a mean the loop does not hold): E[sat(u)] = M(mu_u, sigma_u) holds
// the level, level / P0 - mu_d (-mu_d when P0 is infinite or 0, a plant
// that holds no level with a constant input). Then N = F_N(sigma_u(N),
// mu_u), every root the grid of N in [1/grid, 1] brackets
// (design/quasilinear_gain_roots.h). sigma_y is the standard deviation of y,
// its RMS about the level when the mean balance holds. N is the fraction of time u spends
// inside the limits that a Gaussian u would give: the prediction of the
// noise-driven saturation. The plant is the linear model (for a nonlinear
// plant, its linearization at the operating point).
#include <optional>
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

struct RandomInputSolution {
  double N = 1.0;
  double mu_u = 0.0;
  double sigma_u = 0.0;
  double sigma_y = 0.0;
  // P(u outside the limits) for a Gaussian u: 1 - N for a quasilinear solution;
  // the Gaussian tail for the linear row, 1 when that loop diverges.
  double saturated_fraction = 0.0;
};

struct RandomInputPrediction {
  double level = 0.0;
  RandomInputSolution linear;                  // N = 1, the mean that holds the level without saturation
  std::vector<RandomInputSolution> solutions;  // descending N
  // The solution continued from the linear loop (largest N); N = 0 and
  // sigma_u = inf when there is none.
  RandomInputSolution principal;
};

struct RandomInputOptions {
  int sub_steps = 10;  // of the load's hold, as the verification's loop simulation
  int computation_delay = 0;
  int grid = 400;
  int bisection_steps = 60;
};

// sigma_u and sigma_y at one N (infinite when the loop is unstable there).
RandomInputSolution RandomInputStatistics(const lti::StateSpace& plant, const DiscreteController& controller,
                                          const RandomInputs& inputs, double N, const RandomInputOptions& options);

// `level` relative to the rest output; plant_dc its DC gain P0.
RandomInputPrediction PredictRandomInputs(const lti::StateSpace& plant, const lti::DcGain& plant_dc,
                                          const DiscreteController& controller, const RandomInputs& inputs,
                                          double level, const RandomInputOptions& options = {});

}  // namespace qlcc::design
