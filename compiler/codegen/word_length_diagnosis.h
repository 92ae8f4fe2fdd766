#pragma once
// Why a fixed-point realization misses the specs: which signal's rounding
// moves the plant output the most, and how many more fraction bits it needs.
//
// Every store of the fixed-point step rounds to nearest, an error of at most
// half a least significant bit (LSB) per sample, injected where the signal
// enters the loop: the measurement y, the reference r, the command u and each
// controller state x_i. In the unsaturated sampled closed loop
// (z = [x_plant; x_controller], v = u) the worst output deviation that such
// an error sequence can cause is the peak-to-peak (l1) gain from the
// injection point to y times LSB / 2. The signal whose bound is largest is
// the one that lacks resolution; it needs
//   extra_bits = ceil(log2(bound / needed))
// more fraction bits to bring its bound under `needed` (the output
// resolution the spec asks for: a quarter of the steady-state error
// tolerance of the smallest step), so a word of word_bits + extra_bits.
#include <string>
#include <vector>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/codegen/quantized_loop_check.h"
#include "compiler/controller/discrete_controller.h"

namespace qlcc::codegen {

struct SignalResolution {
  std::string signal;  // "y", "r", "u" or the state's name
  double lsb = 0.0;
  double gain_to_y = 0.0;  // l1 gain from an error injected at the signal to y
  double y_bound = 0.0;    // gain_to_y * lsb / 2
  int extra_bits = 0;      // fraction bits it lacks for `needed` (0 if none)
};

struct WordLengthDiagnosis {
  std::vector<SignalResolution> signals;  // largest y_bound first
  double needed = 0.0;
  int word_bits = 0;
  int needed_word_bits = 0;  // word_bits + the worst signal's extra_bits
};

// `plant` sampled at the controller's sample time; `controller` with the
// coefficients the C multiplies by. Gains of a loop that is not stable are
// +infinity.
WordLengthDiagnosis DiagnoseWordLength(const DiscretePlant& plant, const DiscreteController& controller,
                                       const FixedPointRealization& fixed, double needed);

}  // namespace qlcc::codegen
