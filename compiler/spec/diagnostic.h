#pragma once
// Diagnostics are data; rendering is separate (style.md, "wabt and Halide").
// Rendered as `FILE: /json/pointer: error: message` (architecture.md).
#include <string>
#include <vector>

namespace qlcc {

enum class Severity { kError, kWarning, kNote };

struct Diagnostic {
  Severity severity = Severity::kError;
  std::string code;     // stable identifier, e.g. "unknown-key", "type"
  std::string pointer;  // RFC 6901 JSON pointer into the spec ("" = the document)
  std::string message;  // one line, no trailing period
  std::string hint;     // what to do next; may be empty
};

class Diagnostics {
 public:
  void Error(std::string pointer, std::string code, std::string message, std::string hint = "");
  void Warning(std::string pointer, std::string code, std::string message, std::string hint = "");
  void Add(Diagnostic d) { items_.push_back(std::move(d)); }
  bool HasErrors() const;
  const std::vector<Diagnostic>& items() const { return items_; }
  void Append(const Diagnostics& other);

 private:
  std::vector<Diagnostic> items_;
};

// One line per diagnostic: "FILE: /pointer: error: message", then, when the
// diagnostic has a hint, "FILE: /pointer: note: hint" on the next line.
std::string Render(const std::string& file, const Diagnostic& d);
std::string Render(const std::string& file, const Diagnostics& ds);

}  // namespace qlcc
