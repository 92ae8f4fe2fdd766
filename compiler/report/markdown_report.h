#pragma once
// report.md from the completed report document (write_report.h,
// CompleteReport): readable on a code-hosting site, verdict first (and, for a
// failed design, the reason at the very top), then one section per stage in
// pipeline order. Every formula names its section of the theory page.
// Numbers are rounded for reading (format_number.h); report.json keeps them
// exact. A section whose data is absent says "Not applicable" and why.
#include <string>

#include <nlohmann/json.hpp>

namespace qlcc::report {

struct MarkdownOptions {
  std::string theory_href = "qlc-theory.md";
  int significant_digits = 5;
};

// Section headings in the order they appear (tests check the order).
const std::vector<std::string>& MarkdownSectionTitles();

std::string RenderMarkdownReport(const nlohmann::json& report, const MarkdownOptions& options = {});

}  // namespace qlcc::report
