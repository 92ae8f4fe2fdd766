#include "compiler/controller/discrete_controller.h"

#include <algorithm>
#include <cassert>

namespace qlcc {

namespace {

// The sizes every function below relies on; a mismatch is a bug of the
// stage that built the realization, not of the user.
void AssertConsistent(const DiscreteController& c, const ControllerState& s) {
  const Eigen::Index n = c.Ac.rows();
  (void)n;
  (void)s;
  assert(c.Ac.cols() == n);
  assert(c.Br.size() == n && c.By.size() == n && c.Bv.size() == n);
  assert(c.Cc.size() == n);
  assert(s.x.size() == n);
}

}  // namespace

ControllerState InitControllerState(const DiscreteController& controller, double y0) {
  ControllerState state;
  const Eigen::Index n = controller.Ac.rows();
  state.x = Eigen::VectorXd::Zero(n);
  if (controller.init_per_y.size() == 0) return state;
  assert(controller.init_per_y.size() == n);
  for (Eigen::Index i = 0; i < n; ++i) state.x[i] = controller.init_per_y[i] * y0;
  return state;
}

double Saturate(const Saturation& saturation, double u) {
  // max before min: the order the runtime's saturation macro uses.
  return std::min(std::max(u, saturation.min), saturation.max);
}

double ControllerOutput(const DiscreteController& controller, const ControllerState& state,
                        double r, double y) {
  AssertConsistent(controller, state);
  // Explicit loops, not Eigen expressions: Eigen may vectorize and reorder a
  // dot product, and the emitted C must reproduce this order exactly.
  double u = 0.0;
  for (Eigen::Index j = 0; j < state.x.size(); ++j) u += controller.Cc[j] * state.x[j];
  u += controller.Dr * r;
  u += controller.Dy * y;
  return u;
}

ControllerStep ControllerUpdate(const DiscreteController& controller, ControllerState* state,
                                double r, double y) {
  assert(state != nullptr);
  ControllerStep step;
  step.u = ControllerOutput(controller, *state, r, y);
  step.v = Saturate(controller.limits, step.u);
  const Eigen::Index n = state->x.size();
  Eigen::VectorXd& next = state->next;
  next.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double acc = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) acc += controller.Ac(i, j) * state->x[j];
    acc += controller.Br[i] * r;
    acc += controller.By[i] * y;
    acc += controller.Bv[i] * step.v;
    next[i] = acc;
  }
  state->x.swap(next);
  return step;
}

}  // namespace qlcc
