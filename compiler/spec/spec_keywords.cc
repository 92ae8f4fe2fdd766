// The spec language's keywords of its enumerations, as the JSON spells them.
#include "compiler/spec/spec.h"

namespace qlcc {

const char* ArchitectureKeyword(Architecture architecture) {
  switch (architecture) {
    case Architecture::kFixed: return "fixed";
    case Architecture::kTf: return "tf";
    case Architecture::kServo: return "servo";
    case Architecture::kAdrc: return "adrc";
    case Architecture::kPid:
      return "pid";
  }
  return "?";
}

const char* IntentKeyword(Intent intent) {
  switch (intent) {
    case Intent::kInactive: return "inactive";
    case Intent::kBoost: return "boost";
  }
  return "inactive";
}

}  // namespace qlcc
