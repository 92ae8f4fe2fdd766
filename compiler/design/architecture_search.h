#pragma once
// Internal to the design stage (design_controller.cc): the searches of the
// servo (servo_search.cc), ADRC (adrc_search.cc) and PID (pid_search.cc) architectures, and what
// they share (architecture_search.cc). Each writes its result into the
// DesignResult the dispatcher prepared (existence, reference class, pair).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compiler/design/design_result.h"
#include "compiler/design/speed_search.h"
#include "compiler/lti/discretize.h"
#include "compiler/spec/problem.h"
#include "compiler/spec/uncertain_plants.h"
#include "compiler/verify/plant_factory.h"

namespace qlcc::design {

void DesignServoArchitecture(const Problem& problem, const DesignOptions& options, const std::vector<double>& steps,
                             DesignResult* r);
void DesignAdrcArchitecture(const Problem& problem, const DesignOptions& options, const std::vector<double>& steps,
                            DesignResult* r);
void DesignPidArchitecture(const Problem& problem, const DesignOptions& options, const std::vector<double>& steps,
                           DesignResult* r);

// The share of each spec the search keeps in reserve: a candidate is
// accepted only when it meets every spec tightened by this fraction, so that
// the final verification (and the shipped arithmetic's) never fails on the
// edge.
inline constexpr double kSpecSlack = 0.02;

// The steps a search simulates: the step ladder (verify::StepLadder), or
// only its extremes where the ladder's smaller steps are scaled copies of
// them (a linear plant, intent inactive: every step run unsaturated).
std::vector<double> SearchSteps(const Problem& problem);

// The specs tightened by kSpecSlack (overshoot, settling and rise times,
// steady-state error each times 1 - kSpecSlack).
PerformanceSpecs WithSlack(const PerformanceSpecs& specs);

// The search's verification options: the step ladder's runs and the
// extreme-to-extreme transition (the runs the shipped loop is verified on),
// no trajectories, two fine points per sample and a coarse frequency grid
// (only the effort and the specs are read).
verify::VerifyOptions SearchVerifyOptions(const Problem& problem);
// Every step run (not the transition, where the actuator may saturate) keeps
// u inside the limits with the margin.
bool EffortInside(const verify::Verification& v, double margin);
// The verification's failures in one line.
std::string Failures(const verify::Verification& v);
double WorstSettling(const verify::Verification& v);
double MaxPoleModulus(const Eigen::VectorXcd& p);

// The judge of every candidate of every architecture, by the real loop: the
// sampled loop is stable; when the spec sets n_min (intent inactive), the
// principal quasilinear N >= n_min for the reference class; the saturated
// sampled loop on the plant's own simulator (the nonlinear equations when
// given) over the search's steps (SearchSteps) and the transition meets every spec with
// kSpecSlack and (intent inactive) keeps the step runs' effort inside the
// limits with the margin. A miss says which way to move: instability, effort,
// overshoot, a diverging run or a run that saturated while missing a spec
// mean too fast; a missed settling, rise time or steady-state error too slow.
// With plant.uncertainty a candidate the nominal plant accepts is judged on
// every other plant of the gain range too (linear plants: the exact ZOH),
// and the first miss says which way to move.
class Judge {
 public:
  // The arguments must outlive the judge.
  Judge(const Problem& problem, const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& reference_class);
  SpeedCandidate operator()(const DiscreteController& c) const;
  // What it simulates: the options, the steps and the tightened specs.
  const verify::VerifyOptions& options() const { return options_; }
  const std::vector<double>& steps() const { return ladder_; }
  const PerformanceSpecs& specs() const { return specs_; }

 private:
  const Problem& problem_;
  const lti::DiscreteStateSpace& plant_zoh_;
  const RandomSignal& reference_class_;
  verify::PlantFactory plant_;
  // plant.uncertainty's other plants: a candidate meets the specs on each.
  std::vector<UncertainPlant> uncertain_;
  verify::VerifyOptions options_;
  verify::VerifyOptions nonlinear_options_;  // options_ with an operating range's corners
  std::vector<double> ladder_;
  PerformanceSpecs specs_;
};

// No design to report: the architecture's design, controller, quasilinear
// solution and verification cleared, infeasible, with `reason`.
void DiscardDesign(DesignResult* r, std::string reason);

// The chosen controller, its quasilinear solution and full verification.
void Finish(const Problem& problem, const DiscreteController& c, const lti::DiscreteStateSpace& plant_zoh,
            const std::vector<double>& steps, DesignResult* r);

// When the fastest accepted speed misses a spec in the full verification,
// slower speeds in steps of kBackOffFactor for the fastest one the judge
// accepts.
std::optional<double> SlowerSpeedMeetingSpecs(const Judge& judge, double fastest, double slowest,
                                              const std::function<DiscreteController(double)>& build);

}  // namespace qlcc::design
