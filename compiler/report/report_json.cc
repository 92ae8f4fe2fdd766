#include "compiler/report/report_json.h"

#include <cmath>

namespace qlcc::report {

nlohmann::json JsonNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

nlohmann::json JsonComplex(std::complex<double> z) {
  return nlohmann::json{{"re", JsonNumber(z.real())}, {"im", JsonNumber(z.imag())}};
}

nlohmann::json ReplaceNonFinite(const nlohmann::json& document) {
  if (document.is_number_float()) return JsonNumber(document.get<double>());
  if (document.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : document.items()) out[key] = ReplaceNonFinite(value);
    return out;
  }
  if (document.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& value : document) out.push_back(ReplaceNonFinite(value));
    return out;
  }
  return document;
}

std::string DumpReportJson(const nlohmann::json& document) {
  // Invalid UTF-8 in a string (none should reach here) is replaced rather
  // than aborting the whole report.
  return ReplaceNonFinite(document).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
         "\n";
}

std::optional<double> ReadNumber(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    if (s == "inf") return HUGE_VAL;
    if (s == "-inf") return -HUGE_VAL;
    if (s == "nan") return std::nan("");
  }
  return std::nullopt;
}

std::optional<double> ReadNumber(const nlohmann::json& document, const std::string& key) {
  if (!document.is_object()) return std::nullopt;
  auto it = document.find(key);
  if (it == document.end()) return std::nullopt;
  return ReadNumber(*it);
}

std::optional<std::complex<double>> ReadComplex(const nlohmann::json& value) {
  if (auto re = ReadNumber(value)) return std::complex<double>(*re, 0.0);
  if (value.is_array() && value.size() == 2) {  // [re, im], as the design stage writes them
    auto re = ReadNumber(value[0]), im = ReadNumber(value[1]);
    if (re && im) return std::complex<double>(*re, *im);
    return std::nullopt;
  }
  if (!value.is_object()) return std::nullopt;
  auto re = ReadNumber(value, "re");
  auto im = ReadNumber(value, "im");
  if (!re) return std::nullopt;
  return std::complex<double>(*re, im.value_or(0.0));
}

const nlohmann::json& At(const nlohmann::json& document, const std::string& pointer) {
  static const nlohmann::json null_value;
  // Walk the pointer by hand: nlohmann's contains() throws on a path through
  // a non-object (e.g. /design/gains when design is null).
  const nlohmann::json* node = &document;
  std::size_t pos = 0;
  if (pointer.empty()) return document;
  while (pos < pointer.size()) {
    if (pointer[pos] != '/') return null_value;
    std::size_t next = pointer.find('/', pos + 1);
    std::string token = pointer.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
    if (node->is_object()) {
      auto it = node->find(token);
      if (it == node->end()) return null_value;
      node = &*it;
    } else if (node->is_array()) {
      if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos) return null_value;
      std::size_t index = std::stoul(token);
      if (index >= node->size()) return null_value;
      node = &(*node)[index];
    } else {
      return null_value;
    }
    if (next == std::string::npos) break;
    pos = next;
  }
  return *node;
}

}  // namespace qlcc::report
