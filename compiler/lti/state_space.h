#pragma once
// Continuous-time state-space models x' = A x + B u, y = C x + D u.
#include <complex>

#include <Eigen/Dense>

#include "compiler/lti/transfer_function.h"

namespace qlcc::lti {

struct StateSpace {
  Eigen::MatrixXd A;  // n x n
  Eigen::MatrixXd B;  // n x m
  Eigen::MatrixXd C;  // p x n
  Eigen::MatrixXd D;  // p x m
  int order() const { return static_cast<int>(A.rows()); }
};

// Realization of order deg(den) (observable canonical form scaled by
// balancing). Throws NumericalError for an improper transfer function.
// The balancing is SLICOT TB01ID (powers of ten); for the maglev it
// brings the companion column entry 208362.7 down to about 20.
StateSpace ToStateSpace(const TransferFunction& g);
// SISO only: det(sI - A) and C adj(sI - A) B + D det(sI - A). The
// denominator is built from the eigenvalues of A, the numerator by the
// adjugate (Faddeev) recursion on the balanced realization; leading numerator
// coefficients below their rounding-error bound are set to 0 so the relative
// degree comes out right. No cancellation of common roots.
TransferFunction ToTransferFunction(const StateSpace& sys);

Eigen::VectorXcd Poles(const StateSpace& sys);
// True when every eigenvalue of A has real part < -tolerance.
bool IsHurwitz(const Eigen::Ref<const Eigen::MatrixXd>& A, double tolerance = 0.0);
// True when every eigenvalue of A has modulus < 1 - tolerance.
bool IsSchur(const Eigen::Ref<const Eigen::MatrixXd>& A, double tolerance = 0.0);

// y = b(a(u)).
StateSpace Series(const StateSpace& a, const StateSpace& b);
// Negative feedback y = g(u - h(y)); throws NumericalError when I + D_g D_h is singular.
StateSpace Feedback(const StateSpace& g, const StateSpace& h);

// C (sI - A)^-1 B + D at one complex frequency (SISO: element (0,0)).
std::complex<double> Evaluate(const StateSpace& sys, std::complex<double> s);

// Controllability / observability by the rank of the staircase form (or the
// PBH test at each eigenvalue); used for diagnostics of unstable modes.
bool IsControllable(const StateSpace& sys);
bool IsObservable(const StateSpace& sys);

}  // namespace qlcc::lti
