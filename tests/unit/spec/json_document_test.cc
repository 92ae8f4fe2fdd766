#include "compiler/spec/json_document.h"

#include <gtest/gtest.h>

namespace qlcc {
namespace {

TEST(JsonDocument, ReadsObjectsInDocumentOrder) {
  JsonDocument doc = ReadJsonDocument(R"({"b": 1, "a": [1, 2.5, {"c": null}], "s": "x"})");
  ASSERT_TRUE(doc.json.has_value());
  EXPECT_TRUE(doc.diagnostics.items().empty());
  auto it = doc.json->begin();
  EXPECT_EQ(it.key(), "b");
  ++it;
  EXPECT_EQ(it.key(), "a");
  EXPECT_EQ((*doc.json)["a"][1].get<double>(), 2.5);
  EXPECT_TRUE((*doc.json)["a"][2]["c"].is_null());
  EXPECT_EQ((*doc.json)["s"], "x");
}

TEST(JsonDocument, RejectsDuplicateKeysWithTheirPointer) {
  JsonDocument doc = ReadJsonDocument(R"({"a": {"x": 1, "y": [{"k": 1, "k": 2}], "x": 3}})");
  ASSERT_EQ(doc.diagnostics.items().size(), 2u);
  EXPECT_EQ(doc.diagnostics.items()[0].pointer, "/a/y/0/k");
  EXPECT_EQ(doc.diagnostics.items()[0].code, "duplicate-key");
  EXPECT_EQ(doc.diagnostics.items()[1].pointer, "/a/x");
  EXPECT_TRUE(doc.diagnostics.HasErrors());
}

TEST(JsonDocument, SyntaxErrorHasLineAndColumn) {
  // The stray '}' is on line 3, column 12 (1-based).
  const std::string text = "{\n  \"a\": 1,\n  \"b\": [1, }\n}\n";
  JsonDocument doc = ReadJsonDocument(text);
  EXPECT_FALSE(doc.json.has_value());
  ASSERT_EQ(doc.diagnostics.items().size(), 1u);
  const Diagnostic& d = doc.diagnostics.items()[0];
  EXPECT_EQ(d.code, "json-syntax");
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.column, 12);
  EXPECT_EQ(d.message.find("[json.exception"), std::string::npos) << d.message;
}

TEST(JsonDocument, TrailingCommaAndEmptyInputAreSyntaxErrors) {
  JsonDocument comma = ReadJsonDocument("{\"a\": 1,}");
  ASSERT_EQ(comma.diagnostics.items().size(), 1u);
  EXPECT_EQ(comma.diagnostics.items()[0].line, 1);
  EXPECT_EQ(comma.diagnostics.items()[0].column, 9);
  JsonDocument empty = ReadJsonDocument("");
  ASSERT_EQ(empty.diagnostics.items().size(), 1u);
  EXPECT_EQ(empty.diagnostics.items()[0].line, 1);
  EXPECT_EQ(empty.diagnostics.items()[0].column, 1);
}

TEST(JsonDocument, PointerTokensAreEscaped) {
  EXPECT_EQ(JsonPointerAppend("/a", "b/c~d"), "/a/b~1c~0d");
  EXPECT_EQ(JsonPointerAppend("", std::size_t{3}), "/3");
}

TEST(JsonDocument, PositionCountsCharactersNotBytes) {
  // "é" is two bytes in UTF-8 but one column.
  const std::string text = "\xC3\xA9x\nab";
  EXPECT_EQ(PositionOfOffset(text, 2).column, 2);
  EXPECT_EQ(PositionOfOffset(text, 4).line, 2);
  EXPECT_EQ(PositionOfOffset(text, 4).column, 1);
  EXPECT_EQ(PositionOfOffset(text, 100).column, 3);
}

}  // namespace
}  // namespace qlcc
