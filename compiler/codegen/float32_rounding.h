#pragma once
// A float64 as the emitted float32 C holds it: rounded to binary32 (round to
// nearest even) and widened back, exactly.
//
// The round trip goes through a volatile float because an optimizer may not
// elide a volatile store: GCC 12 at -O2 folds two adjacent (double)(float)x
// round trips, vectorized together, into nothing, which left the float32
// model with float64 coefficients.
namespace qlcc::codegen {

inline double RoundToFloat32(double value) {
  volatile float stored = static_cast<float>(value);
  return static_cast<double>(stored);
}

}  // namespace qlcc::codegen
