#include "compiler/verify/runge_kutta.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {
namespace {

// Dormand-Prince 5(4) tableau (Hairer, Norsett & Wanner, table II.5.2).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
// 5th-order weights (= the last stage row: FSAL).
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// b - b_hat (5th minus 4th order weights): the local error estimate.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

}  // namespace

DormandPrince45::DormandPrince45(RungeKuttaOptions options) : options_(options) {}

double DormandPrince45::ErrorNorm(const Eigen::VectorXd& error, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& x_new) const {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double scale = options_.absolute_tolerance +
                         options_.relative_tolerance * std::max(std::abs(x(i)), std::abs(x_new(i)));
    const double r = error(i) / scale;
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(x.size(), 1)));
}

// Hairer, Norsett & Wanner, section II.4 ("Starting step size"): a step whose
// explicit Euler error estimate is about the tolerance.
double DormandPrince45::InitialStep(const OdeFunction& f, double t0, double t1, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& f0) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(x.size());
  // Norms scaled by sc_i = atol + rtol |x_i|.
  const double d0 = ErrorNorm(x, x, zero);
  const double d1 = ErrorNorm(f0, x, zero);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min({h0, t1 - t0, options_.max_step});
  stage_ = x + h0 * f0;
  f(t0 + h0, stage_, k2_);
  ++stats_.evaluations;
  const double d2 = ErrorNorm(k2_ - f0, x, zero) / h0;  // ~ |x''| / sc
  const double dmax = std::max(d1, d2);
  // h^(p+1) max(d1, d2) = 0.01 with p = 4.
  double h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 1.0 / 5.0);
  if (!std::isfinite(h1)) h1 = h0;
  return std::min({100 * h0, h1, options_.max_step});
}

void DormandPrince45::Integrate(const OdeFunction& f, double t0, double t1, Eigen::VectorXd* x_inout) {
  if (!(t1 > t0)) throw NumericalError(fmt::format("Integrate: t1 = {} is not after t0 = {}", t1, t0));
  const Eigen::Index n = x_inout->size();
  for (Eigen::VectorXd* v : {&k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &stage_, &x_new_, &error_})
    if (v->size() != n) v->resize(n);
  Eigen::VectorXd x = *x_inout;

  // A fresh derivative at the start of every call: the caller may have
  // changed the input held in f since the last call.
  f(t0, x, k1_);
  ++stats_.evaluations;
  if (!k1_.allFinite())
    throw NumericalError(fmt::format("the derivative is not finite at t = {} (the state left the domain "
                                     "of the equations)", t0),
                         "check the operating point and the size of the input");
  double h = step_ > 0.0 ? step_ : (options_.initial_step > 0.0 ? options_.initial_step
                                                                 : InitialStep(f, t0, t1, x, k1_));
  h = std::min(h, options_.max_step);
  double t = t0;
  bool last_rejected = false;
  long steps = 0;
  while (t < t1) {
    if (++steps > options_.max_steps)
      throw NumericalError(fmt::format("more than {} Runge-Kutta steps between t = {} and {}",
                                       options_.max_steps, t0, t1),
                           "the plant is stiff or the tolerance too tight: relax relative_tolerance");
    // Land exactly on t1; stretch a step that would leave a sliver.
    const double proposal = h;
    const bool final_step = t + 1.01 * h >= t1;
    if (final_step) h = t1 - t;
    const double min_step = 16 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t), std::abs(t1));
    if (h < min_step)
      throw NumericalError(fmt::format("the Runge-Kutta step size underflowed at t = {} (step {:.3g})", t, h),
                           "the state approaches a singularity of the equations (a division by zero) "
                           "or diverges");

    stage_ = x + h * (a21 * k1_);
    f(t + c2 * h, stage_, k2_);
    stage_ = x + h * (a31 * k1_ + a32 * k2_);
    f(t + c3 * h, stage_, k3_);
    stage_ = x + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
    f(t + c4 * h, stage_, k4_);
    stage_ = x + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
    f(t + c5 * h, stage_, k5_);
    stage_ = x + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
    f(t + h, stage_, k6_);
    x_new_ = x + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
    f(t + h, x_new_, k7_);
    stats_.evaluations += 6;
    error_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
    const double err = ErrorNorm(error_, x, x_new_);

    if (std::isfinite(err) && err <= 1.0 && x_new_.allFinite() && k7_.allFinite()) {
      ++stats_.accepted;
      t = final_step ? t1 : t + h;
      x = x_new_;
      k1_.swap(k7_);  // FSAL
      double factor = err == 0.0 ? options_.max_factor : options_.safety * std::pow(err, -0.2);
      factor = std::clamp(factor, options_.min_factor, last_rejected ? 1.0 : options_.max_factor);
      double next = h * factor;
      // A final step shortened to land on t1 says little about the step the
      // solution allows: keep the earlier proposal for the next call.
      if (final_step && h < proposal) next = std::max(next, proposal);
      h = std::min(next, options_.max_step);
      last_rejected = false;
    } else {
      ++stats_.rejected;
      const double factor = std::isfinite(err)
                                ? std::clamp(options_.safety * std::pow(err, -0.2), options_.min_factor, 1.0)
                                : options_.min_factor;
      h *= factor;
      last_rejected = true;
    }
  }
  step_ = h;
  *x_inout = x;
}

}  // namespace qlcc::verify
