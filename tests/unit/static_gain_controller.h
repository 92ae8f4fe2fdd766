#pragma once
// The controller u = k (r - y) without states, as a DiscreteController: the
// simplest loop whose closed-loop figures have closed forms.
#include "compiler/controller/discrete_controller.h"

namespace qlcc {

inline DiscreteController StaticGain(double k, double T, Saturation limits) {
  DiscreteController c;
  c.sample_time = T;
  c.Ac.resize(0, 0);
  c.Br.resize(0);
  c.By.resize(0);
  c.Bv.resize(0);
  c.Cc.resize(0);
  c.Dr = k;
  c.Dy = -k;
  c.limits = limits;
  return c;
}

}  // namespace qlcc
