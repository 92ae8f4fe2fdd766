#pragma once
// The spec language v1 (dsl-spec/README.md), as parsed and validated. Field
// names follow the JSON; see dsl-spec/qlcc-spec.schema.json.
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"

namespace qlcc {

// A nonlinear plant written as equations. Strings are kept as
// written; compiler/spec/nonlinear_plant.* parses them.
struct NonlinearPlantSpec {
  std::vector<std::string> states;
  std::string input;
  std::string output;  // expression of the states
  double output_scale = 1.0;
  std::vector<std::pair<std::string, double>> parameters;  // in spec order
  std::vector<std::string> equations;                      // one per state, in state order
  // The spec wrote the equations as an object keyed by state name (pointers
  // /equations/<state>) rather than an array (pointers /equations/<i>).
  bool equations_keyed_by_state = false;
  std::vector<std::pair<std::string, double>> operating_point;  // given values
};

// A plant given by its zeros, poles and gain: G(s) = gain * prod(s - z) / prod(s - p).
// Complex values come in conjugate pairs (checked by ParseSpec).
struct ZpkSpec {
  std::vector<std::complex<double>> zeros;
  std::vector<std::complex<double>> poles;
  double gain = 1.0;
};

// A linear plant's operating point in absolute units (plant.operating_point):
// the input u0 that holds it at rest and the measurement y0 there. The model
// is in deviations from it.
struct OperatingPointSpec {
  double u0 = 0.0;
  double y0 = 0.0;
};

struct PlantSpec {
  enum class Kind { kTf, kZpk, kSs, kNonlinear };
  Kind kind = Kind::kTf;
  // For kTf and kZpk: the transfer function (zpk expanded); for kSs: the
  // given matrices and their transfer function; for kNonlinear: filled by
  // lowering (linearization).
  // ParseSpec validates without numerics (no lti:: calls): it fills `tf` for
  // kTf, `zpk` for kZpk and `ss` for kSs; Lower() expands zpk and converts ss
  // and stores the result in Problem::plant_tf and Problem::spec.plant.tf.
  lti::TransferFunction tf;
  std::optional<lti::StateSpace> ss;
  std::optional<NonlinearPlantSpec> nonlinear;
  std::optional<ZpkSpec> zpk;  // kZpk: as written
  std::optional<OperatingPointSpec> operating_point;  // kTf, kZpk, kSs
  // plant.uncertainty.gain (kTf, kZpk, kSs): the plant is k G with k anywhere
  // in [lo, hi], lo <= 1 <= hi (G as given is the nominal plant, k = 1).
  std::optional<std::pair<double, double>> gain_range;
  // plant.units: the names of the input's and the output's units, for the
  // report's headings and axes and the emitted README ("" when not given).
  // Time is always in seconds (every time in the spec is a *_s field).
  struct Units {
    std::string input, output;
  };
  Units units;
  // plant.uncertainty.operating_point (kNonlinear): one value the operating
  // point gives, `name`, anywhere in [lo, hi] (the maglev's gap): the loop
  // must meet the specs from rest at each such point. Lower fills
  // operating_levels: the corners, then seeded samples inside.
  struct OperatingRange {
    std::string name;
    double lo = 0.0, hi = 0.0;
    std::string pointer;  // of the range in the spec
  };
  struct OperatingLevel {
    double value = 0.0;  // of `name`
    double level = 0.0;  // the output there, relative to the nominal operating point's
    double u = 0.0;      // the input that holds it, absolute
    std::string kind;    // "corner" or "sample"
  };
  std::optional<OperatingRange> operating_range;
  std::vector<OperatingLevel> operating_levels;
};

struct Saturation {
  double min = 0.0;  // lo < 0
  double max = 0.0;  // hi > 0
  bool symmetric() const { return min == -max; }
};

// The actuator's limits in absolute units (actuator.range), min < max; Lower
// turns them into the deviations of Spec::saturation around u0.
struct ActuatorRange {
  double min = 0.0;
  double max = 0.0;
};

// Where the emitted C's signals sit: its r and y are absolute measurements
// and its command the absolute input, the design's deviations plus these
// (u0, y0 the operating point; u_min, u_max the absolute limits, the
// deviation limits plus u0). A plant given without one has u0 = y0 = 0 and
// u_min, u_max equal to the deviation limits.
struct SignalOffsets {
  double u0 = 0.0;
  double y0 = 0.0;
  double u_min = 0.0;
  double u_max = 0.0;
  bool any() const { return u0 != 0.0 || y0 != 0.0; }
};

// Gaussian, coloured by the unit-H2 third-order Butterworth filter of
// `bandwidth` rad/s (qlc-theory.md section 2).
struct RandomSignal {
  double sigma = 0.0;
  double mean = 0.0;
  double bandwidth = 0.0;
};

// kNone: the spec has no "reference" (r = 0, regulation against the
// disturbance; ParseSpec then requires a disturbance).
struct Reference {
  enum class Kind { kStep, kRandom, kNone };
  Kind kind = Kind::kStep;
  double step_max = 0.0;                // largest step to track (kStep), > 0
  std::optional<double> step_min;       // most negative step (default -step_max)
  // The smallest step magnitude that must be tracked (default step_max / 100).
  std::optional<double> step_smallest;
  RandomSignal random;                  // kRandom
};

// A load step at the plant input: d steps by `size` (the input's units) at
// `time_s` after the reference's step (default: once it has settled, one
// run length in) and stays.
struct LoadStep {
  double size = 0.0;
  std::optional<double> time_s;
  std::string pointer;  // where the spec gives it (JSON pointer), for diagnostics
};

// Bounds on the response to each load step (specs.disturbance), measured
// from the moment d steps, relative to the level the loop holds:
// peak_deviation = max |y - level|; recovery_time_s = when |y - level| is
// back inside the settling band of reference.step.max (2 % of it) for good.
// sigma_y bounds the RMS of y - level in the random runs, under the random
// load (and the sensor noise, when there is some), in the output's units.
struct DisturbanceSpecs {
  std::optional<double> peak_deviation;
  std::optional<double> recovery_time_s;
  std::optional<double> sigma_y;
  // The bounds on load step runs (sigma_y bounds the random runs).
  bool any() const { return peak_deviation || recovery_time_s; }
};

// Sensor noise added to every sample of the measurement the controller reads:
// white (independent samples of standard deviation sigma) without a
// bandwidth, else Gaussian of standard deviation sigma coloured by the unit-H2
// third-order Butterworth filter of `bandwidth` rad/s, sampled exactly.
struct SensorNoise {
  double sigma = 0.0;
  std::optional<double> bandwidth;
};

// The random inputs of a loop, either or both: the sensor noise and the
// random load at the plant input.
struct RandomInputs {
  std::optional<SensorNoise> noise;
  std::optional<RandomSignal> load;
  bool any() const { return noise || load; }
};

// specs.noise (with noise or a random load): the standard deviation of the controller's command u under
// the random inputs (sensor noise and random load), in the input's units
// (sigma_u) or in percent of half the actuator's span (sigma_u_pct), at most
// one of the two.
struct NoiseSpecs {
  std::optional<double> sigma_u;
  std::optional<double> sigma_u_pct;
  bool any() const { return sigma_u || sigma_u_pct; }
};
// The bound on sigma_u in the input's units: sigma_u, or sigma_u_pct / 100
// of (max - min) / 2; none without either.
std::optional<double> SigmaULimit(const NoiseSpecs& specs, const Saturation& saturation);

struct PerformanceSpecs {
  std::optional<double> overshoot_pct;
  std::optional<double> settling_time_s;  // 2 %
  std::optional<double> rise_time_s;      // 10-90 %
  std::optional<double> steady_state_error;  // relative to the step
  DisturbanceSpecs disturbance;
  NoiseSpecs noise;
  bool any_transient() const { return overshoot_pct || settling_time_s || rise_time_s; }
};

enum class Architecture { kFixed, kTf, kServo, kAdrc, kPid };
// The spec language's keyword of an architecture ("fixed", "tf", "servo",
// "adrc", "pid"), as controller.architecture spells it (spec_keywords.cc).
const char* ArchitectureKeyword(Architecture architecture);

// What the design may do with the saturation: keep it inactive (the
// simulated effort inside the limits, and N >= n_min when n_min is given) or
// accept it and boost the gains by 1/N (qlc-theory.md section 6).
enum class Intent { kInactive, kBoost };
// "inactive", "boost" (spec_keywords.cc).
const char* IntentKeyword(Intent intent);

struct ControllerSpec {
  Architecture architecture = Architecture::kServo;
  std::optional<lti::TransferFunction> tf;  // kFixed, kTf
  // kAdrc
  std::optional<double> b0;                 // default: plant high-frequency gain
  double observer_bandwidth_ratio = 5.0;    // wo = ratio * wc
  Intent intent = Intent::kInactive;
  // Intent inactive: when given, the principal quasilinear gain N of every
  // candidate must reach it (a stricter design); by default the simulated
  // loop alone judges, and N is reported.
  std::optional<double> n_min;
  double effort_margin = 0.1;  // simulated peak |u| stays within (1 - margin) of the limits
};

enum class Numeric { kFloat32, kFloat64, kQ15, kQ31 };
inline bool IsFixedPoint(Numeric n) { return n == Numeric::kQ15 || n == Numeric::kQ31; }

struct ImplementationSpec {
  double sample_time_s = 0.0;
  Numeric numeric = Numeric::kFloat64;
  std::string prefix;
  // Declared ranges of the measurement and the reference, for fixed-point
  // scaling; default from the reference and the trackable domain.
  std::optional<std::pair<double, double>> y_range;
  std::optional<std::pair<double, double>> r_range;
  bool force = false;  // emit C even when verification fails (header says so)
  // How the fixed-point step is written: a loop over coefficient tables, or
  // every multiply-accumulate written out (floating point: always written out).
  enum class Layout { kTables, kUnrolled };
  Layout layout = Layout::kTables;
  // Samples between the measurement and the command taking effect: 0 (u
  // computed from y_k acts from t_k) or 1 (it acts from t_{k+1}, as when the
  // firmware writes the command at the start of the next interrupt).
  int computation_delay = 0;
};

// A controller the report compares the design with (spec "baselines"), each
// simulated on the same saturated sampled loop as the design, judged by the
// same specs. Exactly one kind:
//   kTransferFunction  u = G_C (r - y), discretized by Tustin, no anti-windup;
//   kAdrc              linear ADRC with the given b0, wc = the specs' wn (or
//                      the given wc), wo = ratio wc, chosen without looking
//                      at the effort (a saturation-unaware design);
//   kArchitecture      qlcc's own design with another architecture.
struct BaselineSpec {
  enum class Kind { kTransferFunction, kAdrc, kArchitecture };
  Kind kind = Kind::kArchitecture;
  std::string name;  // the row's name in the report
  std::string note;  // shown beside it (the row's own note is appended)
  std::optional<lti::TransferFunction> tf;  // kTransferFunction
  double b0 = 0.0;                          // kAdrc
  std::optional<double> wc;                 // kAdrc; default the specs' wn
  double observer_bandwidth_ratio = 5.0;    // kAdrc
  Architecture architecture = Architecture::kServo;  // kArchitecture
};

struct Spec {
  int version = 1;
  std::string name;
  PlantSpec plant;
  Saturation saturation;  // deviations from u0 (filled by Lower from `actuator_range`)
  std::optional<ActuatorRange> actuator_range;
  Reference reference;
  // The random load disturbance (at most one: the quasilinear analysis
  // takes one) and the load steps, all at the plant input.
  std::optional<RandomSignal> disturbance;
  std::vector<LoadStep> load_steps;
  std::optional<SensorNoise> noise;  // at the sensor
  PerformanceSpecs specs;
  ControllerSpec controller;
  std::optional<ImplementationSpec> implementation;
  std::vector<BaselineSpec> baselines;
};

}  // namespace qlcc
