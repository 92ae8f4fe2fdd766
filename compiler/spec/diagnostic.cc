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

// Spec text reaches messages and pointers (names, keys, values), so each
// rendered field is made one bounded line whatever the spec holds:
// control characters are escaped (a name with a newline forged a diagnostic
// line of its own) and a field longer than kMaxFieldBytes keeps its head and
// tail (a 10 MB name was echoed whole).
constexpr std::size_t kMaxFieldBytes = 400;

std::string OneLine(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  if (out.size() <= kMaxFieldBytes) return out;
  // Cut on UTF-8 character boundaries (never before a continuation byte).
  auto boundary = [&](std::size_t i) {
    while (i > 0 && i < out.size() && (static_cast<unsigned char>(out[i]) & 0xC0) == 0x80) --i;
    return i;
  };
  const std::size_t head = boundary(kMaxFieldBytes * 3 / 4);
  const std::size_t tail = boundary(out.size() - kMaxFieldBytes / 4);
  return out.substr(0, head) + fmt::format("...[{} bytes not shown]...", tail - head) + out.substr(tail);
}

std::string Location(const std::string& file, const Diagnostic& d) {
  if (!d.pointer.empty()) return fmt::format("{}: {}: ", OneLine(file), OneLine(d.pointer));
  if (d.line > 0) return fmt::format("{}:{}:{}: ", OneLine(file), d.line, d.column);
  return OneLine(file) + ": ";
}

}  // namespace

std::string TerminalText(const std::string& s) { return OneLine(s); }

std::string Render(const std::string& file, const Diagnostic& d) {
  const std::string where = Location(file, d);
  std::string out = where + SeverityName(d.severity) + ": " + OneLine(d.message) + "\n";
  if (!d.hint.empty()) out += where + "note: " + OneLine(d.hint) + "\n";
  return out;
}

std::string Render(const std::string& file, const Diagnostics& ds) {
  std::string out;
  std::size_t shown = 0;
  for (const Diagnostic& d : ds.items()) {
    if (shown == kMaxRenderedDiagnostics) {
      out += fmt::format("{}: note: {} more diagnostics not shown; fix the ones above first\n", OneLine(file),
                         ds.items().size() - shown);
      break;
    }
    out += Render(file, d);
    ++shown;
  }
  return out;
}

}  // namespace qlcc
