#pragma once
// A transfer function written as its two coefficient lists, highest power
// first, as the spec language writes them: Tf({10}, {1, 10, 0}) is
// 10 / (s^2 + 10 s).
#include <vector>

#include <Eigen/Core>

#include "compiler/lti/transfer_function.h"

namespace qlcc {

inline lti::TransferFunction Tf(std::vector<double> num, std::vector<double> den) {
  return lti::MakeTransferFunction(Eigen::Map<Eigen::VectorXd>(num.data(), static_cast<Eigen::Index>(num.size())),
                                   Eigen::Map<Eigen::VectorXd>(den.data(), static_cast<Eigen::Index>(den.size())));
}

}  // namespace qlcc
