#pragma once
// Verification of a design by simulation of the real saturated, sampled loop,
// for each step size: the discrete controller against the plant (exact ZOH
// for a linear plant, behind PlantSimulator), the metrics of
// verify/step_metrics.h checked against the specs, plus the discrete-time
// re-check of verify/sampled_loop_analysis.h.
//
// Verdict meets_specs = every run meets every given spec
//                       AND, when require_unsaturated, every step run keeps u inside the limits
//                           (saturated fraction 0 and limit usage <= 1 - effort_margin)
//                       AND, with check_hold, no run ends in a limit cycle (verify/hold_analysis.h)
//                       AND the bumpless start, when run, stays inside the settling band
//                       AND the sampled linear loop is stable (max |pole| < 1).
// The runs: one per step, each from rest; with a transition, one run that
// settles at `from` and then steps to `to` (a step of to - from, larger than
// any declared step: its performance is checked, the actuator may saturate);
// with a bumpless level, the loop started at rest there with r held.
// The controller is run through a ControllerImplementation, so the same
// verification judges the float64 design and the arithmetic that ships.
// Each load step is verified in its own run at each level of the reference
// (LoadStepCase): its peak deviation and recovery time are checked against
// specs.disturbance, its effort as a step run's, and a miss fails the verdict.
// A random load disturbance (`disturbance`) is simulated in its own run
// (loop at rest, r = y0) and reported. The random inputs together (the
// sensor noise and the random load) are simulated in a long run at each
// level of the reference (RandomRun), whose sigma_u and sigma_y are checked
// against specs.noise and specs.disturbance.sigma_y; the step and load step
// runs are noise-free (their figures are the deterministic response).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compiler/controller/controller_implementation.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/spec/spec.h"
#include "compiler/verify/loop_simulation.h"
#include "compiler/verify/hold_analysis.h"
#include "compiler/verify/plant_simulator.h"
#include "compiler/verify/sampled_loop_analysis.h"
#include "compiler/verify/step_metrics.h"

namespace qlcc::verify {

// A load step run: the loop holds `level` (relative to the rest output; r
// steps there at t = 0), and d steps by `size` at the plant input at
// `start_s` and stays. Default start: at once at rest (level 0), one run
// length after the reference's step otherwise (it has settled). The run
// lasts start + the run length; its figures are timed from the start.
struct LoadStepCase {
  double level = 0.0;
  double size = 0.0;
  std::optional<double> start_s;
};

struct VerifyOptions {
  // The "inactive" intent: the verdict requires that u never leaves the
  // limits. False for the "boost" intent (saturation accepted).
  bool require_unsaturated = true;
  // With require_unsaturated: the peak use of the limits must stay below
  // 1 - effort_margin (ControllerSpec::effort_margin).
  double effort_margin = 0.0;
  // Length of each run; 0 = automatic: max(20 tau, 3 x the settling-time
  // spec, 200 T), tau = -T / ln(max |closed-loop pole|), at most max_samples.
  double duration_s = 0.0;
  long max_samples = 200000;
  LoopSimulationOptions simulation;  // sub_steps: the fine grid of the metrics
  StepMetricsOptions metrics;
  SampledLoopOptions sampled_loop;
  std::optional<LoadDisturbance> disturbance;
  std::vector<LoadStepCase> load_steps;
  // A load step run has recovered once |y - level| stays within this band.
  double recovery_band = 0.0;
  bool keep_trajectories = true;  // for the report's plots
  // The extreme-to-extreme transition (levels relative to the rest output).
  struct Transition {
    double from = 0.0, to = 0.0;
  };
  std::optional<Transition> transition;
  // A bumpless start at rest at this output (relative to the rest output).
  std::optional<double> bumpless_level;
  // A limit cycle in the hold of a run fails the verdict.
  bool check_hold = false;
  // A random run at each of these levels (relative to the rest output) when
  // random_inputs has any; random_samples samples of statistics each after
  // one run length of settling (0 = automatic, RandomRunSamples).
  RandomInputs random_inputs;
  std::vector<double> random_levels;
  long random_samples = 0;
  // Step runs from rest at each of these levels (relative to the rest
  // output; the points of plant.uncertainty.operating_point), one per
  // level_steps entry, judged as the step runs from rest.
  std::vector<double> operating_levels;
  std::vector<double> level_steps;
};

// Options for a controller spec: "inactive" requires unsaturated runs with
// its effort_margin; "boost" accepts saturation.
VerifyOptions VerifyOptionsForController(const ControllerSpec& controller);
// The controller's options plus the spec's computation delay (in the loop
// simulation and the sampled-loop analysis) and its load steps: each at rest and at
// the extreme levels of a step reference (step_max and step_min), with the
// settling band of step_max (settling_band * step_max) as the
// recovery band; and its random inputs (noise, the random disturbance), run
// at the same levels.
VerifyOptions VerifyOptionsForSpec(const Spec& spec);
// The extreme steps of a step reference from rest at every point of an
// operating range (PlantSpec::operating_levels; those at the nominal level
// are the nominal runs), or at its corners only: for the verifications on
// the plant's own simulator (a linear model is the same at every level).
void AddOperatingLevels(const Spec& spec, bool corners_only, VerifyOptions* options);
// The random inputs a spec declares.
RandomInputs SpecRandomInputs(const Spec& spec);
// The automatic length of a random run's statistics: 2000 time constants of
// the loop (tau = -T / ln max|closed-loop pole|) and of a coloured input's
// filter (2 / bandwidth), between 20000 and 100000 samples (each run
// reports the 95 % half-width of its estimates).
long RandomRunSamples(double max_pole_modulus, double sample_time, const RandomInputs& inputs);
// The levels a load step is verified at: 0, then step_max and step_min of a
// step reference.
std::vector<double> LoadStepLevels(const Reference& reference);
// The recovery band of a load step: settling_band * step_max (0 without a
// step reference).
double RecoveryBand(const Reference& reference, const StepMetricsOptions& metrics = {});

// The extreme steps a reference declares: {step_max, step_min (default
// -step_max)}; what the design searches verify.
std::vector<double> StepsToVerify(const Reference& reference);
// The smallest step magnitude that must be tracked: reference.step.smallest,
// default step_max / 100.
double SmallestStep(const Reference& reference);
// The declared envelope, largest first: step_max, step_max / 10, smallest,
// then step_min, step_min / 10, -smallest, leaving out those smaller in
// magnitude than `smallest` and repeats.
std::vector<double> StepLadder(const Reference& reference);
// The output resolution the specs need for a step: a quarter of the
// steady-state error tolerance (default 1 %) times its size. A limit cycle in
// the hold may move y by this much.
double OutputResolutionNeeded(const PerformanceSpecs& specs, double step);

// What a check measures, each a figure of a simulated step run.
enum class Metric {
  kOvershoot,
  kSettlingTime,
  kRiseTime,
  kSteadyStateError,
  kSaturatedFraction,
  kLimitUsage,
  kPeakDeviation,  // of a load step run
  kRecoveryTime,   // of a load step run
  kSigmaU,         // of a random run: std(u)
  kSigmaY,         // of a random run: RMS of y - level
};
// Its name in report.json and in messages: "overshoot_pct", "settling_time_s",
// "rise_time_s", "steady_state_error", "saturated_fraction", "limit_usage",
// "peak_deviation", "recovery_time_s", "sigma_u", "sigma_y".
const char* MetricKey(Metric metric);

struct SpecCheck {
  Metric metric = Metric::kOvershoot;
  double value = 0.0;
  double limit = 0.0;
  bool pass = false;
  double margin = 0.0;  // limit - value (> 0 passes; -inf / +inf with an infinite value)
};

struct StepRun {
  enum class Kind { kStep, kTransition };
  Kind kind = Kind::kStep;
  // The level the step starts from: a transition's settled level, or the
  // rest level of a step from an operating point (0: from the nominal rest).
  double from = 0.0;
  double step_time_s = 0.0;      // when r steps (0 for a step from rest); the figures are timed from it
  double step = 0.0;             // the change of r
  StepResponseMetrics response;  // on the fine grid of the plant output
  EffortMetrics effort;          // on the samples of u
  std::vector<SpecCheck> checks;
  HoldFigures hold;
  bool meets_specs = false;
  std::optional<LoopTrajectory> trajectory;
};

struct BumplessStart {
  double level = 0.0;
  double peak_deviation = 0.0;  // max |y - level| on the fine grid
  double limit = 0.0;           // the settling band around the level
  double first_u = 0.0;         // the command of the first sample
  HoldFigures hold;
  bool met = false;
};

struct DisturbanceRun {
  LoadDisturbance disturbance;
  double peak_deviation = 0.0;  // max |y - y0| on the fine grid
  double peak_time_s = 0.0;
  double rms_deviation = 0.0;   // over the fine grid
  double final_deviation = 0.0; // mean of y - y0 over the final window
  EffortMetrics effort;
  std::optional<LoopTrajectory> trajectory;
};

struct LoadStepRun {
  LoadStepCase load;            // start_s resolved
  double band = 0.0;            // the recovery band
  double peak_deviation = 0.0;  // max |y - (y0 + level)| on the fine grid from the start
  double peak_time_s = 0.0;     // after the start
  // From the start until |y - level| stays within the band: 0 when it never
  // leaves it, +inf when it is outside at the end of the run.
  double recovery_time_s = 0.0;
  EffortMetrics effort;  // on the samples from the start
  std::vector<SpecCheck> checks;
  bool meets_specs = false;
  std::optional<LoopTrajectory> trajectory;
};

// A random run: r steps to `level` at t = 0 with the random inputs on from
// the start; after one run length of settling, the statistics of `samples`
// samples: u about its mean (sigma_u, mu_u, in the deviations of the
// limits), y about the level (sigma_y: the RMS of y - level at the samples),
// the fraction of samples outside the limits, and E[sat'(u)], the fraction
// inside (the simulated quasilinear gain N). Confidence half-widths from
// batch means (qlc::BatchMeansEstimate, 20 batches).
struct RandomRun {
  double level = 0.0;
  long samples = 0;
  double settle_s = 0.0;
  qlc::MonteCarloEstimate sigma_u, mu_u, sigma_y;
  double saturated_fraction = 0.0;
  double N_effective = 0.0;
  // Histogram of u over the statistics' samples: 60 equal bins from the
  // smallest to the largest u (for the report's plot).
  std::vector<double> u_histogram_edges;
  std::vector<std::int64_t> u_histogram_counts;
  std::vector<SpecCheck> checks;
  bool meets_specs = false;
};

struct Verification {
  std::string arithmetic = "float64";  // of the controller simulated (ControllerImplementation)
  double command_resolution = 0.0;
  std::vector<StepRun> runs;
  std::optional<BumplessStart> bumpless;
  std::string bumpless_note;  // why a requested bumpless start was not run
  std::optional<DisturbanceRun> disturbance;
  std::vector<LoadStepRun> load_steps;
  std::vector<RandomRun> random_runs;
  SampledLoopAnalysis sampled_loop;
  double sample_time = 0.0;
  double duration_s = 0.0;
  int sub_steps = 0;
  bool require_unsaturated = true;
  bool meets_specs = false;
  std::vector<std::string> failures;  // one line per failed check, for the report
};

// The largest use of the limits over the step runs from rest and the load
// step runs (the runs whose effort the inactive intent bounds; the
// transition may saturate).
double PeakLimitUsage(const Verification& v);

// The verification of a design on one plant of plant.uncertainty
// (spec/uncertain_plants.h): k G_P at a corner or a sample of the gain range.
struct PlantVerification {
  double gain = 1.0;
  std::string kind;  // "corner" or "sample"
  Verification verification;
};

// `plant_model` is the linear model for the sampled-loop check (for a linear
// plant, the plant itself). Throws NumericalError as the parts it calls do;
// `steps` must be non-empty and non-zero (asserted).
Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options = {});
// `implementation` is what runs in the loop; `coefficients` (the
// controller's, rounded as the implementation stores them) give the sampled
// loop's poles and margins, and the limits.
Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const DiscreteController& coefficients, ControllerImplementation& implementation,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options = {});
// A linear plant, simulated exactly (LinearPlantSimulator).
Verification VerifyDesign(const lti::StateSpace& plant,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options = {});

}  // namespace qlcc::verify
