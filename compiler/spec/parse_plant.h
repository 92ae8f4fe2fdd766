#pragma once
// Validation of the plant forms of a spec (dsl-spec/README.md, "plant") and of
// a transfer function wherever one is written (plant.tf, controller.tf).
// Internal to ParseSpec; every error is added to the reader's diagnostics.
#include <optional>
#include <string>

#include "compiler/spec/spec.h"
#include "compiler/spec/spec_field_reader.h"

namespace qlcc {

// Limits of the spec language, each an error with its pointer: a
// plant or controller of order above kMaxOrder (a degree-5000 polynomial took
// minutes in its roots), and a nonlinear expression longer than
// kMaxExpressionBytes or nesting parentheses deeper than
// kMaxExpressionNesting (GiNaC's parser recurses: 10^5 brackets overflowed
// the stack).
inline constexpr std::size_t kMaxOrder = 100;
inline constexpr std::size_t kMaxExpressionBytes = 4096;
// plant.units: the longest unit name.
inline constexpr std::size_t kMaxUnitNameBytes = 32;
inline constexpr int kMaxExpressionNesting = 64;

// {num, den}, descending powers of s: non-empty arrays of finite numbers, no
// leading zero coefficient, non-zero numerator and denominator, proper
// (deg num <= deg den). `what` names it in messages ("plant", "controller").
std::optional<lti::TransferFunction> ParseTransferFunctionSpec(SpecFieldReader& reader,
                                                                const SpecJson& j,
                                                                const std::string& pointer,
                                                                const std::string& what);

// Exactly one of tf, zpk, ss, nonlinear.
std::optional<PlantSpec> ParsePlantSpec(SpecFieldReader& reader, const SpecJson& j,
                                        const std::string& pointer);

}  // namespace qlcc
