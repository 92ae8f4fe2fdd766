#include "compiler/lti/h2_norm.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/balance_realization.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/lyapunov.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {

double H2Norm(const StateSpace& sys) {
  if (sys.D.size() > 0 && (sys.D.array() != 0.0).any()) {
    throw NumericalError(
        fmt::format("not strictly proper: the H2 norm is infinite (direct feedthrough D = {})",
                    sys.D(0, 0)),
        "the H2 norm exists only for strictly proper systems; add a roll-off pole");
  }
  if (sys.order() == 0) return 0.0;
  const Eigen::VectorXcd poles = Eigenvalues(sys.A);
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (!(poles(i).real() < 0.0)) {
      throw NumericalError(
          fmt::format("the system is unstable: pole at {}, so its H2 norm is infinite",
                      FormatEigenvalue(poles(i))),
          "stabilize the loop first (lower the gain, or move the controller poles and zeros)");
    }
  }
  // Balancing leaves G unchanged and conditions the Lyapunov equation.
  const StateSpace bal = BalanceRealization(sys);
  // ||G||_2^2 = trace(C P C') with A P + P A' + B B' = 0 (controllability Gramian).
  const Eigen::MatrixXd P = SolveContinuousLyapunov(bal.A, bal.B * bal.B.transpose());
  const double squared = (bal.C * P * bal.C.transpose()).trace();
  // P is positive semidefinite in exact arithmetic; a negative trace is
  // rounding on a (numerically) zero norm.
  return std::sqrt(std::max(0.0, squared));
}

double H2Norm(const TransferFunction& g) {
  if (!IsStrictlyProper(g)) {
    throw NumericalError(
        fmt::format("not strictly proper: the H2 norm of {} is infinite", ToString(g)),
        "the H2 norm exists only for strictly proper transfer functions; add a roll-off pole");
  }
  return H2Norm(ToStateSpace(g));
}

}  // namespace qlcc::lti
