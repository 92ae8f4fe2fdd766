#pragma once
// Peak-to-peak (l1) gains of a discrete system x_{k+1} = A x_k + B w_k, used
// to bound the controller's states for fixed-point scaling:
//
//   sup_k |x_k,i| <= sum_j G_ij max_k |w_k,j|,   G_ij = sum_{k>=0} |(A^k B)_ij|
//
// for x_0 = 0; this bound is tight for the worst input sequence (each input
// switching sign with the impulse response), so it holds for every input in
// the box, saturated or not.
//
// A mode with |lambda| >= 1 (an integrator, marginally stable because the
// controller's v is taken as a free input) makes the rows it reaches diverge:
// those rows are reported as not converged (+infinity), and the caller bounds
// them otherwise (fixed_point_format.h). Rows the marginal modes do not reach
// (e.g. an observer block that does not see the integrator) still converge.
#include <Eigen/Dense>

namespace qlcc::codegen {

struct PeakGainOptions {
  // Sum until the neglected tail is below this fraction of the row's sum.
  double relative_tolerance = 1e-12;
  // Eigenvalues with |lambda| >= 1 - stability_margin count as marginal.
  double stability_margin = 1e-9;
  // Hard cap on the number of impulse-response samples summed.
  int max_steps = 2000000;
};

struct PeakGainResult {
  Eigen::MatrixXd gains;           // n x m; +infinity where a row diverges
  Eigen::Array<bool, Eigen::Dynamic, 1> row_converged;  // n
  double spectral_radius = 0.0;    // of A
  int steps = 0;                   // impulse-response samples summed
};

// A: n x n, B: n x m. Throws NumericalError when a row still grows after
// max_steps although every eigenvalue is inside the margin (badly conditioned A).
PeakGainResult ComputePeakToPeakGains(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const PeakGainOptions& options = {});

// sup_k |(A^k x0)_i| for each i (the free response from x0), over the same
// horizon rule; +infinity for rows that do not converge.
Eigen::VectorXd PeakFreeResponse(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::VectorXd>& x0,
                                 const PeakGainOptions& options = {});

}  // namespace qlcc::codegen
