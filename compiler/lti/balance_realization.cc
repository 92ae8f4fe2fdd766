#include "compiler/lti/balance_realization.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/lti/slicot.h"

namespace qlcc::lti {

namespace {

struct Balanced {
  StateSpace system;
  Eigen::VectorXd scale;  // D = diag(scale), x = D x_b
};

Balanced Balance(const StateSpace& sys) {
  Balanced out{sys, Eigen::VectorXd::Ones(sys.order())};
  StateSpace& balanced = out.system;
  const int n = sys.order();
  if (n == 0) return out;
  const int m = static_cast<int>(sys.B.cols());
  const int p = static_cast<int>(sys.C.rows());
  const int lda = n;
  const int ldb = n;
  const int ldc = std::max(1, p);
  // TB01ID wants LDB >= 1 and LDC >= 1 even with no inputs or outputs.
  Eigen::MatrixXd b = m > 0 ? sys.B : Eigen::MatrixXd::Zero(n, 1);
  Eigen::MatrixXd c = p > 0 ? sys.C : Eigen::MatrixXd::Zero(1, n);
  double maxred = 0.0;  // SLICOT default (10)
  int info = 0;
  tb01id_("A", &n, &m, &p, &maxred, balanced.A.data(), &lda, b.data(), &ldb, c.data(), &ldc, out.scale.data(), &info,
          1);
  if (info != 0) {
    throw NumericalError(fmt::format("balancing the realization (SLICOT TB01ID) failed, info = {}", info),
                         "check the model for NaN or infinite coefficients");
  }
  if (m > 0) balanced.B = b;
  if (p > 0) balanced.C = c;
  return out;
}

}  // namespace

StateSpace BalanceRealization(const StateSpace& sys) { return Balance(sys).system; }

Eigen::VectorXd BalancingScale(const StateSpace& sys) {
  Eigen::VectorXd d = Balance(sys).scale;
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = std::exp2(std::round(std::log2(d(i))));
  return d;
}

}  // namespace qlcc::lti
