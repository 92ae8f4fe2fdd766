#include "compiler/report/theory_page.h"

#include <cstddef>

namespace qlcc::report {
namespace internal {
// Defined in the generated report_theory_page_data.cc.
extern const unsigned char kTheoryPage[];
extern const std::size_t kTheoryPageSize;
}  // namespace internal

std::string_view TheoryPage() {
  return {reinterpret_cast<const char*>(internal::kTheoryPage), internal::kTheoryPageSize};
}

}  // namespace qlcc::report
