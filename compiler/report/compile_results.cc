#include "compiler/report/compile_results.h"

namespace qlcc::report {

const char* PipelineStageName(PipelineStage stage) {
  switch (stage) {
    case PipelineStage::kSpec: return "spec";
    case PipelineStage::kExistence: return "existence";
    case PipelineStage::kDesign: return "design";
    case PipelineStage::kVerification: return "verification";
    case PipelineStage::kCodegen: return "codegen";
  }
  return "design";
}

const char* VerdictKindName(VerdictKind kind) {
  switch (kind) {
    case VerdictKind::kMet: return "met";
    case VerdictKind::kProvenInfeasible: return "proven_infeasible";
    case VerdictKind::kNotFound: return "not_found";
  }
  return "not_found";
}

const verify::Verification* CompileResults::verdict_verification() const {
  if (!design) return nullptr;
  if (shipped) return &*shipped;
  if (nonlinear && nonlinear->verification) return &*nonlinear->verification;
  return design->verification ? &*design->verification : nullptr;
}

bool CompileResults::meets_specs() const {
  if (!design || !design->verification) return false;
  const bool linear = design->verification->meets_specs;
  bool emitted = shipped && shipped->meets_specs && shipped_error.empty();
  for (const verify::PlantVerification& p : shipped_uncertain) emitted = emitted && p.verification.meets_specs;
  for (const verify::PlantVerification& p : design->uncertain_plants) emitted = emitted && p.verification.meets_specs;
  if (!nonlinear) return linear && emitted;
  return linear && emitted && nonlinear->meets_specs();
}

VerdictKind CompileResults::verdict_kind() const {
  if (failure && failure->stage == PipelineStage::kExistence) return VerdictKind::kProvenInfeasible;
  if (!failure && meets_specs()) return VerdictKind::kMet;
  return VerdictKind::kNotFound;
}

}  // namespace qlcc::report
