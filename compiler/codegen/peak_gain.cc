#include "compiler/codegen/peak_gain.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::codegen {
namespace {

struct Horizon {
  double spectral_radius = 0.0;
  double stable_radius = 0.0;  // largest |lambda| below the margin
  bool has_marginal = false;
};

Horizon AnalyzeModes(const Eigen::MatrixXd& A, double margin) {
  Horizon h;
  if (A.rows() == 0) return h;
  Eigen::VectorXcd lambda = lti::SchurEigenvalues(A);
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const double modulus = std::abs(lambda(i));
    h.spectral_radius = std::max(h.spectral_radius, modulus);
    if (modulus >= 1.0 - margin) {
      h.has_marginal = true;
    } else {
      h.stable_radius = std::max(h.stable_radius, modulus);
    }
  }
  return h;
}

// Steps after which the stable modes have decayed to the tolerance (times 4
// for the polynomial factor of repeated eigenvalues), at least 64.
int HorizonSteps(const Horizon& h, const PeakGainOptions& options) {
  if (h.stable_radius <= 0.0) return 64;
  const double decay = std::log(options.relative_tolerance) / std::log(h.stable_radius);
  const double steps = 4.0 * decay + 64.0;
  return steps > options.max_steps ? options.max_steps : static_cast<int>(steps);
}

// Sums |A^k W| (columns of W) row by row and decides per row whether the sum
// converged: the last samples' magnitude, extrapolated geometrically with the
// stable radius, is below the tolerance of the row's sum.
void SumAbsImpulse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W,
                   const PeakGainOptions& options, bool peak_only, Eigen::MatrixXd* total,
                   Eigen::Array<bool, Eigen::Dynamic, 1>* converged, int* steps,
                   double* radius) {
  const Horizon h = AnalyzeModes(A, options.stability_margin);
  *radius = h.spectral_radius;
  const Eigen::Index n = A.rows();
  *total = Eigen::MatrixXd::Zero(n, W.cols());
  converged->setConstant(n, true);
  if (n == 0) return;
  const int horizon = HorizonSteps(h, options);
  Eigen::MatrixXd sample = W;
  Eigen::VectorXd recent = Eigen::VectorXd::Zero(n);  // max |sample| over the last block
  const int block = 32;
  int k = 0;
  for (; k < horizon; ++k) {
    if (peak_only) {
      *total = total->cwiseMax(sample.cwiseAbs());
    } else {
      *total += sample.cwiseAbs();
    }
    if (k >= horizon - block) recent = recent.cwiseMax(sample.cwiseAbs().rowwise().maxCoeff());
    sample = A * sample;
  }
  *steps = k;
  const double tail_factor = h.stable_radius < 1.0 ? 1.0 / (1.0 - h.stable_radius) : 1e300;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double row_sum = total->row(i).maxCoeff();
    // The free response's peak needs no convergence test: rows reached by a
    // marginal mode have an infinite gain anyway, which the caller adds.
    if (peak_only) continue;
    const double tail = recent(i) * tail_factor;
    const bool row_ok = tail <= options.relative_tolerance * (1.0 + row_sum) * 1e3;
    if (!row_ok) {
      if (!h.has_marginal) {
        throw NumericalError(
            fmt::format("peak-to-peak gain of state {} did not converge in {} steps "
                        "(spectral radius {:.17g})", i, k, h.spectral_radius),
            "the controller matrix is badly conditioned; check the design's discretization");
      }
      (*converged)(i) = false;
      total->row(i).setConstant(std::numeric_limits<double>::infinity());
    }
  }
}

}  // namespace

PeakGainResult ComputePeakToPeakGains(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const PeakGainOptions& options) {
  PeakGainResult result;
  SumAbsImpulse(A, B, options, /*peak_only=*/false, &result.gains, &result.row_converged,
                &result.steps, &result.spectral_radius);
  return result;
}

Eigen::VectorXd PeakFreeResponse(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::VectorXd>& x0,
                                 const PeakGainOptions& options) {
  Eigen::MatrixXd peak;
  Eigen::Array<bool, Eigen::Dynamic, 1> converged;
  int steps = 0;
  double radius = 0.0;
  SumAbsImpulse(A, x0, options, /*peak_only=*/true, &peak, &converged, &steps, &radius);
  return peak.col(0);
}

}  // namespace qlcc::codegen
