#pragma once
// Adaptive explicit Runge-Kutta integration of x' = f(t, x): the embedded
// Dormand-Prince 5(4) pair (Dormand & Prince 1980; Hairer, Norsett & Wanner,
// "Solving ODEs I", section II.4 and II.5, code DOPRI5), advancing with the
// 5th-order solution (local extrapolation) and controlling the step with the
// embedded 4th-order error estimate:
//
//   err = sqrt( (1/n) sum_i ( e_i / (atol + rtol max(|x_i|, |x_new,i|)) )^2 )
//
// a step is accepted when err <= 1; the next step is
// h * clamp(safety * err^(-1/5), min_factor, max_factor) (no growth right
// after a rejection). First Same As Last: 6 evaluations per accepted step.
// The integrator lands exactly on the end of each Integrate() call, so a
// piecewise-constant input (ZOH) is integrated interval by interval with no
// step straddling a switch; the step size carries over between calls.
#include <functional>
#include <limits>

#include <Eigen/Dense>

namespace qlcc::verify {

// dxdt = f(t, x); dxdt is sized like x on entry.
using OdeFunction = std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dxdt)>;

struct RungeKuttaOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-12;  // same for every component (scale the states)
  double initial_step = 0.0;          // 0: Hairer's starting-step estimate
  double max_step = std::numeric_limits<double>::infinity();
  long max_steps = 1000000;           // accepted + rejected, per Integrate() call
  double safety = 0.9;
  double min_factor = 0.2;            // bounds on the step change per step
  double max_factor = 10.0;
};

struct RungeKuttaStats {
  long accepted = 0;
  long rejected = 0;
  long evaluations = 0;  // of f
};

class DormandPrince45 {
 public:
  explicit DormandPrince45(RungeKuttaOptions options = {});

  // Integrates x(t0) -> x(t1), t1 > t0, in place. Throws NumericalError when
  // the step size underflows (a singularity, e.g. a division by zero in f,
  // or a stiff problem) or max_steps is exceeded; x is then unchanged.
  void Integrate(const OdeFunction& f, double t0, double t1, Eigen::VectorXd* x);

  // Forget the step size (the next call estimates a new one).
  void ResetStepSize() { step_ = 0.0; }
  double step_size() const { return step_; }
  const RungeKuttaStats& stats() const { return stats_; }
  const RungeKuttaOptions& options() const { return options_; }

 private:
  double InitialStep(const OdeFunction& f, double t0, double t1, const Eigen::VectorXd& x,
                     const Eigen::VectorXd& f0);
  double ErrorNorm(const Eigen::VectorXd& error, const Eigen::VectorXd& x, const Eigen::VectorXd& x_new) const;

  RungeKuttaOptions options_;
  RungeKuttaStats stats_;
  double step_ = 0.0;  // proposal for the next step; 0 = none yet
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, k7_, stage_, x_new_, error_;
};

}  // namespace qlcc::verify
