#pragma once
// Typed, checked reads of the fields of a spec document. Every failed check
// adds one diagnostic with the JSON pointer of the offending value and
// returns an empty result, so the caller goes on and every error of the spec
// is collected (parse_spec.h). Pointers follow RFC 6901.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/spec/diagnostic.h"
#include "compiler/spec/json_document.h"

namespace qlcc {

// The closest of `candidates` to `word` when it is close enough to be a
// likely typo (optimal string alignment distance at most a third of the
// length, or a prefix of at least 4 characters, or a case difference); ""
// when none is.
std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates);

// "\"a\", \"b\" or \"c\"" (or with another conjunction, e.g. "and").
std::string QuotedList(const std::vector<std::string>& words, const char* conjunction = "or");

// "object", "array", "string", "number", "boolean", "null".
const char* JsonTypeName(const SpecJson& j);

// fmt "{}": the shortest representation that reads back as the same double.
std::string FormatNumber(double v);

class SpecFieldReader {
 public:
  explicit SpecFieldReader(Diagnostics& diagnostics) : diagnostics_(diagnostics) {}
  Diagnostics& diagnostics() { return diagnostics_; }

  void Error(const std::string& pointer, std::string code, std::string message,
             std::string hint = "") {
    diagnostics_.Error(pointer, std::move(code), std::move(message), std::move(hint));
  }

  // True when `j` is an object. Each key not in `known` is an "unknown-key"
  // error (with a did-you-mean hint when one is close).
  bool Object(const SpecJson& j, const std::string& pointer, const std::vector<std::string>& known,
              std::string_view what);

  // The member `key` of object `j`, or nullptr. Required() reports a missing
  // member ("missing-field") at the object's pointer.
  const SpecJson* Optional(const SpecJson& j, const std::string& key) const;
  const SpecJson* Required(const SpecJson& j, const std::string& pointer, const std::string& key,
                           std::string_view what = "");

  // A finite number ("type", "non-finite"). nlohmann reads 1e999 as infinity.
  std::optional<double> Number(const SpecJson& j, const std::string& pointer);
  std::optional<std::string> String(const SpecJson& j, const std::string& pointer);
  std::optional<bool> Bool(const SpecJson& j, const std::string& pointer);
  // An array of finite numbers; each bad element is its own error.
  std::optional<std::vector<double>> NumberArray(const SpecJson& j, const std::string& pointer,
                                                 bool allow_empty);
  // A matrix as an array of rows of equal length.
  std::optional<std::vector<std::vector<double>>> Matrix(const SpecJson& j,
                                                         const std::string& pointer);

  // Member reads: absent optional members give nullopt without error.
  std::optional<double> RequiredNumber(const SpecJson& obj, const std::string& pointer,
                                       const std::string& key);
  std::optional<double> OptionalNumber(const SpecJson& obj, const std::string& pointer,
                                       const std::string& key);

  // Constraint checks on a value already read; true when it holds.
  bool CheckPositive(double v, const std::string& pointer, std::string_view name);
  bool CheckNegative(double v, const std::string& pointer, std::string_view name);
  bool CheckNonZero(double v, const std::string& pointer, std::string_view name);

  // A [min, max] pair with min < max.
  std::optional<std::pair<double, double>> Range(const SpecJson& j, const std::string& pointer);

 private:
  Diagnostics& diagnostics_;
};

}  // namespace qlcc
