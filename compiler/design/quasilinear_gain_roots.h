#pragma once
// The roots of a quasilinear gain equation g(N) = F_N(sigma_u(N), mu_u) - N
// on (0, 1] (qlc-theory.md section 2): the sign changes of g on a grid of N
// from 1 down to 1/grid, each refined by bisection, in descending N. Every
// root is returned (the "jumping" phenomenon).
#include <functional>
#include <vector>

namespace qlcc::design {

std::vector<double> QuasilinearGainRoots(const std::function<double(double)>& g, int grid, int bisection_steps);

}  // namespace qlcc::design
