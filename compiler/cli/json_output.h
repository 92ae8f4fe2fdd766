#pragma once
// JSON on stdout for `--json`: one object, keys in insertion order, numbers
// printed with fmt "{}" (the shortest text that reads back as the same
// double, so outputs round-trip and are byte-identical run to run).
// Infinities have no JSON form: JsonNumber() turns them into the strings
// "inf" / "-inf", and callers add an explicit flag beside them.
#include <string>

#include <nlohmann/json.hpp>

namespace qlcc::cli {

using OutputJson = nlohmann::ordered_json;

OutputJson JsonNumber(double v);
// Two-space indented, with a final newline. Asserts there is no NaN/inf left.
std::string WriteJson(const OutputJson& j);

}  // namespace qlcc::cli
