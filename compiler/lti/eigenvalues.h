#pragma once
// Eigenvalues of a general real matrix by LAPACK DGEEV (which balances the
// matrix first, so companion and canonical-form matrices with widely spread
// entries keep their accuracy). Internal helper of the LTI core.
#include <complex>
#include <string>

#include <Eigen/Dense>

namespace qlcc::lti {

// Eigenvalues of A (n x n), complex conjugate pairs adjacent with the positive
// imaginary part first (DGEEV's order). Throws NumericalError when the QR
// algorithm fails to converge.
Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A);

// "31.305" for a real value, "-1.5+2i" / "-1.5-2i" for a complex one, six
// significant digits: how poles are named in error messages.
std::string FormatEigenvalue(std::complex<double> lambda);

}  // namespace qlcc::lti
