#pragma once
// Brent's method for a bracketed scalar root (Brent 1973, "Algorithms for
// Minimization without Derivatives", ch. 4): the safety of bisection with the
// speed of inverse quadratic interpolation.
#include <functional>

namespace qlcc::qlc {

// Requires f(a) and f(b) of opposite signs (or one of them zero); fa, fb are
// their values. Stops when the bracket is below x_tolerance (absolute) or
// after max_iterations.
double FindRootBrent(const std::function<double(double)>& f, double a, double b, double fa, double fb,
                     double x_tolerance = 1e-13, int max_iterations = 200);

}  // namespace qlcc::qlc
