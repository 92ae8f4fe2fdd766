#include "compiler/design/constraint.h"

namespace qlcc::design {

const char* ConstraintKeyword(Constraint constraint) {
  switch (constraint) {
    case Constraint::kStability: return "stability";
    case Constraint::kQuasilinearGain: return "quasilinear_gain";
    case Constraint::kEffort: return "effort";
    case Constraint::kAdmissibleRegion: return "admissible_region";
    case Constraint::kTruncation: return "truncation";
    case Constraint::kSteadyStateError: return "steady_state_error";
    case Constraint::kSampleRate: return "sample_rate";
    case Constraint::kSimulatedSpecs: return "simulated";
    case Constraint::kRandomInputs:
      return "random_inputs";
    case Constraint::kNumerical: return "numerical";
  }
  return "?";
}

std::string DescribeConstraint(Constraint constraint, const std::string& detail) {
  switch (constraint) {
    case Constraint::kSimulatedSpecs: return "simulated " + detail;
    case Constraint::kNumerical: return "numerical: " + detail;
    case Constraint::kRandomInputs:
      return "predicted " + detail;
    default: return ConstraintKeyword(constraint);
  }
}

}  // namespace qlcc::design
