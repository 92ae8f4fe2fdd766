#include "compiler/qlc/monte_carlo.h"

#include "compiler/qlc/gaussian_generator.h"

// How the loop is simulated (the contract is in monte_carlo.h).
//
// All linear dynamics -- the reference and disturbance coloring filters, the
// controller, the plant and the wiring e = r - y between them -- form ONE
// augmented linear system with state z = [x_r; x_d; x_c; x_p]:
//
//   z' = A z + b_v v + b_1 + B_w w,     w = [w_r; w_d] unit white noise
//   u  = c_u z + u_1,                   e = c_e z + e_1,
//
// where b_1 carries the constant means mu_r, mu_d. The only signal that is
// not linear in z is v = sat(u); it is held constant over each step h (zero
// order hold). Over one step the system is then sampled exactly:
//
//   z_{k+1} = Phi z_k + Gamma_v v_k + gamma_1 + G n_k,   n_k ~ N(0, I)
//
// with (Phi, [Gamma_v gamma_1]) the zero-order-hold discretization and
// G G^T = Qd the exact covariance of the noise accumulated over the step
// (Van Loan, lti::DiscretizeWhiteNoise). Compared with holding every signal
// between blocks, this leaves a single sample-and-hold in the loop (on v),
// whose error is O(h) with h = step_fraction / (fastest rate of the loop).
//
// Step h: step_fraction / max |lambda| over the eigenvalues of the open loop
// (N = 0: filters, controller and plant running free, the saturated regime)
// and of the linear closed loop (N = 1). Time scale of the statistics:
// T_slow = 1 / min |Re lambda| over the stable eigenvalues of the linear
// closed loop (which include the filters' poles). Burn-in and horizon are
// multiples of T_slow.
//
// Length and accuracy: for a Gaussian process with correlation time tau the
// relative standard error of a standard deviation estimated over a time T is
// about sqrt(tau / (2 T)), so the default horizon of 20000 T_slow gives a
// 95 % half-width of about 1.96 sqrt(1 / 40000) ~ 1 % on sigma_u when
// tau ~ T_slow. The half-width actually achieved is reported (batch means),
// so a caller never has to trust this estimate. Cost: about
// 1e6 * (T_slow * fastest rate) steps with the default options.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/coloring_filter.h"

namespace qlcc::qlc {

namespace {

bool HasNoise(const std::optional<RandomSignal>& s) { return s && s->sigma != 0.0; }

void CheckNoiseBandwidth(const std::optional<RandomSignal>& s, const char* what) {
  if (!HasNoise(s)) return;
  if (!(s->bandwidth > 0.0) || !std::isfinite(s->bandwidth)) {
    throw NumericalError(fmt::format("Monte Carlo: the {} has sigma = {} but its coloring filter "
                                     "bandwidth is {} rad/s",
                                     what, s->sigma, s->bandwidth),
                         "give the random signal a positive bandwidth");
  }
}

// Two-sided 95 % quantile of Student's t with dof degrees of freedom, from
// the Cornish-Fisher expansion about the normal quantile (Abramowitz and
// Stegun 26.7.5); error below 1e-3 for dof >= 3, exact values for dof 1, 2.
double StudentT975(int dof) {
  if (dof <= 0) return std::numeric_limits<double>::infinity();
  if (dof == 1) return 12.7062047362;
  if (dof == 2) return 4.30265272975;
  const double z = 1.959963984540054;
  const double n = dof, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z, z9 = z7 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n) +
         (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) / (92160 * n * n * n * n);
}

// Sums of one signal over one batch, shifted by a constant (the burn-in mean)
// so that the variance from sums of squares does not cancel catastrophically.
struct Moments {
  double sum = 0.0, sum_sq = 0.0;
  void Add(double x) {
    sum += x;
    sum_sq += x * x;
  }
};

}  // namespace

MonteCarloEstimate BatchMeansEstimate(const std::vector<double>& per_batch, double overall) {
  MonteCarloEstimate est;
  est.mean = overall;
  const int b = static_cast<int>(per_batch.size());
  if (b < 2) {
    est.half_width_95 = std::numeric_limits<double>::infinity();
    return est;
  }
  double mean = 0.0;
  for (double x : per_batch) mean += x;
  mean /= b;
  double var = 0.0;
  for (double x : per_batch) var += (x - mean) * (x - mean);
  var /= (b - 1);
  est.half_width_95 = StudentT975(b - 1) * std::sqrt(var / b);
  return est;
}

MonteCarloResult SimulateSaturatedLoop(const lti::TransferFunction& plant,
                                       const lti::TransferFunction& controller,
                                       const Saturation& saturation,
                                       const std::optional<RandomSignal>& reference,
                                       const std::optional<RandomSignal>& disturbance,
                                       const MonteCarloOptions& options) {
  if (!(saturation.min < saturation.max)) {
    throw NumericalError(fmt::format("Monte Carlo: empty saturation interval [{}, {}]",
                                     saturation.min, saturation.max),
                         "the actuator limits must satisfy min < max");
  }
  if (!(options.step_fraction > 0.0) || options.batches < 2 ||
      !(options.horizon_time_constants > 0.0) || !(options.burn_in_time_constants >= 0.0)) {
    throw NumericalError("Monte Carlo: invalid options (need step_fraction > 0, batches >= 2, "
                         "horizon > 0, burn-in >= 0)",
                         "use the defaults of MonteCarloOptions");
  }
  CheckNoiseBandwidth(reference, "reference");
  CheckNoiseBandwidth(disturbance, "disturbance");

  const lti::StateSpace p = lti::ToStateSpace(plant);
  const lti::StateSpace c = lti::ToStateSpace(controller);
  if (p.D.size() > 0 && p.D(0, 0) != 0.0) {
    throw NumericalError("Monte Carlo: the plant has a direct feedthrough, which closes an "
                         "algebraic loop through the saturation",
                         "model the actuator or sensor dynamics so that the plant is strictly "
                         "proper");
  }
  const double mu_r = reference ? reference->mean : 0.0;
  const double sigma_r = HasNoise(reference) ? reference->sigma : 0.0;
  const double mu_d = disturbance ? disturbance->mean : 0.0;
  const double sigma_d = HasNoise(disturbance) ? disturbance->sigma : 0.0;

  // Layout of z.
  // The coloring filters are third order (qlc/coloring_filter.h).
  const int nr = HasNoise(reference) ? 3 : 0;
  const int nd = HasNoise(disturbance) ? 3 : 0;
  const int nc = c.order(), np = p.order();
  const int ir = 0, id = nr, ic = nr + nd, ip = nr + nd + nc;
  const int n = ip + np;
  const int nw = (nr ? 1 : 0) + (nd ? 1 : 0);

  const double dc = c.D.size() > 0 ? c.D(0, 0) : 0.0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd Bg = Eigen::MatrixXd::Zero(n, 2);  // columns: v, constant 1
  Eigen::MatrixXd Bw = Eigen::MatrixXd::Zero(n, std::max(nw, 1));
  Eigen::RowVectorXd ce = Eigen::RowVectorXd::Zero(n);  // e = ce z + mu_r
  int w_col = 0;
  if (nr) {
    const lti::StateSpace f = ColoringFilterStateSpace(reference->bandwidth);
    A.block(ir, ir, 3, 3) = f.A;
    Bw.block(ir, w_col++, 3, 1) = f.B;
    ce.segment(ir, 3) = sigma_r * f.C.row(0);
  }
  if (nd) {
    const lti::StateSpace f = ColoringFilterStateSpace(disturbance->bandwidth);
    A.block(id, id, 3, 3) = f.A;
    Bw.block(id, w_col++, 3, 1) = f.B;
    // d = mu_d + sigma_d C_f x_d enters the plant input.
    A.block(ip, id, np, 3) = sigma_d * p.B * f.C;
  }
  ce.segment(ip, np) = -p.C.row(0);
  // Controller driven by e, plant driven by v (+ d).
  A.block(ic, ic, nc, nc) = c.A;
  A.block(ic, 0, nc, n) += c.B.col(0) * ce;
  A.block(ip, ip, np, np) = p.A;
  Bg.block(ip, 0, np, 1) = p.B.col(0);
  Bg.block(ic, 1, nc, 1) = c.B.col(0) * mu_r;
  Bg.block(ip, 1, np, 1) = p.B.col(0) * mu_d;
  Eigen::RowVectorXd cu = dc * ce;  // u = cu z + dc mu_r
  if (nc) cu.segment(ic, nc) += c.C.row(0);
  const double u1 = dc * mu_r, e1 = mu_r;

  // Time scales.
  const Eigen::VectorXcd open_poles = lti::SchurEigenvalues(A);
  const Eigen::MatrixXd A_closed = A + Bg.col(0) * cu;
  const Eigen::VectorXcd closed_poles =
      lti::SchurEigenvalues(A_closed);
  double fastest = 0.0, slowest_decay = std::numeric_limits<double>::infinity();
  for (const auto& l : open_poles) fastest = std::max(fastest, std::abs(l));
  for (const auto& l : closed_poles) {
    fastest = std::max(fastest, std::abs(l));
    if (l.real() < 0.0) slowest_decay = std::min(slowest_decay, -l.real());
  }
  if (!(fastest > 0.0) || !std::isfinite(slowest_decay)) {
    throw NumericalError("Monte Carlo: the loop has no stable mode to set a time scale (the "
                         "linear loop at N = 1 is unstable and there is no random input)",
                         "stabilize the linear loop first");
  }
  const double h = options.step_fraction / fastest;
  const double t_slow = 1.0 / slowest_decay;
  const double burn_steps_d = std::ceil(options.burn_in_time_constants * t_slow / h);
  const double steps_per_batch_d =
      std::ceil(options.horizon_time_constants * t_slow / h / options.batches);
  constexpr double kMaxSteps = 2e9;
  if (burn_steps_d + steps_per_batch_d * options.batches > kMaxSteps) {
    throw NumericalError(
        fmt::format("Monte Carlo: {:.3g} steps needed (step {:.3g} s from the fastest rate {:.3g} "
                    "rad/s, time scale {:.3g} s from the slowest decay {:.3g} 1/s)",
                    burn_steps_d + steps_per_batch_d * options.batches, h, fastest, t_slow,
                    slowest_decay),
        "lower horizon_time_constants or raise step_fraction");
  }
  const std::int64_t burn_steps = static_cast<std::int64_t>(burn_steps_d);
  const std::int64_t steps_per_batch = std::max<std::int64_t>(2, std::int64_t(steps_per_batch_d));

  // Exact sampling over one step.
  lti::StateSpace held{A, Bg, Eigen::MatrixXd::Zero(1, n), Eigen::MatrixXd::Zero(1, 2)};
  const lti::DiscreteStateSpace zoh = lti::DiscretizeZoh(held, h);
  const Eigen::MatrixXd Phi = zoh.A;
  const Eigen::VectorXd gamma_v = zoh.B.col(0);
  const Eigen::VectorXd gamma_1 = zoh.B.col(1);
  // G with G G^T = Qd from the eigen-decomposition (Qd is positive
  // semidefinite and badly conditioned, ~h^(2k+1) along the k-th integrator
  // of the chain, so Cholesky may fail); directions below 1e-15 of the
  // largest variance are dropped: their effect on the state is below 1e-7
  // relative per step.
  Eigen::MatrixXd G(n, 0);
  if (nw > 0) {
    const lti::StochasticDiscretization sd = lti::DiscretizeWhiteNoise(A, Bw, h);
    const Eigen::MatrixXd Qd = 0.5 * (sd.Qd + sd.Qd.transpose());
    const lti::SymmetricEigenPairs eig = lti::SymmetricEigenDecomposition(Qd);
    const Eigen::VectorXd& lambda = eig.values;
    const double lambda_max = lambda.maxCoeff();
    std::vector<int> keep;
    for (int i = 0; i < n; ++i)
      if (lambda[i] > 1e-15 * lambda_max) keep.push_back(i);
    G.resize(n, static_cast<Eigen::Index>(keep.size()));
    for (std::size_t j = 0; j < keep.size(); ++j)
      G.col(static_cast<Eigen::Index>(j)) =
          eig.vectors.col(keep[j]) * std::sqrt(lambda[keep[j]]);
  }
  const Eigen::Index ng = G.cols();

  GaussianGenerator gauss(options.seed);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n), z_next(n), noise(ng);
  auto advance = [&](double v) {
    for (Eigen::Index j = 0; j < ng; ++j) noise[j] = gauss.Next();
    z_next.noalias() = Phi * z;
    z_next += gamma_v * v + gamma_1;
    if (ng) z_next.noalias() += G * noise;
    z.swap(z_next);
  };
  auto diverged = [](const char* when) {
    throw NumericalError(fmt::format("Monte Carlo: the simulated loop diverged ({})", when),
                         "the saturated loop is unstable: check the linear loop at N = 1 and "
                         "reduce the controller gain");
  };
  auto check_finite = [&](const char* when) {
    if (!z.allFinite()) diverged(when);
  };

  // Burn-in; its statistics set the shift of the sums and the histogram range.
  Moments burn_u;
  for (std::int64_t k = 0; k < burn_steps; ++k) {
    const double u = cu.dot(z) + u1;
    burn_u.Add(u);
    advance(std::clamp(u, saturation.min, saturation.max));
  }
  check_finite("burn-in");
  double shift_u = 0.0, spread_u = 0.0;
  if (burn_steps > 1) {
    shift_u = burn_u.sum / burn_steps;
    spread_u = std::sqrt(std::max(0.0, burn_u.sum_sq / burn_steps - shift_u * shift_u));
  }
  const double shift_e = e1;

  constexpr int kBins = 64;
  const double half_range = spread_u > 0.0 ? 6.0 * spread_u : 1.0;
  const double hist_lo = shift_u - half_range, hist_hi = shift_u + half_range;
  const double bin_width = (hist_hi - hist_lo) / kBins;
  std::vector<std::int64_t> counts(kBins, 0);

  std::vector<double> batch_sigma_u, batch_mu_u, batch_sigma_e, batch_mu_e;
  Moments total_u, total_e;
  std::int64_t saturated = 0;
  for (int b = 0; b < options.batches; ++b) {
    Moments mu_, me_;
    for (std::int64_t k = 0; k < steps_per_batch; ++k) {
      const double u = cu.dot(z) + u1;
      const double e = ce.dot(z) + e1;
      if (!std::isfinite(u)) diverged("u is not finite");
      mu_.Add(u - shift_u);
      me_.Add(e - shift_e);
      if (u < saturation.min || u > saturation.max) ++saturated;
      // Outliers beyond 6 burn-in standard deviations go to the end bins.
      const int bin = static_cast<int>(std::clamp(std::floor((u - hist_lo) / bin_width), 0.0,
                                                  static_cast<double>(kBins - 1)));
      ++counts[bin];
      advance(std::clamp(u, saturation.min, saturation.max));
    }
    check_finite("after a batch");
    const double m = static_cast<double>(steps_per_batch);
    auto sd = [m](const Moments& s) {
      return std::sqrt(std::max(0.0, (s.sum_sq - s.sum * s.sum / m) / (m - 1.0)));
    };
    batch_mu_u.push_back(shift_u + mu_.sum / m);
    batch_mu_e.push_back(shift_e + me_.sum / m);
    batch_sigma_u.push_back(sd(mu_));
    batch_sigma_e.push_back(sd(me_));
    total_u.sum += mu_.sum;
    total_u.sum_sq += mu_.sum_sq;
    total_e.sum += me_.sum;
    total_e.sum_sq += me_.sum_sq;
  }

  MonteCarloResult result;
  const std::int64_t samples = steps_per_batch * options.batches;
  const double ms = static_cast<double>(samples);
  auto pooled_sd = [ms](const Moments& s) {
    return std::sqrt(std::max(0.0, (s.sum_sq - s.sum * s.sum / ms) / (ms - 1.0)));
  };
  result.sigma_u = BatchMeansEstimate(batch_sigma_u, pooled_sd(total_u));
  result.sigma_e = BatchMeansEstimate(batch_sigma_e, pooled_sd(total_e));
  result.mu_u = BatchMeansEstimate(batch_mu_u, shift_u + total_u.sum / ms);
  result.mu_e = BatchMeansEstimate(batch_mu_e, shift_e + total_e.sum / ms);
  result.saturated_fraction = static_cast<double>(saturated) / ms;
  result.N_effective = 1.0 - result.saturated_fraction;
  result.samples = samples;
  result.step = h;
  result.seed = options.seed;
  result.u_histogram_edges.resize(kBins + 1);
  for (int i = 0; i <= kBins; ++i) result.u_histogram_edges[i] = hist_lo + i * bin_width;
  result.u_histogram_counts = std::move(counts);
  return result;
}

}  // namespace qlcc::qlc
