#include "compiler/cli/json_output.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <fmt/format.h>

namespace qlcc::cli {

OutputJson JsonNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return v;
}

namespace {

void Write(const OutputJson& j, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  const std::string inner(static_cast<std::size_t>(indent + 1) * 2, ' ');
  switch (j.type()) {
    case OutputJson::value_t::object: {
      if (j.empty()) {
        out += "{}";
        return;
      }
      out += "{\n";
      bool first = true;
      for (const auto& [key, value] : j.items()) {
        if (!first) out += ",\n";
        first = false;
        out += inner + OutputJson(key).dump() + ": ";
        Write(value, indent + 1, out);
      }
      out += "\n" + pad + "}";
      return;
    }
    case OutputJson::value_t::array: {
      if (j.empty()) {
        out += "[]";
        return;
      }
      // Arrays of numbers (poles, ranges) stay on one line.
      const bool flat = std::all_of(j.begin(), j.end(), [](const OutputJson& e) {
        return e.is_primitive() || (e.is_array() && std::all_of(e.begin(), e.end(), [](const OutputJson& x) {
                                      return x.is_primitive();
                                    }));
      });
      out += flat ? "[" : "[\n";
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i > 0) out += flat ? ", " : ",\n";
        if (!flat) out += inner;
        Write(j[i], indent + 1, out);
      }
      out += flat ? "]" : "\n" + pad + "]";
      return;
    }
    case OutputJson::value_t::number_float: {
      const double v = j.get<double>();
      assert(std::isfinite(v) && "non-finite number in JSON output: use JsonNumber()");
      out += fmt::format("{}", v);
      return;
    }
    default:
      out += j.dump();
  }
}

}  // namespace

std::string WriteJson(const OutputJson& j) {
  std::string out;
  Write(j, 0, out);
  out += "\n";
  return out;
}

}  // namespace qlcc::cli
