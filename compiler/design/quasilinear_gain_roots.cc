#include "compiler/design/quasilinear_gain_roots.h"

namespace qlcc::design {

std::vector<double> QuasilinearGainRoots(const std::function<double(double)>& g, int grid, int bisection_steps) {
  std::vector<double> roots;
  double N_hi = 1.0;
  double g_hi = g(N_hi);
  for (int j = grid - 1; j >= 1; --j) {
    const double N_lo = static_cast<double>(j) / grid;
    const double g_lo = g(N_lo);
    if (g_hi == 0.0) {
      roots.push_back(N_hi);
    } else if ((g_lo > 0.0) != (g_hi > 0.0)) {
      double a = N_lo, b = N_hi, ga = g_lo;
      for (int i = 0; i < bisection_steps; ++i) {
        const double c = 0.5 * (a + b);
        const double gc = g(c);
        if ((gc > 0.0) == (ga > 0.0)) {
          a = c;
          ga = gc;
        } else {
          b = c;
        }
      }
      roots.push_back(0.5 * (a + b));
    }
    N_hi = N_lo;
    g_hi = g_lo;
  }
  return roots;
}

}  // namespace qlcc::design
