#include <unsupported/Eigen/MatrixFunctions>

#include "compiler/lti/dense_decompositions.h"

namespace qlcc::lti {

Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& A) { return A.exp(); }

}  // namespace qlcc::lti
