#pragma once
// The floating-point step of the emitted C, in C++, in the arithmetic order
// of ControllerUpdate (discrete_controller.h), which is the contract:
//
//   u  = ((0 + Cc[0] x[0] + ... + Cc[n-1] x[n-1]) + Dr r) + Dy y   (left to right)
//   v  = min(max(u, u_min), u_max)
//   NaN in r, y or u: v = 0, the state kept, fault() set (until init or reset)
//   x+[i] = (((0 + Ac[i][0] x[0] + ... ) + Br[i] r) + By[i] y) + Bv[i] v
//   init:  x[i] = init_per_y[i] y0;  reset: x = 0
//
// With an operating point (controller.offsets) the C takes absolute r, y and
// returns the absolute command, in the same type T:
//   r = r_abs - Y0, y = y_abs - Y0 (and y0 = y0_abs - Y0 at init);
//   a = min(max(u + U0, U_MIN), U_MAX) is returned (U0 on a NaN), and
//   v = a - U0 drives the state update;
// Y0, U0 and the absolute limits rounded to T.
//
// in the type T: float32 rounds every coefficient to float and computes in
// float, as the emitted float C does (C99 with FLT_EVAL_METHOD 0, no
// contraction under -std=c99). For T = double and no operating point it is
// bit-identical to ControllerUpdate (tested).
#include <vector>

#include "compiler/controller/discrete_controller.h"

namespace qlcc::codegen {

template <typename T>
class FloatStateSpaceStep {
 public:
  explicit FloatStateSpaceStep(const DiscreteController& c)
      : n_(c.order()),
        u_min_(static_cast<T>(c.offsets.any() ? c.offsets.u_min : c.limits.min)),
        u_max_(static_cast<T>(c.offsets.any() ? c.offsets.u_max : c.limits.max)),
        has_offsets_(c.offsets.any()),
        u0_(static_cast<T>(c.offsets.u0)),
        y0_(static_cast<T>(c.offsets.y0)),
        u0_exact_(c.offsets.u0),
        y0_exact_(c.offsets.y0) {
    const auto n = static_cast<size_t>(n_);
    ac_.resize(n * n);
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) ac_[static_cast<size_t>(i) * n + static_cast<size_t>(j)] = static_cast<T>(c.Ac(i, j));
      br_.push_back(static_cast<T>(c.Br(i)));
      by_.push_back(static_cast<T>(c.By(i)));
      bv_.push_back(static_cast<T>(c.Bv(i)));
      cc_.push_back(static_cast<T>(c.Cc(i)));
      init_.push_back(static_cast<T>(c.init_per_y(i)));
    }
    dr_ = static_cast<T>(c.Dr);
    dy_ = static_cast<T>(c.Dy);
    x_.assign(n, T(0));
    next_.assign(n, T(0));
  }

  // The C's API: absolute y0, r, y; returns the absolute command.
  void Init(T y0_in) {
    const T y0 = has_offsets_ ? y0_in - y0_ : y0_in;
    for (size_t i = 0; i < x_.size(); ++i) x_[i] = init_[i] * y0;
    fault_ = false;
  }
  void Reset() {
    x_.assign(x_.size(), T(0));
    fault_ = false;
  }

  T Step(T r_in, T y_in) {
    const auto n = static_cast<size_t>(n_);
    const T r = has_offsets_ ? r_in - y0_ : r_in;
    const T y = has_offsets_ ? y_in - y0_ : y_in;
    T u = T(0);
    for (size_t j = 0; j < n; ++j) u += cc_[j] * x_[j];
    u += dr_ * r;
    u += dy_ * y;
    last_u_ = u;
    if (r_in != r_in || y_in != y_in || u != u) {
      fault_ = true;
      return has_offsets_ ? u0_ : T(0);
    }
    const T a = has_offsets_ ? u + u0_ : u;
    const T applied = a < u_min_ ? u_min_ : (a > u_max_ ? u_max_ : a);
    const T v = has_offsets_ ? applied - u0_ : applied;
    for (size_t i = 0; i < n; ++i) {
      T acc = T(0);
      for (size_t j = 0; j < n; ++j) acc += ac_[i * n + j] * x_[j];
      acc += br_[i] * r;
      acc += by_[i] * y;
      acc += bv_[i] * v;
      next_[i] = acc;
    }
    x_.swap(next_);
    return applied;
  }

  // The loop simulation's view, in the design's deviations: the sensor
  // reports y0 + y (rounded to T), the plant gets the returned command
  // minus u0.
  void InitDeviation(double y0) { Init(static_cast<T>(y0 + y0_exact_)); }
  double StepDeviation(double r, double y) {
    return static_cast<double>(Step(static_cast<T>(r + y0_exact_), static_cast<T>(y + y0_exact_))) - u0_exact_;
  }

  const std::vector<T>& state() const { return x_; }
  // u of the last Step, before the clamp to the limits, in deviation.
  T last_u() const { return last_u_; }
  bool fault() const { return fault_; }

 private:
  int n_;
  std::vector<T> ac_, br_, by_, bv_, cc_, init_;
  T dr_ = T(0), dy_ = T(0), u_min_, u_max_;
  bool has_offsets_;
  T u0_, y0_;
  double u0_exact_, y0_exact_;
  std::vector<T> x_, next_;
  T last_u_ = T(0);
  bool fault_ = false;
};

}  // namespace qlcc::codegen
