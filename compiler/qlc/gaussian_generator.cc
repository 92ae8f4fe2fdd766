#include "compiler/qlc/gaussian_generator.h"

#include <cmath>

namespace qlcc::qlc {

double GaussianGenerator::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Uniform on [0, 1) from the top 53 bits (exact in a double).
  auto uniform = [this] { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; };
  double a, b, s;
  do {
    a = 2.0 * uniform() - 1.0;
    b = 2.0 * uniform() - 1.0;
    s = a * a + b * b;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = b * factor;
  has_spare_ = true;
  return a * factor;
}

}  // namespace qlcc::qlc
