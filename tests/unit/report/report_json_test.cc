#include "compiler/report/report_json.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace qlcc::report {
namespace {

using nlohmann::json;

TEST(DumpReportJson, DoublesRoundTripBitExactly) {
  // Doubles from random bit patterns (fixed seed) across all magnitudes.
  std::mt19937_64 rng(12345);
  json values = json::array();
  std::vector<double> expected;
  while (expected.size() < 5000) {
    std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    expected.push_back(x);
    values.push_back(x);
  }
  for (double x : {0.1, 1.0 / 3.0, 5.0 / 0.99, 2.10764e9, 5e-324, 1.7976931348623157e308, -0.0})
    expected.push_back(x), values.push_back(x);
  json back = json::parse(DumpReportJson({{"v", values}}));
  ASSERT_EQ(back["v"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    double y = back["v"][i].get<double>();
    EXPECT_EQ(std::memcmp(&y, &expected[i], sizeof y), 0) << expected[i];
  }
}

TEST(DumpReportJson, NonFiniteAsStringsSortedKeysTrailingNewline) {
  const double inf = std::numeric_limits<double>::infinity();
  json doc = {{"z", 1}, {"a", {{"P0", inf}, {"list", {-inf, std::nan(""), 2.5}}}}};
  const std::string text = DumpReportJson(doc);
  EXPECT_EQ(text, "{\n  \"a\": {\n    \"P0\": \"inf\",\n    \"list\": [\n      \"-inf\",\n      \"nan\",\n"
                  "      2.5\n    ]\n  },\n  \"z\": 1\n}\n");
  json back = json::parse(text);
  EXPECT_EQ(ReadNumber(back["a"], "P0"), inf);
  EXPECT_EQ(ReadNumber(back["a"]["list"][0]), -inf);
  EXPECT_TRUE(std::isnan(*ReadNumber(back["a"]["list"][1])));
  EXPECT_EQ(ReadNumber(back["a"]["list"][2]), 2.5);
}

TEST(ReadNumber, OnlyNumbersAndTheThreeStrings) {
  EXPECT_EQ(ReadNumber(json(3)), 3.0);
  EXPECT_FALSE(ReadNumber(json("infinity")));
  EXPECT_FALSE(ReadNumber(json(nullptr)));
  EXPECT_FALSE(ReadNumber(json(true)));
  EXPECT_FALSE(ReadNumber(json::object(), "x"));
  EXPECT_FALSE(ReadNumber(json(nullptr), "x"));
  EXPECT_EQ(ReadComplex(json{{"re", -0.2}, {"im", 0.98}}), std::complex<double>(-0.2, 0.98));
  EXPECT_EQ(ReadComplex(json(-31.305)), std::complex<double>(-31.305, 0));
  EXPECT_EQ(JsonComplex({1.0, -std::numeric_limits<double>::infinity()}), (json{{"re", 1.0}, {"im", "-inf"}}));
}

TEST(At, WalksObjectsAndArraysAndStopsAtNull) {
  json doc = {{"design", nullptr}, {"q", {{"solutions", {{{"N", 0.6562}}}}}}};
  EXPECT_TRUE(At(doc, "/design/gains").is_null());
  EXPECT_TRUE(At(doc, "/missing").is_null());
  EXPECT_EQ(At(doc, "/q/solutions/0/N"), 0.6562);
  EXPECT_TRUE(At(doc, "/q/solutions/1/N").is_null());
  EXPECT_TRUE(At(doc, "/q/solutions/x").is_null());
  EXPECT_EQ(&At(doc, ""), &doc);
}

}  // namespace
}  // namespace qlcc::report
