#include "compiler/lti/controllability.h"

#include <algorithm>
#include <vector>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/eigenvalues.h"

namespace qlcc::lti {

Eigen::VectorXcd UncontrollableEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                                           const ControllabilityOptions& options) {
  const Eigen::Index n = A.rows();
  const Eigen::VectorXcd lambda = Eigenvalues(A);
  const double norm_a = n > 0 ? A.operatorNorm() : 0.0;
  const double norm_b = B.size() > 0 ? B.operatorNorm() : 0.0;
  std::vector<std::complex<double>> bad;
  if (norm_b == 0.0) {
    for (Eigen::Index i = 0; i < n; ++i)
      if (lambda(i).imag() >= 0.0) bad.push_back(lambda(i));
  } else {
    const double b_scale = norm_a > 0.0 ? norm_a / norm_b : 1.0 / norm_b;
    Eigen::MatrixXcd pbh(n, n + B.cols());
    pbh.rightCols(B.cols()) = (B * b_scale).cast<std::complex<double>>();
    const double reference = norm_a > 0.0 ? norm_a : 1.0;  // ||[A, B_scaled]|| within 2x
    for (Eigen::Index i = 0; i < n; ++i) {
      if (lambda(i).imag() < 0.0) continue;
      pbh.leftCols(n) = A.cast<std::complex<double>>();
      pbh.leftCols(n).diagonal().array() -= lambda(i);
      const Eigen::VectorXd sigma = SingularValues(Eigen::MatrixXcd(pbh));
      if (sigma(n - 1) <= options.relative_tolerance * reference) bad.push_back(lambda(i));
    }
  }
  Eigen::VectorXcd result(static_cast<Eigen::Index>(bad.size()));
  for (std::size_t k = 0; k < bad.size(); ++k) result(static_cast<Eigen::Index>(k)) = bad[k];
  return result;
}

}  // namespace qlcc::lti
