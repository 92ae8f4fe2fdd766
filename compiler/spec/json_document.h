#pragma once
// Reading the JSON text of a spec into a document, stricter than
// nlohmann::json::parse: a key repeated in one object is an error (nlohmann
// silently keeps the last one, which makes a spec ambiguous), and a syntax
// error is reported with its line and column, computed from nlohmann's byte
// offset. Objects keep their keys in document order (ordered_json), so that
// diagnostics come out in the order of the file and the nonlinear plant's
// parameters keep their spec order.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/spec/diagnostic.h"

namespace qlcc {

using SpecJson = nlohmann::ordered_json;

// Arrays and objects nested deeper than this are a "too-deep" error: a spec
// needs about six levels, and nothing recursive ever sees a deeper document.
inline constexpr std::size_t kMaxJsonDepth = 64;

struct JsonDocument {
  std::optional<SpecJson> json;  // set unless there is a syntax error
  Diagnostics diagnostics;       // syntax error ("json-syntax") or duplicate keys ("duplicate-key")
};

// Never throws on bad input. With duplicate keys the document is still
// returned (last value kept) so that validation can report the other errors.
JsonDocument ReadJsonDocument(const std::string& text);

// RFC 6901: the pointer `pointer` extended by one reference token, with '~'
// and '/' escaped as "~0" and "~1".
std::string JsonPointerAppend(const std::string& pointer, const std::string& token);
std::string JsonPointerAppend(const std::string& pointer, std::size_t index);

// 1-based line and column of the byte at `offset` (0-based) of `text`; an
// offset at or past the end is the position just after the last character.
struct TextPosition {
  int line = 1;
  int column = 1;
};
TextPosition PositionOfOffset(const std::string& text, std::size_t offset);

}  // namespace qlcc
