#pragma once
// The controller in the arithmetic of the C that is emitted, as the loop
// simulation runs it (controller/controller_implementation.h): the bit-exact
// fixed-point model (fixed_point_step.h) or the float32 model (float_step.h),
// or the float64 update itself. Verification runs these, so that its verdict
// is about the code that ships.
#include <memory>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/controller/controller_implementation.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

// `fixed` is required for q15 and q31 and must outlive the result, as must
// `controller`.
std::unique_ptr<ControllerImplementation> ShippedController(const DiscreteController& controller, Numeric numeric,
                                                            const FixedPointRealization* fixed);

// The controller with the coefficients the emitted C multiplies by: the
// fixed-point raw values times 2^-f, float32 roundings, or the float64 ones.
DiscreteController ShippedCoefficients(const DiscreteController& controller, Numeric numeric,
                                       const FixedPointRealization* fixed);

}  // namespace qlcc::codegen
