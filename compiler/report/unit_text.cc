#include "compiler/report/unit_text.h"

namespace qlcc::report {

std::string UnitQuotient(const std::string& dividend, const std::string& divisor) {
  const bool compound_dividend = dividend.find('/') != std::string::npos;
  const bool compound_divisor = divisor.find_first_of("/.^ ") != std::string::npos;
  return (compound_dividend ? "(" + dividend + ")" : dividend) + "/" +
         (compound_divisor ? "(" + divisor + ")" : divisor);
}

}  // namespace qlcc::report
