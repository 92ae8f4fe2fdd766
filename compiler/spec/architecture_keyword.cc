#include "compiler/spec/spec.h"

namespace qlcc {

const char* ArchitectureKeyword(Architecture architecture) {
  switch (architecture) {
    case Architecture::kFixed: return "fixed";
    case Architecture::kTf: return "tf";
    case Architecture::kServo: return "servo";
    case Architecture::kAdrc: return "adrc";
  }
  return "?";
}

}  // namespace qlcc
