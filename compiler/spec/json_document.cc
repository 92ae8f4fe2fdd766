#include "compiler/spec/json_document.h"

#include <algorithm>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

namespace qlcc {

std::string JsonPointerAppend(const std::string& pointer, const std::string& token) {
  std::string out = pointer + "/";
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string JsonPointerAppend(const std::string& pointer, std::size_t index) {
  return fmt::format("{}/{}", pointer, index);
}

TextPosition PositionOfOffset(const std::string& text, std::size_t offset) {
  TextPosition pos;
  const std::size_t end = std::min(offset, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++pos.line;
      pos.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      // Columns count characters, not UTF-8 continuation bytes.
      ++pos.column;
    }
  }
  return pos;
}

namespace {

// Builds the document like nlohmann's own DOM parser, and also notes keys
// that repeat within one object.
class StrictDomBuilder : public nlohmann::json_sax<SpecJson> {
 public:
  explicit StrictDomBuilder(const std::string& text, Diagnostics& diagnostics)
      : text_(text), diagnostics_(diagnostics) {}

  SpecJson& root() { return root_; }
  bool failed() const { return failed_; }

  bool null() override { return Put(nullptr); }
  bool boolean(bool v) override { return Put(v); }
  bool number_integer(number_integer_t v) override { return Put(v); }
  bool number_unsigned(number_unsigned_t v) override { return Put(v); }
  bool number_float(number_float_t v, const string_t&) override { return Put(v); }
  bool string(string_t& v) override { return Put(v); }
  bool binary(binary_t& v) override { return Put(SpecJson::binary(v)); }

  bool start_object(std::size_t) override { return Open(SpecJson::object()); }
  bool start_array(std::size_t) override { return Open(SpecJson::array()); }
  bool end_object() override { return Close(); }
  bool end_array() override { return Close(); }

  bool key(string_t& k) override {
    // A set per open object: ordered_json's own lookup is linear, which made
    // an object of 10^5 keys take minutes.
    duplicate_ = !keys_.back().insert(k).second;
    if (duplicate_) {
      diagnostics_.Error(JsonPointerAppend(PointerOfTop(), k), "duplicate-key",
                         fmt::format("duplicate key \"{}\": a key may appear once per object", k),
                         "remove one of the two; JSON parsers disagree on which one wins");
    }
    key_ = k;
    return true;
  }

  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    failed_ = true;
    // nlohmann counts the offending character as read: it is at position - 1.
    const TextPosition pos = PositionOfOffset(text_, position == 0 ? 0 : position - 1);
    Diagnostic d;
    d.line = pos.line;
    d.column = pos.column;
    if (ex.id == 406) {
      // A number literal beyond the range of a double (1e999): strtod makes
      // it infinite, which nlohmann refuses. Its place is still known.
      d.code = "non-finite";
      d.pointer = stack_.empty() ? "" : JsonPointerAppend(PointerOfTop(), Token());
      d.message = fmt::format("number out of range at line {}, column {}: it is not a finite double",
                              pos.line, pos.column);
      d.hint = "JSON has no infinity; use a finite number";
    } else {
      // "[json.exception.parse_error.101] parse error at line 1, column 5:
      // syntax error while parsing ..." -> keep what was expected; the
      // position is ours (same as nlohmann's, but computed from the offset).
      std::string what = ex.what();
      const std::size_t bracket = what.find("] ");
      if (bracket != std::string::npos) what = what.substr(bracket + 2);
      const std::size_t column = what.find("column ");
      const std::size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
      if (colon != std::string::npos) what = what.substr(colon + 2);
      d.code = "json-syntax";
      d.message = "JSON " + what;
      d.hint = "a spec is one JSON object (RFC 8259): no comments, no trailing commas, keys in double quotes";
    }
    diagnostics_.Add(std::move(d));
    return false;
  }

 private:
  template <typename Value>
  bool Put(Value&& v) {
    Slot() = SpecJson(std::forward<Value>(v));
    return true;
  }

  bool Open(SpecJson container) {
    if (stack_.size() >= kMaxJsonDepth) {
      // Deeper documents are refused before anything recursive (dump, copy,
      // validation) sees them: 10^5 brackets overflowed the stack.
      failed_ = true;
      diagnostics_.Error(JsonPointerAppend(PointerOfTop(), Token()), "too-deep",
                         fmt::format("the JSON nests deeper than {} levels", kMaxJsonDepth),
                         "a spec nests a few levels only: look for unbalanced brackets");
      return false;
    }
    std::string token = stack_.empty() ? "" : Token();
    SpecJson& slot = Slot();
    slot = std::move(container);
    stack_.push_back(&slot);
    tokens_.push_back(std::move(token));
    keys_.emplace_back();
    return true;
  }

  bool Close() {
    stack_.pop_back();
    tokens_.pop_back();
    keys_.pop_back();
    return true;
  }

  // The reference token of the value about to be placed in the top container.
  std::string Token() const {
    const SpecJson& top = *stack_.back();
    if (top.is_array()) return std::to_string(top.size());
    return key_;
  }

  std::string PointerOfTop() const {
    std::string p;
    for (std::size_t i = 1; i < tokens_.size(); ++i) p = JsonPointerAppend(p, tokens_[i]);
    return p;
  }

  // Pointers into the tree stay valid: only the top container grows, and the
  // stack holds the top and its ancestors, never its elements.
  SpecJson& Slot() {
    if (stack_.empty()) return root_;
    SpecJson& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(nullptr);
      return top.back();
    }
    if (duplicate_) return top[key_];  // the last value wins, as in nlohmann
    // A new key: append without ordered_map's linear search.
    auto& members = static_cast<SpecJson::object_t::Container&>(top.get_ref<SpecJson::object_t&>());
    members.emplace_back(key_, nullptr);
    return members.back().second;
  }

  const std::string& text_;
  Diagnostics& diagnostics_;
  SpecJson root_;
  std::vector<SpecJson*> stack_;
  std::vector<std::string> tokens_;
  std::vector<std::unordered_set<std::string>> keys_;  // per entry of stack_
  std::string key_;
  bool duplicate_ = false;
  bool failed_ = false;
};

}  // namespace

JsonDocument ReadJsonDocument(const std::string& text) {
  JsonDocument doc;
  StrictDomBuilder builder(text, doc.diagnostics);
  bool ok = false;
  try {
    ok = SpecJson::sax_parse(text, &builder);
  } catch (const nlohmann::json::exception& e) {
    // sax_parse reports through parse_error; this is a safety net.
    doc.diagnostics.Error("", "json-syntax", std::string("JSON ") + e.what());
    return doc;
  }
  if (!ok || builder.failed()) return doc;
  // nlohmann's lexer ends the input at a NUL byte outside a string (inside
  // one it is a syntax error), so that the bytes after it would be ignored
  // unread: refused here, where it is.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + nul, '\n'));
    const std::size_t line_start = text.rfind('\n', nul == 0 ? 0 : nul - 1);
    const std::size_t column = line_start == std::string::npos || nul == 0 ? nul + 1 : nul - line_start;
    doc.diagnostics.Error("", "json-syntax",
                          fmt::format("the spec holds a NUL byte at line {}, column {} (byte {}); a spec is "
                                      "JSON text",
                                      line, column, nul),
                          "check that SPEC is the right file, saved as UTF-8 text");
    return doc;
  }
  doc.json = std::move(builder.root());
  return doc;
}

}  // namespace qlcc
