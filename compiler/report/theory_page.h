#pragma once
// The theory page dsl-spec/qlc-theory.md, embedded into the library at build
// time (embed_theory_page.cmake). report.md names every formula by its
// section there; `qlcc compile` writes this text as DIR/qlc-theory.md beside
// report.md (ReportOptions::theory_page) so that the links resolve inside the
// output folder, with no dependence on the source tree at run time.
#include <string_view>

namespace qlcc::report {

// The page's bytes exactly as in dsl-spec/qlc-theory.md when qlcc was built.
std::string_view TheoryPage();

}  // namespace qlcc::report
