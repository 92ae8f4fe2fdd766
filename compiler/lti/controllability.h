#pragma once
// Popov-Belevitch-Hautus test: the mode lambda of A is controllable from B iff
// rank [A - lambda I, B] = n. Used to name the offending pole in the error
// messages of pole placement and LQR, and by IsControllable/IsObservable.
#include <Eigen/Dense>

namespace qlcc::lti {

struct ControllabilityOptions {
  // A mode is uncontrollable when sigma_min([A - lambda I, B]) is below this
  // fraction of ||[A, B]||_2 (B rescaled to the norm of A first, which does
  // not change the rank but makes the test independent of input units).
  double relative_tolerance = 1e-10;
};

// Eigenvalues of A (n x n) that fail the PBH test with B (n x m); one entry
// per conjugate pair (the one with positive imaginary part).
Eigen::VectorXcd UncontrollableEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                                           const ControllabilityOptions& options = {});

}  // namespace qlcc::lti
