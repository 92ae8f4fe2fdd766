#include "compiler/design/sampled_quasilinear_gain.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/design/adrc_design.h"
#include "compiler/lti/discretize.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

// The stationary variances c P c' of x+ = A x + w, E[w w'] = Q, as the sum
// of the impulse response sum_k (c A^k) Q (c A^k)', propagated and summed in
// binary128 (113-bit significand): a second method, in a precision where
// the ESO's spread of scales (states near 1e7 against 1e-3) costs nothing
// of the 1e-10 the test asks for. Stops when a term is below 1e-30 of the
// sum ten times in a row (the tail is geometric in the largest pole modulus).
double ImpulseResponseVariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, const Eigen::RowVectorXd& c) {
  using quad = __float128;
  const Eigen::Index n = A.rows();
  std::vector<quad> w(c.data(), c.data() + n), next(n);
  quad sum = 0;
  int small = 0;
  for (long k = 0; k < 10'000'000 && small < 10; ++k) {
    quad term = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      quad qi = 0;
      for (Eigen::Index j = 0; j < n; ++j) qi += static_cast<quad>(Q(i, j)) * w[j];
      term += w[i] * qi;
    }
    sum += term;
    small = (term < sum * static_cast<quad>(1e-30)) ? small + 1 : 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      quad s = 0;
      for (Eigen::Index i = 0; i < n; ++i) s += w[i] * static_cast<quad>(A(i, j));
      next[j] = s;
    }
    w.swap(next);
  }
  return static_cast<double>(sum);
}

// The maglev's ADRC (plant in mm, wc = 120 rad/s, wo = 900 rad/s, T = 0.2
// ms): the loop whose quasilinear figures a Lyapunov solve of the raw
// cascade gets wrong by 1e-6 relative. sigma_u and sigma_e of
// SampledLoopStatistics must match the impulse-response sum of the same
// loop (BuildSampledReferenceLoop: the sampled reference filter and
// SampledClosedLoop(N)) to 1e-10 at the linear loop and at
// saturated gains down to the edge of stability (N = 0.1 is unstable).
TEST(SampledQuasilinearGain, AdrcLoopVarianceMatchesTheImpulseResponseSum) {
  const auto g = testing::MaglevMm();
  const double T = 0.0002;
  AdrcOptions o;
  o.observer_bandwidth_ratio = 7.5;
  const AdrcDesign d = DesignAdrc(g, lti::ToStateSpace(g), T, {-1.2, 10.8}, 120.0, o);
  ASSERT_TRUE(d.stable);
  const lti::DiscreteStateSpace plant_zoh = lti::DiscretizeZoh(lti::ToStateSpace(g), T);
  RandomSignal reference;
  reference.sigma = 0.7;
  reference.bandwidth = 30.0;

  for (const double N : {1.0, 0.8, 0.6, 0.4, 0.2}) {
    const SampledReferenceLoop loop = BuildSampledReferenceLoop(plant_zoh, d.controller, reference, N);
    const SampledQuasilinearSolution s = SampledLoopStatistics(plant_zoh, d.controller, reference, N);
    const double want_u = std::sqrt(ImpulseResponseVariance(loop.A, loop.Q, loop.C.row(0)));
    const double want_e = std::sqrt(ImpulseResponseVariance(loop.A, loop.Q, loop.C.row(1)));
    EXPECT_NEAR(s.sigma_u, want_u, 1e-10 * want_u) << "N = " << N;
    EXPECT_NEAR(s.sigma_e, want_e, 1e-10 * want_e) << "N = " << N;
  }
}

}  // namespace
}  // namespace qlcc::design
