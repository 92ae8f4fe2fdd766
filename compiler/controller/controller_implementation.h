#pragma once
// The controller as a loop simulation runs it: the update of
// discrete_controller.h carried out in one arithmetic. The float64 update
// below is one; code generation provides the models of the emitted float32
// and fixed-point C, so that verification judges the arithmetic that ships.
#include <string>

#include "compiler/controller/discrete_controller.h"

namespace qlcc {

class ControllerImplementation {
 public:
  virtual ~ControllerImplementation() = default;
  // Bumpless start with the loop at rest at measurement y0 (forgets any
  // earlier run).
  virtual void Init(double y0) = 0;
  // One sample in real units: u before the saturation, v = sat(u) as applied.
  virtual ControllerStep Step(double r, double y) = 0;
  // The step between neighbouring values of v the arithmetic can produce
  // near the limits: 0 for float64, the least significant bit of u's format
  // for fixed point. A dither of one or two of these is not a limit cycle.
  virtual double CommandResolution() const = 0;
  // "float64", "float32", "q15", "q31".
  virtual std::string Arithmetic() const = 0;
};

// ControllerUpdate itself, in double precision.
class Float64Implementation final : public ControllerImplementation {
 public:
  explicit Float64Implementation(const DiscreteController& controller)
      : controller_(controller), state_(InitControllerState(controller, 0.0)) {}
  void Init(double y0) override { state_ = InitControllerState(controller_, y0); }
  ControllerStep Step(double r, double y) override { return ControllerUpdate(controller_, &state_, r, y); }
  double CommandResolution() const override { return 0.0; }
  std::string Arithmetic() const override { return "float64"; }

 private:
  const DiscreteController& controller_;
  ControllerState state_;
};

}  // namespace qlcc
