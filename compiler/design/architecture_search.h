#pragma once
// Internal to the design stage (design_controller.cc): the searches of the
// servo (servo_search.cc) and ADRC (adrc_search.cc) architectures, and what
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

namespace qlcc::design {

void DesignServoArchitecture(const Problem& problem, const DesignOptions& options, const std::vector<double>& steps,
                             DesignResult* r);
void DesignAdrcArchitecture(const Problem& problem, const DesignOptions& options, const std::vector<double>& steps,
                            DesignResult* r);

// The search's verification options: no trajectories, two fine points per
// sample and a coarse frequency grid (only the effort and the specs are read).
verify::VerifyOptions SearchVerifyOptions(const ControllerSpec& controller);
// Every run keeps u inside the limits with the margin.
bool EffortInside(const verify::Verification& v, double margin);
// The verification's failures in one line.
std::string Failures(const verify::Verification& v);
double WorstSettling(const verify::Verification& v);
double MaxPoleModulus(const Eigen::VectorXcd& p);

struct Evaluated {
  SpeedCandidate candidate;
  std::optional<SampledQuasilinearResult> ql;
};

// The three admissibility checks of both architectures: the sampled loop is
// stable, the principal quasilinear N >= n_min for the reference class, and
// the simulated effort inside the limits with the margin.
Evaluated Check(const Problem& problem, const DiscreteController& c, const lti::DiscreteStateSpace& plant_zoh,
                const RandomSignal& ref, const std::vector<double>& steps);

// The chosen controller, its quasilinear solution and full verification.
void Finish(const Problem& problem, const DiscreteController& c, const lti::DiscreteStateSpace& plant_zoh,
            const std::vector<double>& steps, DesignResult* r);

// When the fastest admissible speed misses a spec, slower speeds in steps of
// kBackOffFactor for the fastest admissible one that meets every spec.
std::optional<double> SlowerSpeedMeetingSpecs(const Problem& problem, double fastest, double slowest,
                                              const std::function<DiscreteController(double)>& build,
                                              const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& ref,
                                              const std::vector<double>& steps);

}  // namespace qlcc::design
