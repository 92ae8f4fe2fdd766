#include "compiler/qlc/load_hold.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace qlcc::qlc {

LoadHold CheckLoadHold(const lti::DcGain& plant_dc, const Saturation& saturation, double level, double load,
                       double band) {
  LoadHold h;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (plant_dc.infinite) {
    h.needed_min = h.needed_max = -load;
  } else if (plant_dc.value == 0.0) {
    const bool held = std::abs(level) <= band;
    h.needed_min = held ? -kInf : kInf;
    h.needed_max = held ? kInf : -kInf;
  } else {
    const double a = (level - band) / plant_dc.value - load;
    const double b = (level + band) / plant_dc.value - load;
    h.needed_min = std::min(a, b);
    h.needed_max = std::max(a, b);
  }
  h.exists = h.needed_max >= saturation.min && h.needed_min <= saturation.max;
  return h;
}

}  // namespace qlcc::qlc
