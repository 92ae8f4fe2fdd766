#pragma once
// Validation of the plant forms of a spec (dsl-spec/README.md, "plant") and of
// a transfer function wherever one is written (plant.tf, controller.tf).
// Internal to ParseSpec; every error is added to the reader's diagnostics.
#include <optional>
#include <string>

#include "compiler/spec/spec.h"
#include "compiler/spec/spec_field_reader.h"

namespace qlcc {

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
