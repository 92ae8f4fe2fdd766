#include "compiler/spec/diagnostic.h"

#include <algorithm>

#include <fmt/format.h>

namespace qlcc {

void Diagnostics::Error(std::string pointer, std::string code, std::string message,
                        std::string hint) {
  items_.push_back({Severity::kError, std::move(code), std::move(pointer), std::move(message),
                    std::move(hint)});
}

void Diagnostics::Warning(std::string pointer, std::string code, std::string message,
                          std::string hint) {
  items_.push_back({Severity::kWarning, std::move(code), std::move(pointer), std::move(message),
                    std::move(hint)});
}

bool Diagnostics::HasErrors() const {
  return std::any_of(items_.begin(), items_.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::kError; });
}

void Diagnostics::Append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

const char* SeverityName(Severity s) {
  switch (s) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kNote: return "note";
  }
  return "error";
}

namespace {
std::string Location(const std::string& file, const Diagnostic& d) {
  if (!d.pointer.empty()) return fmt::format("{}: {}: ", file, d.pointer);
  if (d.line > 0) return fmt::format("{}:{}:{}: ", file, d.line, d.column);
  return file + ": ";
}
}  // namespace

std::string Render(const std::string& file, const Diagnostic& d) {
  const std::string where = Location(file, d);
  std::string out = where + SeverityName(d.severity) + ": " + d.message + "\n";
  if (!d.hint.empty()) out += where + "note: " + d.hint + "\n";
  return out;
}

std::string Render(const std::string& file, const Diagnostics& ds) {
  std::string out;
  for (const Diagnostic& d : ds.items()) out += Render(file, d);
  return out;
}

}  // namespace qlcc
