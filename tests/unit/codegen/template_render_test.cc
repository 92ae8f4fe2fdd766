#include "compiler/codegen/template_render.h"

#include <gtest/gtest.h>

#include "compiler/codegen/embedded_files.h"

namespace qlcc::codegen {
namespace {

using nlohmann::json;

TEST(TemplateRender, IdentityEscaping) {
  const json model = {{"expr", "a < b && c > \"d\""}};
  EXPECT_EQ(RenderTemplate("t", "x = {{expr}};", model), "x = a < b && c > \"d\";");
}

TEST(TemplateRender, MissingTopLevelKeyIsAnError) {
  const json model = {{"prefix", "ctl"}};
  EXPECT_EQ(FindMissingTags("{{prefix}} {{nope}}", model), std::vector<std::string>{"line 1: nope"});
  try {
    RenderTemplate("t.c.mustache", "{{prefix}}\n{{nope}}", model);
    FAIL() << "expected TemplateError";
  } catch (const TemplateError& e) {
    EXPECT_NE(std::string(e.what()).find("t.c.mustache: no value for line 2: nope"), std::string::npos) << e.what();
  }
}

TEST(TemplateRender, KeysInsideSectionsAndUntakenBranchesAreChecked) {
  const json model = {{"flag", false}, {"rows", json::array({{{"v", "1"}}, {{"v", "2"}}})}, {"p", "x"}};
  // Inside a list: each element (and the enclosing context) must provide it.
  EXPECT_TRUE(FindMissingTags("{{#rows}}{{v}}{{p}}{{/rows}}", model).empty());
  EXPECT_EQ(FindMissingTags("{{#rows}}{{w}}{{/rows}}", model).size(), 2u);  // once per element
  // A false boolean's body is checked too.
  EXPECT_EQ(FindMissingTags("{{#flag}}{{typo}}{{/flag}}", model), std::vector<std::string>{"line 1: typo"});
  EXPECT_EQ(FindMissingTags("{{^flag}}{{p}}{{/flag}}{{^absent}}{{/absent}}", model),
            std::vector<std::string>{"line 1: absent"});
  // A variable that names a list is a mistake.
  EXPECT_EQ(FindMissingTags("{{rows}}", model).size(), 1u);
  EXPECT_EQ(RenderTemplate("t", "{{#rows}}[{{v}}{{p}}]{{/rows}}", model), "[1x][2x]");
}

TEST(TemplateRender, MalformedTemplatesAreRefused) {
  const json model = {{"a", "1"}};
  EXPECT_THROW(FindMissingTags("{{#a}}", model), TemplateError);
  EXPECT_THROW(FindMissingTags("{{#a}}{{/b}}", model), TemplateError);
  EXPECT_THROW(FindMissingTags("{{a", model), TemplateError);
  EXPECT_THROW(FindMissingTags("{{> partial}}", model), TemplateError);
  EXPECT_THROW(FindMissingTags("{{=<% %>=}}", model), TemplateError);
  EXPECT_THROW(FindMissingTags("{{a.b}}", model), TemplateError);
}

TEST(TemplateRender, TemplatesAndRuntimeAreEmbedded) {
  const auto names = EmbeddedFileNames();
  for (const char* expected : {"statespace_float.c.mustache", "statespace_float.h.mustache",
                               "statespace_fixed.c.mustache", "statespace_fixed.h.mustache",
                               "CMakeLists.txt.mustache", "README.md.mustache", "qlcc_fixed.h"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  // The embedded copy is the source file byte for byte.
  const auto from_dir = LoadCodegenFile("statespace_fixed.c.mustache", std::string(QLCC_SOURCE_DIR) + "/codegen-templates");
  ASSERT_TRUE(from_dir);
  EXPECT_EQ(*FindEmbeddedFile("statespace_fixed.c.mustache"), *from_dir);
  EXPECT_EQ(*FindEmbeddedFile("qlcc_fixed.h"), *LoadCodegenFile("qlcc_fixed.h", std::string(QLCC_SOURCE_DIR) + "/runtime"));
}

}  // namespace
}  // namespace qlcc::codegen
