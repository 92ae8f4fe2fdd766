#include "compiler/design/adrc_design.h"

#include <cmath>
#include <string>

#include "compiler/design/sampled_closed_loop.h"
#include "compiler/design/servo_design.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/pole_placement.h"

namespace qlcc::design {
namespace {

double Binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

// One attempt at a given observer ratio.
AdrcDesign DesignAtRatio(const lti::TransferFunction& plant_tf, const lti::StateSpace& plant_ss, double T,
                         const Saturation& limits, double wc, double b0, double ratio, bool computation_delay) {
  const int n = lti::RelativeDegree(plant_tf);
  const int ne = n + 1;
  AdrcDesign d;
  d.relative_degree = n;
  d.b0 = b0;
  d.wc = wc;
  d.wo = ratio * wc;
  d.observer_bandwidth_ratio = ratio;
  d.k.resize(n);
  for (int j = 1; j <= n; ++j) d.k(j - 1) = Binomial(n, j - 1) * std::pow(wc, n - j + 1);
  d.l_continuous.resize(ne);
  for (int i = 1; i <= ne; ++i) d.l_continuous(i - 1) = Binomial(ne, i) * std::pow(d.wo, i);

  Eigen::MatrixXd Ae = Eigen::MatrixXd::Zero(ne, ne);
  for (int i = 0; i + 1 < ne; ++i) Ae(i, i + 1) = 1.0;
  Eigen::VectorXd Be = Eigen::VectorXd::Zero(ne);
  Be(n - 1) = b0;
  Eigen::RowVectorXd Ce = Eigen::RowVectorXd::Zero(ne);
  Ce(0) = 1.0;
  Eigen::RowVectorXd Kz(ne);
  Kz.head(n) = d.k.transpose();
  Kz(n) = 1.0;

  // Continuous controller, inputs [r, y, v], output u:
  // z' = (Ae - Lc Ce) z + Lc y + Be v,  u = (k1 r - Kz z)/b0.
  lti::StateSpace cc;
  cc.A = Ae - d.l_continuous * Ce;
  cc.B = Eigen::MatrixXd::Zero(ne, 3);
  cc.B.col(1) = d.l_continuous;
  cc.B.col(2) = Be;
  cc.C = -Kz / b0;
  cc.D = Eigen::MatrixXd::Zero(1, 3);
  cc.D(0, 0) = d.k(0) / b0;
  d.continuous_controller = cc;

  // Exact ZOH of the ESO model and the current-form gain.
  lti::StateSpace eso{Ae, Be, Ce, Eigen::MatrixXd::Zero(1, 1)};
  const lti::DiscreteStateSpace eso_d = lti::DiscretizeZoh(eso, T);
  const Eigen::MatrixXd& Phi = eso_d.A;
  const Eigen::VectorXd Gamma = eso_d.B.col(0);
  const Eigen::VectorXcd zo = Eigen::VectorXcd::Constant(ne, std::exp(-d.wo * T));
  const Eigen::MatrixXd CPhi = Ce * Phi;
  d.L = lti::PlacePoles(Phi.transpose(), CPhi.transpose(), zo).transpose().col(0);
  d.achieved_observer_poles_z = lti::Eigenvalues(Phi - d.L * CPhi);

  const Eigen::MatrixXd I_LC = Eigen::MatrixXd::Identity(ne, ne) - d.L * Ce;
  DiscreteController& c = d.controller;
  c.architecture = Architecture::kAdrc;
  c.sample_time = T;
  c.limits = limits;
  c.Cc = -(Kz / b0) * I_LC;
  c.Dr = d.k(0) / b0;
  c.Dy = -(Kz * d.L)(0) / b0;
  c.Ac = Phi * I_LC;
  c.Br = Eigen::VectorXd::Zero(ne);
  c.By = Phi * d.L;
  c.Bv = Gamma;

  const lti::DiscreteStateSpace plant_zoh = lti::DiscretizeZoh(plant_ss, T);
  const RestPoint rest = SampledRestPointPerUnitOutput(plant_zoh);
  c.init_per_y = Eigen::VectorXd::Zero(ne);
  c.init_per_y(0) = 1.0;
  c.init_per_y(n) = -b0 * rest.u;
  c.state_names.clear();
  for (int i = 0; i < ne; ++i) c.state_names.push_back("z" + std::to_string(i + 1));

  // The loops with the real plant.
  d.closed_loop_poles_s = lti::Eigenvalues(ContinuousClosedLoop(plant_ss, cc, 1.0).A);
  // The sampled loop as it runs: with a computation delay the plant sees
  // each command one sample late.
  const lti::DiscreteStateSpace seen = computation_delay ? lti::WithOneSampleInputDelay(plant_zoh) : plant_zoh;
  d.closed_loop_poles_z = lti::Eigenvalues(SampledClosedLoop(seen, c, 1.0).A);
  d.stable =
      lti::IsHurwitz(ContinuousClosedLoop(plant_ss, cc, 1.0).A) && lti::IsSchur(SampledClosedLoop(seen, c, 1.0).A);
  return d;
}

}  // namespace

AdrcDesign DesignAdrc(const lti::TransferFunction& plant_tf, const lti::StateSpace& plant_ss,
                      double sample_time, const Saturation& limits, double wc,
                      const AdrcOptions& options) {
  const int n = lti::RelativeDegree(plant_tf);
  if (n < 1) {
    throw NumericalError("ADRC needs a strictly proper plant (relative degree >= 1)");
  }
  const double b0 = options.b0 ? *options.b0 : lti::HighFrequencyGain(plant_tf);
  if (b0 == 0.0 || !std::isfinite(b0)) {
    throw NumericalError("ADRC: b0 must be a non-zero finite number",
                         "set controller.b0 to the plant's high-frequency gain");
  }
  if (!(wc > 0.0) || !(sample_time > 0.0)) {
    throw NumericalError("ADRC: wc and the sample time must be positive");
  }
  double ratio = options.observer_bandwidth_ratio;
  AdrcDesign d = DesignAtRatio(plant_tf, plant_ss, sample_time, limits, wc, b0, ratio, options.computation_delay);
  while (!d.stable) {
    ratio *= options.ratio_growth;
    if (ratio > options.max_observer_bandwidth_ratio) {
      // Report the least stable eigenvalue of the sampled loop at the last ratio.
      std::complex<double> worst = d.closed_loop_poles_z(0);
      for (Eigen::Index i = 0; i < d.closed_loop_poles_z.size(); ++i) {
        if (std::abs(d.closed_loop_poles_z(i)) > std::abs(worst)) worst = d.closed_loop_poles_z(i);
      }
      throw NumericalError(
          "ADRC with wc = " + std::to_string(wc) + " and b0 = " + std::to_string(b0) +
              " does not stabilize the real plant for any observer ratio up to " +
              std::to_string(options.max_observer_bandwidth_ratio) +
              " (sampled-loop eigenvalue " + lti::FormatEigenvalue(worst) + ")",
          "try another wc, check the sign of b0, or use the servo architecture");
    }
    d = DesignAtRatio(plant_tf, plant_ss, sample_time, limits, wc, b0, ratio, options.computation_delay);
  }
  return d;
}

}  // namespace qlcc::design
