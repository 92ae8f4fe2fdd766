#include "compiler/spec/c_identifier.h"

#include <gtest/gtest.h>

namespace qlcc {
namespace {

TEST(CheckCPrefix, AcceptsOrdinaryNames) {
  for (const char* ok : {"maglev", "pitch_ctl", "m2", "Maglev", "servo1", "ctl_a", "x"}) {
    EXPECT_EQ(CheckCPrefix(ok), "") << ok;
  }
}

TEST(CheckCPrefix, RejectsNonIdentifiersKeywordsAndReservedNames) {
  EXPECT_NE(CheckCPrefix(""), "");
  EXPECT_NE(CheckCPrefix("_maglev"), "");
  EXPECT_NE(CheckCPrefix("2maglev"), "");
  EXPECT_NE(CheckCPrefix("mag-lev"), "");
  EXPECT_NE(CheckCPrefix("mag lev"), "");
  EXPECT_NE(CheckCPrefix(std::string(32, 'a')), "");
  EXPECT_EQ(CheckCPrefix(std::string(31, 'a')), "");
  for (const char* kw : {"int", "while", "static", "bool", "restrict", "_Bool"}) {
    EXPECT_NE(CheckCPrefix(kw), "") << kw;
  }
  // C11 7.31: is/to/str/mem + lowercase, E + digit/uppercase in the macro form.
  for (const char* reserved : {"isactive", "toggle", "string", "memo", "error1", "SIGNAL", "int8",
                               "atomic"}) {
    EXPECT_NE(CheckCPrefix(reserved), "") << reserved;
  }
  // "str_..." is not reserved: the reservation needs a lowercase letter after "str".
  EXPECT_EQ(CheckCPrefix("str"), "");
}

TEST(CheckSpecName, AllowsDashesButNoPathSeparators) {
  EXPECT_EQ(CheckSpecName("maglev-seed"), "");
  EXPECT_EQ(CheckSpecName("case_10a"), "");
  EXPECT_NE(CheckSpecName("../etc"), "");
  EXPECT_NE(CheckSpecName("a/b"), "");
  EXPECT_NE(CheckSpecName("a.b"), "");
  EXPECT_NE(CheckSpecName("-a"), "");
  EXPECT_NE(CheckSpecName(std::string(65, 'a')), "");
  EXPECT_EQ(CheckSpecName(std::string(64, 'a')), "");
}

}  // namespace
}  // namespace qlcc
