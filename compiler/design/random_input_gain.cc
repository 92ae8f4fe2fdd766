#include "compiler/design/random_input_gain.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "compiler/design/quasilinear_gain_roots.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/stationary_variance.h"
#include "compiler/qlc/coloring_filter.h"
#include "compiler/qlc/stochastic_linearization.h"

namespace qlcc::design {
namespace {

// The plant with the load's filter over one sample (the header's Z model):
// Z_{k+1} = A Z_k + B v_k + W_k, Cov W_k = Q, y_k = C Z_k.
struct SampledPlantWithLoad {
  lti::DiscreteStateSpace plant;  // A, B, C
  Eigen::MatrixXd Q;
};

SampledPlantWithLoad SamplePlantWithLoad(const lti::StateSpace& plant, const std::optional<RandomSignal>& load,
                                         double T, int sub_steps) {
  const int sub = std::max(1, sub_steps);
  const double dt = T / sub;
  const lti::DiscreteStateSpace step = lti::DiscretizeZoh(plant, dt);
  const Eigen::Index np = plant.order();
  Eigen::Index nf = 0;
  Eigen::MatrixXd Af, Qf;
  Eigen::RowVectorXd Cd;
  if (load) {
    const lti::StateSpace filter = qlc::ColoringFilterStateSpace(load->bandwidth);
    const lti::StochasticDiscretization fd = lti::DiscretizeWhiteNoise(filter.A, filter.B, dt);
    nf = filter.order();
    Af = fd.Ad;
    Qf = fd.Qd;
    Cd = load->sigma * filter.C.row(0);
  }
  const Eigen::Index n = np + nf;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  M.topLeftCorner(np, np) = step.A;
  Eigen::VectorXd E = Eigen::VectorXd::Zero(n);
  E.head(np) = step.B.col(0);
  Eigen::MatrixXd QW = Eigen::MatrixXd::Zero(n, n);
  if (nf > 0) {
    M.topRightCorner(np, nf) = step.B.col(0) * Cd;
    M.bottomRightCorner(nf, nf) = Af;
    QW.bottomRightCorner(nf, nf) = Qf;
  }
  // Over the sub-steps: A = M^s, B = sum_i M^i E, Q = sum_i M^i QW M^i'.
  SampledPlantWithLoad out;
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd B = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < sub; ++i) {
    B += power * E;
    Q += power * QW * power.transpose();
    power = M * power;
  }
  out.plant.A = power;
  out.plant.B = B;
  out.plant.C = Eigen::RowVectorXd::Zero(n);
  out.plant.C.leftCols(np) = plant.C.row(0);
  out.plant.D = Eigen::MatrixXd::Zero(1, 1);
  out.plant.sample_time = T;
  out.Q = 0.5 * (Q + Q.transpose());
  return out;
}

}  // namespace

RandomInputSolution RandomInputStatistics(const lti::StateSpace& plant, const DiscreteController& c,
                                          const RandomInputs& inputs, double N, const RandomInputOptions& options) {
  RandomInputSolution out;
  out.N = N;
  const double T = c.sample_time;
  SampledPlantWithLoad pz = SamplePlantWithLoad(plant, inputs.load, T, options.sub_steps);
  if (options.computation_delay == 1) {
    const Eigen::Index n = pz.plant.A.rows();
    pz.plant = lti::WithOneSampleInputDelay(pz.plant);
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n + 1, n + 1);
    Q.topLeftCorner(n, n) = pz.Q;
    pz.Q = Q;
  }
  const Eigen::MatrixXd& Az = pz.plant.A;
  const Eigen::VectorXd Bz = pz.plant.B.col(0);
  const Eigen::RowVectorXd Cz = pz.plant.C.row(0);
  const Eigen::Index nz = Az.rows(), nc = c.order();
  // The sensor noise: coloured (a filter state) or white (a direct input).
  Eigen::Index nn = 0;
  Eigen::MatrixXd An, Qn;
  Eigen::RowVectorXd Cn;
  double white = 0.0;  // std of the white samples
  if (inputs.noise && inputs.noise->bandwidth) {
    const lti::StateSpace filter = qlc::ColoringFilterStateSpace(*inputs.noise->bandwidth);
    const lti::StochasticDiscretization fd = lti::DiscretizeWhiteNoise(filter.A, filter.B, T);
    nn = filter.order();
    An = fd.Ad;
    Qn = fd.Qd;
    Cn = inputs.noise->sigma * filter.C.row(0);
  } else if (inputs.noise) {
    white = inputs.noise->sigma;
  }
  const Eigen::Index n = nz + nc + nn;
  // y_m = Cz Z + n, u = [Dy Cz, Cc, Dy Cn] X + Dy n_white, v = N u.
  Eigen::RowVectorXd cu = Eigen::RowVectorXd::Zero(n);
  cu.head(nz) = c.Dy * Cz;
  cu.segment(nz, nc) = c.Cc;
  if (nn > 0) cu.tail(nn) = c.Dy * Cn;
  Eigen::VectorXd bv = Eigen::VectorXd::Zero(n);  // where v enters
  bv.head(nz) = Bz;
  bv.segment(nz, nc) = c.Bv;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.topLeftCorner(nz, nz) = Az;
  A.block(nz, 0, nc, nz) = c.By * Cz;
  A.block(nz, nz, nc, nc) = c.Ac;
  if (nn > 0) {
    A.block(nz, nz + nc, nc, nn) = c.By * Cn;
    A.bottomRightCorner(nn, nn) = An;
  }
  A += N * bv * cu;
  if (!lti::IsSchur(A, 1e-12)) {
    out.sigma_u = out.sigma_y = kInf;
    return out;
  }
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  Q.topLeftCorner(nz, nz) = pz.Q;
  if (nn > 0) Q.bottomRightCorner(nn, nn) = Qn;
  if (white > 0.0) {
    Eigen::VectorXd g = N * c.Dy * bv;  // the white sample's path into the state
    g.segment(nz, nc) += c.By;
    Q += white * white * g * g.transpose();
  }
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, n);
  C.row(0) = cu;
  C.row(1).head(nz) = Cz;  // y
  Eigen::VectorXd var;
  try {
    var = lti::StationaryOutputVariances(A, Q, C);
  } catch (const NumericalError&) {
    // Poles nearly reciprocal (a loop at the edge of stability): no finite variance.
    out.sigma_u = out.sigma_y = kInf;
    return out;
  }
  out.sigma_u = std::sqrt(var(0) + c.Dy * c.Dy * white * white);
  out.sigma_y = std::sqrt(var(1));
  return out;
}

RandomInputPrediction PredictRandomInputs(const lti::StateSpace& plant, const lti::DcGain& plant_dc,
                                          const DiscreteController& c, const RandomInputs& inputs, double level,
                                          const RandomInputOptions& options) {
  const Saturation& s = c.limits;
  RandomInputPrediction result;
  result.level = level;
  const double mu_d = inputs.load ? inputs.load->mean : 0.0;
  const double target = (plant_dc.infinite || plant_dc.value == 0.0) ? -mu_d : level / plant_dc.value - mu_d;
  auto complete = [&](RandomInputSolution* sol) {
    if (!std::isfinite(sol->sigma_u)) return false;
    sol->mu_u = qlc::MeanForSaturatedMean(s.min, s.max, sol->sigma_u, target);
    if (!std::isfinite(sol->mu_u)) return false;
    const qlc::StochasticLinearization sl = qlc::LinearizeSaturation(s.min, s.max, sol->mu_u, sol->sigma_u);
    sol->saturated_fraction = 1.0 - sl.N;
    return true;
  };
  result.linear = RandomInputStatistics(plant, c, inputs, 1.0, options);
  // Without saturation the mean input is the target itself.
  result.linear.mu_u = target;
  if (!std::isfinite(result.linear.sigma_u)) {
    // The unsaturated loop diverges: u leaves the limits for good.
    result.linear.saturated_fraction = 1.0;
  } else if (result.linear.sigma_u > 0.0) {
    result.linear.saturated_fraction = qlc::NormalCdf((s.min - target) / result.linear.sigma_u) +
                                       qlc::NormalSf((s.max - target) / result.linear.sigma_u);
  } else {
    result.linear.saturated_fraction = (target < s.min || target > s.max) ? 1.0 : 0.0;
  }

  RandomInputSolution sol;
  auto evaluate = [&](double N) {
    sol = RandomInputStatistics(plant, c, inputs, N, options);
    if (!complete(&sol)) return -N;
    return (1.0 - sol.saturated_fraction) - N;
  };
  for (double N : QuasilinearGainRoots(evaluate, options.grid, options.bisection_steps)) {
    evaluate(N);
    result.solutions.push_back(sol);
  }
  if (!result.solutions.empty()) {
    result.principal = result.solutions.front();
  } else {
    result.principal.N = 0.0;
    result.principal.sigma_u = result.principal.sigma_y = kInf;
    result.principal.saturated_fraction = 1.0;
  }
  return result;
}

}  // namespace qlcc::design
