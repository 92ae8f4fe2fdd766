#pragma once
// Diagnostics are data; rendering is separate, once, at the end of a command,
// as `FILE: /json/pointer: error: message` (the command line's contract).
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
  // 1-based position in the text, for JSON syntax errors only (0 = unknown);
  // rendered as FILE:LINE:COLUMN when the pointer is empty.
  int line = 0;
  int column = 0;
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
// A diagnostic with no pointer renders as "FILE:LINE:COLUMN: error: message"
// when it has a line (JSON syntax errors), else as "FILE: error: message".
// Each rendered line ends with '\n'. Spec text in a pointer, message or hint
// is rendered on one line (control characters escaped as \n, \t, \xNN) and
// cut to about 400 bytes (head and tail kept, the middle counted).
// Render(file, ds) shows the first kMaxRenderedDiagnostics, then one note
// with the number left out.
inline constexpr std::size_t kMaxRenderedDiagnostics = 100;
std::string Render(const std::string& file, const Diagnostic& d);
std::string Render(const std::string& file, const Diagnostics& ds);

// "error", "warning", "note".
const char* SeverityName(Severity s);

// `s` as one bounded line for a terminal: control characters escaped (\n,
// \t, \r, \xNN), so that a name or path with a newline cannot forge a line
// of its own, and at most about 400 bytes (head and tail kept). Every string
// from the spec or the command line that is echoed goes through it.
std::string TerminalText(const std::string& s);

}  // namespace qlcc
