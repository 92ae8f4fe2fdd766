#include "compiler/codegen/shipped_controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "compiler/codegen/fixed_point_step.h"
#include "compiler/codegen/float_step.h"
#include "compiler/codegen/manifest.h"

namespace qlcc::codegen {
namespace {

class FixedPointImplementation final : public ControllerImplementation {
 public:
  explicit FixedPointImplementation(const FixedPointRealization& fixed) : fixed_(fixed), model_(fixed) {}
  void Init(double y0) override {
    model_.Reset();
    model_.InitDeviation(y0);
  }
  ControllerStep Step(double r, double y) override {
    const double v = model_.StepDeviation(r, y);
    return {DequantizeSignal(model_.last_u_raw(), fixed_.u.frac_bits), v};
  }
  double CommandResolution() const override { return std::ldexp(1.0, -fixed_.u.frac_bits); }
  std::string Arithmetic() const override { return NumericName(fixed_.numeric); }

 private:
  const FixedPointRealization& fixed_;
  FixedPointStep model_;
};

// The float C, in T: float32 always, float64 when the C adds an operating
// point (without one, the float64 C is the design's update itself).
template <typename T>
class FloatImplementation final : public ControllerImplementation {
 public:
  explicit FloatImplementation(const DiscreteController& controller)
      : model_(controller),
        resolution_(std::numeric_limits<T>::epsilon() *
                    std::max({std::abs(controller.limits.min), std::abs(controller.limits.max),
                              std::abs(controller.offsets.u_min), std::abs(controller.offsets.u_max)})) {}
  void Init(double y0) override {
    model_.Reset();
    model_.InitDeviation(y0);
  }
  ControllerStep Step(double r, double y) override {
    const double v = model_.StepDeviation(r, y);
    return {static_cast<double>(model_.last_u()), v};
  }
  // The spacing of floats at the larger limit.
  double CommandResolution() const override { return resolution_; }
  std::string Arithmetic() const override { return sizeof(T) == 4 ? "float32" : "float64"; }

 private:
  FloatStateSpaceStep<T> model_;
  double resolution_;
};

}  // namespace

std::unique_ptr<ControllerImplementation> ShippedController(const DiscreteController& controller, Numeric numeric,
                                                            const FixedPointRealization* fixed) {
  if (IsFixedPoint(numeric)) {
    assert(fixed);
    return std::make_unique<FixedPointImplementation>(*fixed);
  }
  if (numeric == Numeric::kFloat32) return std::make_unique<FloatImplementation<float>>(controller);
  if (controller.offsets.any()) return std::make_unique<FloatImplementation<double>>(controller);
  return std::make_unique<Float64Implementation>(controller);
}

DiscreteController ShippedCoefficients(const DiscreteController& controller, Numeric numeric,
                                       const FixedPointRealization* fixed) {
  if (IsFixedPoint(numeric)) {
    assert(fixed);
    return QuantizedCoefficients(*fixed, controller);
  }
  if (numeric == Numeric::kFloat32) return Float32Coefficients(controller);
  return controller;
}

}  // namespace qlcc::codegen
