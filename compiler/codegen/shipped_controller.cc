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
    model_.InitReal(y0);
  }
  ControllerStep Step(double r, double y) override {
    const double v = model_.StepReal(r, y);
    return {DequantizeSignal(model_.last_u_raw(), fixed_.u.frac_bits), v};
  }
  double CommandResolution() const override { return std::ldexp(1.0, -fixed_.u.frac_bits); }
  std::string Arithmetic() const override { return NumericName(fixed_.numeric); }

 private:
  const FixedPointRealization& fixed_;
  FixedPointStep model_;
};

class Float32Implementation final : public ControllerImplementation {
 public:
  explicit Float32Implementation(const DiscreteController& controller)
      : model_(controller),
        resolution_(std::numeric_limits<float>::epsilon() *
                    std::max(std::abs(controller.limits.min), std::abs(controller.limits.max))) {}
  void Init(double y0) override {
    model_.Reset();
    model_.Init(static_cast<float>(y0));
  }
  ControllerStep Step(double r, double y) override {
    const float v = model_.Step(static_cast<float>(r), static_cast<float>(y));
    return {static_cast<double>(model_.last_u()), static_cast<double>(v)};
  }
  // The spacing of floats at the larger limit.
  double CommandResolution() const override { return resolution_; }
  std::string Arithmetic() const override { return "float32"; }

 private:
  FloatStateSpaceStep<float> model_;
  double resolution_;
};

}  // namespace

std::unique_ptr<ControllerImplementation> ShippedController(const DiscreteController& controller, Numeric numeric,
                                                            const FixedPointRealization* fixed) {
  if (IsFixedPoint(numeric)) {
    assert(fixed);
    return std::make_unique<FixedPointImplementation>(*fixed);
  }
  if (numeric == Numeric::kFloat32) return std::make_unique<Float32Implementation>(controller);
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
