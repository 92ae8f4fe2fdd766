#include "compiler/codegen/generate_code.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/codegen/embedded_files.h"
#include "compiler/codegen/fixed_point_step.h"
#include "compiler/codegen/float_step.h"
#include "compiler/codegen/fnv1a.h"
#include "compiler/codegen/manifest.h"
#include "compiler/codegen/template_render.h"
#include "compiler/codegen/view_model.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/spec/c_identifier.h"

namespace qlcc::codegen {
namespace {

constexpr const char* kImpl = "/implementation";

// Quantization step of r and y needed by the spec: resolution_fraction of
// the steady-state error tolerance (default 1 %) of the smallest step
// magnitude the reference declares (for a random reference, its sigma).
double RequiredResolution(const Spec& spec, double resolution_fraction) {
  const double tolerance = spec.specs.steady_state_error.value_or(0.01);
  double step = 0.0;
  if (spec.reference.kind == Reference::Kind::kStep) {
    step = std::abs(spec.reference.step_max);
    if (spec.reference.step_min && *spec.reference.step_min != 0.0) {
      step = std::min(step, std::abs(*spec.reference.step_min));
    }
  } else {
    step = spec.reference.random.sigma;
  }
  return resolution_fraction * tolerance * step;
}

// Refuses a fixed-point numeric type whose word cannot hold a declared range
// at the resolution the spec needs.
void CheckRangesFit(const Spec& spec, const SignalRanges& ranges, double y0, Numeric numeric,
                    double resolution_fraction, Diagnostics& diags) {
  const int word = numeric == Numeric::kQ15 ? 16 : 32;
  const double needed = RequiredResolution(spec, resolution_fraction);
  if (!(needed > 0.0)) return;
  auto check = [&](const char* name, const Range& range, const std::string& pointer) {
    const double bound = FormatBound(range, y0);
    const int frac = FracBitsForBound(bound, 1.0, word);
    const double lsb = std::ldexp(1.0, -frac);
    if (lsb > needed) {
      const int bits = static_cast<int>(std::ceil(std::log2(bound / needed))) + 1;
      diags.Error(pointer, "range-does-not-fit",
                  fmt::format("{} range [{:g}, {:g}]{} needs {} bits for a resolution of {:g} "
                              "({:g} of the steady-state error tolerance {:g} times the step "
                              "{:g}); {} has {} bits, resolution {:g}",
                              name, range.lo, range.hi,
                              y0 != 0.0 ? fmt::format(" (absolute [{:g}, {:g}])", range.lo + y0, range.hi + y0) : "",
                              bits, needed, resolution_fraction, spec.specs.steady_state_error.value_or(0.01),
                              needed / (resolution_fraction * spec.specs.steady_state_error.value_or(0.01)),
                              NumericName(numeric), word, lsb),
                  numeric == Numeric::kQ15 ? "use numeric \"q31\" or a floating-point type, or "
                                             "narrow the declared range"
                                           : "use a floating-point type, or narrow the declared range");
    }
  };
  check("y", ranges.y, std::string(kImpl) + (spec.implementation && spec.implementation->y_range ? "/y_range" : "/numeric"));
  check("r", ranges.r, std::string(kImpl) + (spec.implementation && spec.implementation->r_range ? "/r_range" : "/numeric"));
}

void CheckController(const DiscreteController& c, Diagnostics& diags) {
  const int n = c.order();
  const bool shapes = c.Ac.cols() == n && c.Br.size() == n && c.By.size() == n && c.Bv.size() == n &&
                      c.Cc.size() == n && c.init_per_y.size() == n;
  if (!shapes) {
    diags.Error("", "codegen-internal", "the controller's matrices have inconsistent sizes");
    return;
  }
  const bool finite = c.Ac.allFinite() && c.Br.allFinite() && c.By.allFinite() && c.Bv.allFinite() &&
                      c.Cc.allFinite() && c.init_per_y.allFinite() && std::isfinite(c.Dr) &&
                      std::isfinite(c.Dy);
  if (!finite) diags.Error("", "codegen-not-finite", "a controller coefficient is not finite");
  if (!(c.sample_time > 0.0)) diags.Error("/implementation/sample_time_s", "codegen-sample-time",
                                          "the sample time is not positive");
  if (!(c.limits.min < c.limits.max)) diags.Error("/actuator/saturation", "codegen-limits",
                                                  "the actuator limits are empty");
}

// float32 C holds every coefficient and limit as a float: one beyond
// FLT_MAX (3.4e38) would be infinite in the emitted code.
void CheckFitsFloat32(const DiscreteController& c, Diagnostics& diags) {
  constexpr double kMax = std::numeric_limits<float>::max();
  double largest = std::max(std::abs(c.Dr), std::abs(c.Dy));
  auto take = [&](const auto& m) {
    if (m.size() > 0) largest = std::max(largest, m.cwiseAbs().maxCoeff());
  };
  take(c.Ac);
  take(c.Br);
  take(c.By);
  take(c.Bv);
  take(c.Cc);
  take(c.init_per_y);
  if (largest > kMax) {
    diags.Error("/implementation/numeric", "codegen-float32-range",
                fmt::format("a controller coefficient is {:.6g}, beyond the float32 range (+-{:.6g})", largest, kMax),
                "use numeric \"float64\", or rescale the plant's units");
  }
  if (std::max(std::abs(c.limits.min), std::abs(c.limits.max)) > kMax) {
    diags.Error("/actuator/saturation", "codegen-float32-range",
                fmt::format("the actuator limits [{:.6g}, {:.6g}] are beyond the float32 range (+-{:.6g})",
                            c.limits.min, c.limits.max, kMax),
                "use numeric \"float64\", or give limits in the float range");
  }
}

}  // namespace

std::string CheckPrefix(const std::string& name) {
  std::string why = CheckCPrefix(name);
  if (!why.empty()) return why;
  // Symbols are <prefix>_init_per_y and the like: keep them within C99's 31.
  if (name.size() > 20) return "it is longer than 20 characters (symbols add up to 11)";
  std::string lower = name;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == "qlcc" || lower.rfind("qlcc_", 0) == 0) return "qlcc_ is the runtime's prefix";
  return "";
}

CodegenResult RealizeCode(const CodegenInput& input, const CodegenOptions& options) {
  CodegenResult result;
  Diagnostics& diags = result.diagnostics;
  const DiscreteController& c = input.controller;
  if (!input.spec.implementation) {
    diags.Error("", "codegen-no-implementation", "the spec has no implementation block",
                "add \"implementation\": {\"prefix\": ..., \"numeric\": ..., \"sample_time_s\": ...}");
    return result;
  }
  const ImplementationSpec& impl = *input.spec.implementation;
  if (const std::string why = CheckPrefix(impl.prefix); !why.empty()) {
    diags.Error("/implementation/prefix", "codegen-prefix",
                fmt::format("prefix '{}' cannot be used: {}", CommentSafe(impl.prefix), why),
                "use a short C identifier of letters, digits and '_', starting with a letter");
  }
  CheckController(c, diags);
  if (impl.numeric == Numeric::kFloat32) CheckFitsFloat32(c, diags);
  if (diags.HasErrors()) return result;

  const Numeric numeric = impl.numeric;
  const SignalRanges ranges = ResolveSignalRanges(input.spec.implementation, input.spec.reference, c.limits);
  if (IsFixedPoint(numeric)) {
    CheckRangesFit(input.spec, ranges, c.offsets.y0, numeric, options.resolution_fraction, diags);
    if (diags.HasErrors()) return result;
  }

  ClosedLoopRunner runner = input.runner;
  if (!runner && input.plant) {
    runner = MakeDiscretePlantRunner(*input.plant, DefaultLoopScenarios(input.spec.reference, options.loop_steps));
  }

  // Re-verification and fixed-point design.
  try {
    // The float64 reference is the compiler's own update (design stage).
    ControllerState reference;
    Eigen::VectorXd peaks = Eigen::VectorXd::Zero(c.order());
    ControllerCallable reference_callable{
        [&](double y0) {
          reference = InitControllerState(c, y0);
          peaks = peaks.cwiseMax(reference.x.cwiseAbs());
        },
        [&](double r, double y) {
          const double v = ControllerUpdate(c, &reference, r, y).v;
          peaks = peaks.cwiseMax(reference.x.cwiseAbs());
          return v;
        }};
    if (IsFixedPoint(numeric)) {
      if (!runner) {
        diags.Error("/implementation/numeric", "codegen-needs-loop",
                    "fixed point is emitted only after the quantized loop is re-verified, and no plant "
                    "or simulator was given to code generation");
        return result;
      }
      // The float64 runs first: their state peaks bound integrator states.
      (void)runner(reference_callable);
      result.fixed_point = DesignFixedPoint(c, ranges, numeric, peaks, options.fixed_point);
      FixedPointStep model(*result.fixed_point);
      ControllerCallable fixed_callable{[&](double y0) {
                                          model.Reset();
                                          model.InitDeviation(y0);
                                        },
                                        [&](double r, double y) { return model.StepDeviation(r, y); }};
      result.loop = CheckQuantizedLoop(runner, reference_callable, fixed_callable,
                                       [&] { return model.state_saturations(); }, c,
                                       QuantizedCoefficients(*result.fixed_point, c), input.plant,
                                       options.loop);
    } else if (numeric == Numeric::kFloat32 && runner) {
      FloatStateSpaceStep<float> model(c);
      ControllerCallable float_callable{[&](double y0) {
                                          model.Reset();
                                          model.InitDeviation(y0);
                                        },
                                        [&](double r, double y) { return model.StepDeviation(r, y); }};
      result.loop = CheckQuantizedLoop(runner, reference_callable, float_callable, nullptr, c,
                                       Float32Coefficients(c), input.plant, options.loop);
    }
  } catch (const NumericalError& e) {
    diags.Error("/implementation/numeric", "codegen-numerical", e.what(), e.hint());
    return result;
  }
  if (result.loop && !result.loop->passed) {
    diags.Error("/implementation/numeric", "quantized-loop-fails",
                fmt::format("{} controller not emitted: {}", NumericName(numeric), result.loop->failure),
                numeric == Numeric::kQ15 ? "try numeric \"q31\" or a floating-point type"
                                         : "try a floating-point type, or narrow the declared ranges");
  }
  return result;
}

void EmitCode(const CodegenInput& input, CodegenResult& result, const CodegenOptions& options) {
  if (result.diagnostics.HasErrors()) return;
  const DiscreteController& c = input.controller;
  const ImplementationSpec& impl = *input.spec.implementation;
  const Numeric numeric = impl.numeric;
  const SignalRanges ranges = ResolveSignalRanges(input.spec.implementation, input.spec.reference, c.limits);
  ViewModelInput vm;
  vm.controller = &c;
  vm.prefix = impl.prefix;
  vm.numeric = numeric;
  vm.spec_name = input.spec.name;
  vm.spec_hash = Fnv1a64Hex(input.spec_text);
  vm.forced = input.forced;
  vm.ranges = ranges;
  vm.fixed = result.fixed_point ? &*result.fixed_point : nullptr;
  vm.loop = result.loop ? &*result.loop : nullptr;
  vm.layout = impl.layout;
  vm.computation_delay = impl.computation_delay;
  vm.input_unit = input.spec.plant.units.input;
  vm.output_unit = input.spec.plant.units.output;
  vm.operating_point_source = input.spec.plant.kind == PlantSpec::Kind::kNonlinear
                                  ? "the equilibrium qlcc solved for the nonlinear plant"
                                  : "plant.operating_point of the spec";
  result.view_model = BuildStateSpaceViewModel(vm);
  result.view_model["has_sil"] = false;
  if (input.sil) AddSilViewModel(*input.sil, c, result.view_model);
  result.state_bytes = StateBytes(numeric, c.order());
  result.step_cost = EstimateStepCost(numeric, impl.layout, c.order(), vm.fixed);

  for (const ManifestEntry& entry : ManifestEntriesFor(RealizationFor(c.architecture), numeric)) {
    const std::optional<std::string> source = LoadCodegenFile(entry.source, options.template_dir);
    if (!source) throw TemplateError("codegen: no template or runtime file " + entry.source);
    std::string name = entry.output;
    const auto at = name.find("{prefix}");
    if (at != std::string::npos) name.replace(at, 8, impl.prefix);
    result.files[name] = entry.render ? RenderTemplate(entry.source, *source, result.view_model) : *source;
  }
  if (input.sil) {
    const std::optional<std::string> source = LoadCodegenFile("sil.c.mustache", options.template_dir);
    if (!source) throw TemplateError("codegen: no template sil.c.mustache");
    result.files[impl.prefix + "_sil.c"] = RenderTemplate("sil.c.mustache", *source, result.view_model);
  }
  result.files["codegen-model.json"] = result.view_model.dump(2) + "\n";
}

CodegenResult GenerateCode(const CodegenInput& input, const CodegenOptions& options) {
  CodegenResult result = RealizeCode(input, options);
  EmitCode(input, result, options);
  return result;
}

}  // namespace qlcc::codegen
