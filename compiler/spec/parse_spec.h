#pragma once
// Parsing and validation of a spec (JSON text) into a Spec. Every error of the
// document is collected before returning (diagnostics with JSON pointers;
// JSON syntax errors give line and column).
#include <optional>
#include <string>

#include "compiler/spec/diagnostic.h"
#include "compiler/spec/spec.h"

namespace qlcc {

struct ParseResult {
  std::optional<Spec> spec;  // set only when there are no errors
  Diagnostics diagnostics;
};

ParseResult ParseSpec(const std::string& json_text);

}  // namespace qlcc
