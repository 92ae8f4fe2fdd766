#pragma once
// report.json conventions (dsl-spec/report.schema.json):
// - numbers are written so that they read back to the same double
//   (nlohmann::json prints the shortest round-trip representation);
// - JSON has no inf or nan, so those are the strings "inf", "-inf", "nan"
//   (an infinite DC gain, an infinite termination gain K_e*, ...);
// - keys are sorted (nlohmann::json's std::map), arrays keep their order,
//   indentation is 2 spaces and the file ends with a newline: the same report
//   gives the same bytes.
#include <complex>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace qlcc::report {

// A double as JSON: a number when finite, else "inf", "-inf" or "nan".
nlohmann::json JsonNumber(double x);
// {"re": .., "im": ..}, each through JsonNumber.
nlohmann::json JsonComplex(std::complex<double> z);

// Copy of `document` with every non-finite number replaced as JsonNumber does.
nlohmann::json ReplaceNonFinite(const nlohmann::json& document);

// The bytes of report.json: ReplaceNonFinite, sorted keys, 2-space indent,
// trailing newline.
std::string DumpReportJson(const nlohmann::json& document);

// Reading back what JsonNumber wrote: a number, or one of the three strings.
// nullopt for anything else (absent key, null, other types).
std::optional<double> ReadNumber(const nlohmann::json& value);
// document[key] through ReadNumber; nullopt when document is not an object
// or has no such key.
std::optional<double> ReadNumber(const nlohmann::json& document, const std::string& key);
// {"re", "im"}, [re, im] or a plain number (real).
std::optional<std::complex<double>> ReadComplex(const nlohmann::json& value);
// document at a JSON pointer ("/design/gains"); nullptr json when absent.
const nlohmann::json& At(const nlohmann::json& document, const std::string& pointer);

}  // namespace qlcc::report
