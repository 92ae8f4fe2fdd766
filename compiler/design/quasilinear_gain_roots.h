#pragma once
// The roots of a quasilinear gain equation g(N) = F_N(sigma_u(N), mu_u) - N
// (qlc-theory.md section 2): the sign changes of g on a grid of N from 1
// down to 1/grid, each refined by bisection, in descending N. Every root the
// grid brackets is returned (the "jumping" phenomenon); one below 1/grid is not.
#include <functional>
#include <vector>

namespace qlcc::design {

std::vector<double> QuasilinearGainRoots(const std::function<double(double)>& g, int grid, int bisection_steps);

}  // namespace qlcc::design
