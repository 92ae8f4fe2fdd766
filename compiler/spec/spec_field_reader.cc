#include "compiler/spec/spec_field_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

namespace qlcc {

namespace {

// Optimal string alignment distance (Levenshtein plus adjacent swaps), the
// usual measure of a typo.
int TypoDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = 1 << 30;
  const int allowed = std::max<int>(1, static_cast<int>(word.size()) / 3);
  const std::string lowered = Lower(word);
  for (const std::string& c : candidates) {
    // "settling" for "settling_time_s": a truncated key is a typo too.
    const bool truncated = lowered.size() >= 4 && Lower(c).rfind(lowered, 0) == 0;
    // The distance is at least the difference of the lengths: a candidate
    // that cannot be within `allowed` is not measured (a 10 MB word made the
    // O(n m) table take minutes).
    const std::size_t gap = lowered.size() > c.size() ? lowered.size() - c.size() : c.size() - lowered.size();
    if (!truncated && gap > static_cast<std::size_t>(allowed)) continue;
    int distance = TypoDistance(lowered, Lower(c));
    if (truncated) distance = std::min(distance, 1);
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  return best_distance <= allowed ? best : "";
}

std::string QuotedList(const std::vector<std::string>& words, const char* conjunction) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += i + 1 == words.size() ? std::string(" ") + conjunction + " " : std::string(", ");
    out += "\"" + words[i] + "\"";
  }
  return out;
}

const char* JsonTypeName(const SpecJson& j) {
  switch (j.type()) {
    case SpecJson::value_t::object: return "object";
    case SpecJson::value_t::array: return "array";
    case SpecJson::value_t::string: return "string";
    case SpecJson::value_t::boolean: return "boolean";
    case SpecJson::value_t::null: return "null";
    case SpecJson::value_t::number_integer:
    case SpecJson::value_t::number_unsigned:
    case SpecJson::value_t::number_float: return "number";
    default: return "binary";
  }
}

std::string FormatNumber(double v) { return fmt::format("{}", v); }

bool SpecFieldReader::Object(const SpecJson& j, const std::string& pointer,
                             const std::vector<std::string>& known, std::string_view what) {
  if (!j.is_object()) {
    Error(pointer, "type", fmt::format("{} must be an object, not {} {}", what,
                                       j.is_array() || j.is_object() ? "an" : "a",
                                       JsonTypeName(j)));
    return false;
  }
  for (const auto& [key, value] : j.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string close = ClosestMatch(key, known);
    const std::string hint = close.empty()
                                 ? fmt::format("known keys here: {}", QuotedList(known))
                                 : fmt::format("did you mean \"{}\"?", close);
    Error(JsonPointerAppend(pointer, key), "unknown-key",
          fmt::format("unknown key \"{}\" in {}", key, what), hint);
  }
  return true;
}

const SpecJson* SpecFieldReader::Optional(const SpecJson& j, const std::string& key) const {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

const SpecJson* SpecFieldReader::Required(const SpecJson& j, const std::string& pointer,
                                          const std::string& key, std::string_view what) {
  const SpecJson* member = Optional(j, key);
  if (member == nullptr && j.is_object()) {
    Error(pointer, "missing-field",
          what.empty() ? fmt::format("missing required field \"{}\"", key)
                       : fmt::format("missing required field \"{}\" ({})", key, what));
  }
  return member;
}

std::optional<double> SpecFieldReader::Number(const SpecJson& j, const std::string& pointer) {
  if (!j.is_number()) {
    Error(pointer, "type", fmt::format("expected a number, got {}", JsonTypeName(j)),
          j.is_string() ? "write numbers without quotes" : "");
    return std::nullopt;
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) {
    Error(pointer, "non-finite", "number out of range: must be finite",
          "JSON has no infinity; a literal such as 1e999 overflows a double");
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> SpecFieldReader::String(const SpecJson& j, const std::string& pointer) {
  if (!j.is_string()) {
    Error(pointer, "type", fmt::format("expected a string, got {}", JsonTypeName(j)));
    return std::nullopt;
  }
  return j.get<std::string>();
}

std::optional<bool> SpecFieldReader::Bool(const SpecJson& j, const std::string& pointer) {
  if (!j.is_boolean()) {
    Error(pointer, "type", fmt::format("expected true or false, got {}", JsonTypeName(j)));
    return std::nullopt;
  }
  return j.get<bool>();
}

std::optional<std::vector<double>> SpecFieldReader::NumberArray(const SpecJson& j,
                                                                const std::string& pointer,
                                                                bool allow_empty) {
  if (!j.is_array()) {
    Error(pointer, "type", fmt::format("expected an array of numbers, got {}", JsonTypeName(j)));
    return std::nullopt;
  }
  if (j.empty() && !allow_empty) {
    Error(pointer, "empty", "expected at least one number");
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto v = Number(j[i], JsonPointerAppend(pointer, i));
    if (v) {
      out.push_back(*v);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::vector<std::vector<double>>> SpecFieldReader::Matrix(
    const SpecJson& j, const std::string& pointer) {
  if (!j.is_array() || j.empty()) {
    Error(pointer, "type",
          j.is_array() ? std::string("expected a matrix (an array of rows), got an empty array")
                       : fmt::format("expected a matrix (an array of rows), got {}",
                                     JsonTypeName(j)),
          "write a matrix row by row, e.g. [[0, 1], [-2, -3]]");
    return std::nullopt;
  }
  std::vector<std::vector<double>> rows;
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto row = NumberArray(j[i], JsonPointerAppend(pointer, i), false);
    if (!row) {
      ok = false;
      continue;
    }
    if (!rows.empty() && row->size() != rows.front().size()) {
      Error(JsonPointerAppend(pointer, i), "shape",
            fmt::format("rows differ in length: row {} has {} entries, row 0 has {}", i,
                        row->size(), rows.front().size()));
      ok = false;
    }
    rows.push_back(std::move(*row));
  }
  if (!ok) return std::nullopt;
  return rows;
}

std::optional<double> SpecFieldReader::RequiredNumber(const SpecJson& obj,
                                                      const std::string& pointer,
                                                      const std::string& key) {
  const SpecJson* member = Required(obj, pointer, key);
  if (member == nullptr) return std::nullopt;
  return Number(*member, JsonPointerAppend(pointer, key));
}

std::optional<double> SpecFieldReader::OptionalNumber(const SpecJson& obj,
                                                      const std::string& pointer,
                                                      const std::string& key) {
  const SpecJson* member = Optional(obj, key);
  if (member == nullptr) return std::nullopt;
  return Number(*member, JsonPointerAppend(pointer, key));
}

bool SpecFieldReader::CheckPositive(double v, const std::string& pointer, std::string_view name) {
  if (v > 0) return true;
  Error(pointer, "range", fmt::format("{} must be positive, got {}", name, FormatNumber(v)));
  return false;
}

bool SpecFieldReader::CheckNegative(double v, const std::string& pointer, std::string_view name) {
  if (v < 0) return true;
  Error(pointer, "range", fmt::format("{} must be negative, got {}", name, FormatNumber(v)));
  return false;
}

bool SpecFieldReader::CheckNonZero(double v, const std::string& pointer, std::string_view name) {
  if (v != 0) return true;
  Error(pointer, "range", fmt::format("{} must not be zero", name));
  return false;
}

std::optional<std::pair<double, double>> SpecFieldReader::Range(const SpecJson& j,
                                                                const std::string& pointer) {
  auto values = NumberArray(j, pointer, false);
  if (!values) return std::nullopt;
  if (values->size() != 2) {
    Error(pointer, "shape",
          fmt::format("expected a range [min, max] of two numbers, got {} numbers",
                      values->size()));
    return std::nullopt;
  }
  if (!((*values)[0] < (*values)[1])) {
    Error(pointer, "range",
          fmt::format("range min ({}) must be less than max ({})", FormatNumber((*values)[0]),
                      FormatNumber((*values)[1])));
    return std::nullopt;
  }
  return std::make_pair((*values)[0], (*values)[1]);
}

}  // namespace qlcc
