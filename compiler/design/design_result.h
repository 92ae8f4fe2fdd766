#pragma once
// What the design stage returns (design_controller.h), and its options.
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/design/adrc_design.h"
#include "compiler/design/pid_design.h"
#include "compiler/design/pole_selection.h"
#include "compiler/design/sampled_quasilinear_gain.h"
#include "compiler/design/servo_design.h"
#include "compiler/design/step_existence.h"
#include "compiler/design/tf_gain_design.h"
#include "compiler/qlc/adjoint_bandwidth.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {

struct DesignOptions {
  PoleSelectionOptions poles;
  // Servo observer poles: the controller's plant poles times this ratio.
  double servo_observer_ratio = 4.0;
  ServoOptions servo;
  // The fastest continuous pole (observer) may reach |s| T <= this.
  double max_pole_times_sample = 1.0;
  // A design that misses designs the alternatives (DesignResult::alternatives).
  bool design_alternatives = true;
};

// Why the design stage gave no design, or one that misses a spec.
enum class DesignFailureCode {
  kNone,
  kNoStepReference,     // the servo, ADRC and tf designs are specified by steps
  kNoSampleTime,        // the design is made in discrete time
  kNoTimeSpec,          // a settling or rise time sets the closed-loop speed
  kNoControllerTf,      // tf and fixed need the controller's transfer function
  kStaticPlant,         // no dynamics to place poles of
  kInfeasible,          // no controller exists (qlc-theory.md section 3)
  kNoAdmissibleDesign,  // the search found no design inside its constraints
  kMissesSpecs,         // the chosen design misses a spec in simulation
  kNumerical,           // a numerical failure of a part the design calls
};
// True for the codes that say the spec cannot be designed as written (the
// command line's usage error), not that the problem is infeasible.
bool IsSpecFailure(DesignFailureCode code);

struct DesignResult {
  bool feasible = false;     // a design was produced and meets every spec in simulation
  DesignFailureCode failure = DesignFailureCode::kNone;
  std::string reason;        // why not, or "" when feasible
  Diagnostics diagnostics;
  Architecture architecture = Architecture::kServo;
  Intent intent = Intent::kInactive;
  StepExistence existence;
  std::optional<qlc::AdjointBandwidth> adjoint_bandwidth;
  RandomSignal reference_class;
  DominantPair pair;
  double far_pole_ratio = 0.0;
  double observer_ratio = 0.0;
  // When the design misses: qlcc's other designed architectures (and the
  // servo's boost intent) designed for the same spec, so that "not found"
  // names one that meets.
  struct Alternative {
    Architecture architecture = Architecture::kServo;
    Intent intent = Intent::kInactive;
    bool meets_specs = false;      // in its own design verification (float64)
    double settling_time_s = 0.0;  // worst over its runs
    double limit_usage = 0.0;      // peak over its runs
    std::string reason;            // why not, when it misses
    std::string limiting_constraint;               // where its search stopped
    std::optional<DiscreteController> controller;  // its design, when it made one
  };
  std::vector<Alternative> alternatives;
  // The search.
  double speed = 0.0;
  std::string speed_meaning;   // "pole scale (x wn)" or "wc (rad/s) / wn"
  std::string limiting_constraint;
  int evaluations = 0;
  double gain_boost = 1.0;     // intent "boost": 1/N
  // The architecture's own design: none (the stage stopped before), the
  // servo, the ADRC, the tf gain design (tf and fixed) or the PID.
  std::variant<std::monostate, ServoDesign, AdrcDesign, TfGainDesign, PidDesign> architecture_design;
  const PidDesign* pid() const { return std::get_if<PidDesign>(&architecture_design); }
  const ServoDesign* servo() const { return std::get_if<ServoDesign>(&architecture_design); }
  const AdrcDesign* adrc() const { return std::get_if<AdrcDesign>(&architecture_design); }
  const TfGainDesign* tf() const { return std::get_if<TfGainDesign>(&architecture_design); }
  TfGainDesign* tf() { return std::get_if<TfGainDesign>(&architecture_design); }
  std::optional<DiscreteController> controller;
  std::optional<SampledQuasilinearResult> quasilinear;
  std::optional<verify::Verification> verification;
  // With plant.uncertainty: the same verification on each other plant of the
  // gain range; feasible needs every one to meet the specs.
  std::vector<verify::PlantVerification> uncertain_plants;
  double effort_margin = 0.0;
  std::optional<double> n_min;
};

}  // namespace qlcc::design
