// The embedded theory page (compiler/report/theory_page.h) is the source
// tree's dsl-spec/qlc-theory.md byte for byte, and holds the numbered section
// headings report.md links to.
#include "compiler/report/theory_page.h"

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "compiler/report/write_report.h"

namespace qlcc::report {
namespace {

std::string ReadSourcePage() {
  std::ifstream in(std::string(QLCC_SOURCE_DIR) + "/dsl-spec/qlc-theory.md", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TheoryPage, IsTheSourcePageByteForByte) {
  const std::string source = ReadSourcePage();
  ASSERT_FALSE(source.empty());
  EXPECT_EQ(std::string(TheoryPage()), source);
}

TEST(TheoryPage, HoldsTheSectionsTheReportCites) {
  const std::string page(TheoryPage());
  // Sections 1-10 are cited by report.md (markdown_report.cc's headings).
  for (int n = 1; n <= 10; ++n)
    EXPECT_NE(page.find("\n## " + std::to_string(n) + ". "), std::string::npos) << "section " << n;
}

TEST(TheoryPage, WrittenBesideTheReportWhenGiven) {
  ReportOptions options;
  options.plots = false;
  options.theory_page = std::string(TheoryPage());
  const ReportFiles files = WriteReport(nlohmann::json::object(), {}, options);
  ASSERT_TRUE(files.count("qlc-theory.md"));
  EXPECT_EQ(files.at("qlc-theory.md"), ReadSourcePage());
  options.theory_page.reset();
  EXPECT_FALSE(WriteReport(nlohmann::json::object(), {}, options).count("qlc-theory.md"));
}

}  // namespace
}  // namespace qlcc::report
