#pragma once
// The back-to-back harness of the emitted C (target_test.cc on the hand-made
// controllers, example_back_to_back_test.cc on the maglev example's designs):
// generate a controller, record the compiler's own closed-loop runs as (r, y)
// inputs with the commands its C++ model of the C gives, and run tools.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "compiler/codegen/fixed_point_step.h"
#include "compiler/codegen/float_step.h"
#include "compiler/codegen/generate_code.h"
#include "compiler/codegen/manifest.h"
#include "compiler/codegen/number_format.h"
#include "compiler/codegen/quantized_loop_check.h"

namespace qlcc::codegen::testing {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;
  std::string out;
};

inline RunResult RunCommand(const std::string& command) {
  RunResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline const char* kStrict = "-std=c99 -Wall -Wextra -Wconversion -Wshadow -pedantic -Werror";

inline bool IsFixed(Numeric n) { return n == Numeric::kQ15 || n == Numeric::kQ31; }

// A generated case on disk, with its recorded inputs and expected commands.
struct Case {
  std::string prefix;
  Numeric numeric;
  fs::path dir;
  CodegenResult generated;
  std::vector<double> expected;   // the model's commands (real units; raw for fixed)
  std::vector<double> reference;  // the float64 loop's commands (real units)
  std::vector<double> model_real; // the model's commands in real units
  double u_lsb = 0.0;             // fixed: resolution of u
};

// Writes the generated C of `controller` into `dir`, replays the code
// generator's loop scenarios for `reference` on `plant` through the C++ model
// of what the C computes, and writes the recorded (r, y) rows as inputs.h
// with the driver (CODEGEN_DRIVER).
inline Case MakeCaseFromGenerated(const CodegenResult& generated, const DiscreteController& ctl,
                                  const Reference& spec_reference, Numeric numeric, const DiscretePlant& plant,
                                  const std::string& prefix, const fs::path& dir) {
  Case c;
  c.numeric = numeric;
  c.prefix = prefix;
  c.dir = dir;
  c.generated = generated;
  if (c.generated.diagnostics.HasErrors()) return c;
  fs::remove_all(c.dir);
  for (const auto& [name, text] : c.generated.files) Write(c.dir / name, text);

  const ClosedLoopRunner runner = MakeDiscretePlantRunner(plant, DefaultLoopScenarios(spec_reference, 2000));
  // Float64 reference: the design stage's update.
  ControllerState ref_state;
  const ControllerCallable reference{[&](double y0) { ref_state = InitControllerState(ctl, y0); },
                                     [&](double r, double y) { return ControllerUpdate(ctl, &ref_state, r, y).v; }};
  const std::vector<LoopTrace> ref_traces = runner(reference);

  // The model of the C in the loop, in the design's deviations; the inputs
  // the C gets (absolute with an operating point: y0 + r, y0 + y) and the
  // commands it returns are recorded as the model sees them.
  std::vector<LoopTrace> traces;
  std::vector<std::array<double, 2>> c_inputs;  // (r, y) as passed to the C, per sample in run order
  std::vector<double> c_outputs;                // the model's command as the C returns it
  std::optional<FixedPointStep> fixed_model;
  std::optional<FloatStateSpaceStep<float>> float_model;
  std::optional<FloatStateSpaceStep<double>> double_model;
  const double y0 = ctl.offsets.y0, u0 = ctl.offsets.u0;
  // init(y_start) starts the model at rest at y0 + y_start; step(r, y) of the
  // absolute inputs returns the C's command in real units.
  auto run_model = [&](auto init, auto step) {
    return runner({[&, init](double y_start) { init(y_start); },
                   [&, step](double r, double y) {
                     c_inputs.push_back({r + y0, y + y0});
                     c_outputs.push_back(step(r + y0, y + y0));
                     return c_outputs.back() - u0;
                   }});
  };
  if (IsFixed(numeric)) {
    fixed_model.emplace(*c.generated.fixed_point);
    traces = run_model(
        [&](double y_start) {
          fixed_model->Reset();
          fixed_model->InitDeviation(y_start);
        },
        [&](double r, double y) { return fixed_model->StepReal(r, y); });
    c.u_lsb = std::ldexp(1.0, -c.generated.fixed_point->u.frac_bits);
  } else if (numeric == Numeric::kFloat32) {
    float_model.emplace(ctl);
    traces = run_model(
        [&](double y_start) {
          float_model->Reset();
          float_model->InitDeviation(y_start);
        },
        [&](double r, double y) {
          return static_cast<double>(float_model->Step(static_cast<float>(r), static_cast<float>(y)));
        });
  } else if (ctl.offsets.any()) {
    double_model.emplace(ctl);
    traces = run_model(
        [&](double y_start) {
          double_model->Reset();
          double_model->InitDeviation(y_start);
        },
        [&](double r, double y) { return double_model->Step(r, y); });
  } else {
    traces = ref_traces;
    for (const LoopTrace& t : traces) {
      for (size_t k = 0; k < t.u.size(); ++k) {
        c_inputs.push_back({t.r[k], t.y[k]});
        c_outputs.push_back(t.u[k]);
      }
    }
  }

  // inputs.h: rows {first-of-run flag, r, y} in the controller's type.
  const auto& fx = c.generated.fixed_point;
  const std::string type = numeric == Numeric::kFloat32 ? "float"
                           : numeric == Numeric::kFloat64 ? "double"
                           : numeric == Numeric::kQ15     ? "int16_t" : "int32_t";
  auto literal = [&](double v, int frac) {
    if (IsFixed(numeric)) return FormatIntLiteral(QuantizeSignal(v, frac, fx->word_bits), fx->word_bits);
    return numeric == Numeric::kFloat32 ? FormatFloatLiteral(v) : FormatDoubleLiteral(v);
  };
  // The C's init gets y0 + the run's first y (its bumpless start); the
  // driver inits with the first row's y.
  std::string rows;
  int count = 0;
  for (size_t run = 0; run < traces.size(); ++run) {
    const LoopTrace& t = traces[run];
    for (size_t k = 0; k < t.u.size(); ++k, ++count) {
      const auto& in = c_inputs[static_cast<size_t>(count)];
      const double out = c_outputs[static_cast<size_t>(count)];
      rows += fmt::format("  {{{}, {}, {}}},\n", k == 0 ? 1 : 0, literal(in[0], fx ? fx->r.frac_bits : 0),
                          literal(in[1], fx ? fx->y.frac_bits : 0));
      c.model_real.push_back(out);
      c.expected.push_back(IsFixed(numeric) ? static_cast<double>(QuantizeSignal(out, fx->u.frac_bits, fx->word_bits))
                                            : out);
      c.reference.push_back(ref_traces[run].u[k] + ctl.offsets.u0);
    }
  }
  if (c_inputs.size() != static_cast<size_t>(count)) ADD_FAILURE() << "the runner stepped the model outside the traces";
  Write(c.dir / "inputs.h",
        fmt::format("#include <stdint.h>\nstatic const int kCount = {};\nstatic const {} kInputs[{}][3] = {{\n{}}};\n",
                    count, type, count, rows));
  std::string driver = Read(CODEGEN_DRIVER);
  auto replace_all = [&driver](const std::string& from, const std::string& to) {
    for (size_t at = driver.find(from); at != std::string::npos; at = driver.find(from, at + to.size())) {
      driver.replace(at, from.size(), to);
    }
  };
  replace_all("@PREFIX@", c.prefix);
  replace_all("@TYPE@", type);
  replace_all("@PRINT@", IsFixed(numeric) ? "printf(\"%ld\\n\", (long)u)" : "print_value((double)u)");
  Write(c.dir / "driver.c", driver);
  return c;
}

// GenerateCode of `input`, then MakeCaseFromGenerated on input.plant.
inline Case MakeCaseFromInput(const CodegenInput& input, const std::string& prefix, const fs::path& dir) {
  return MakeCaseFromGenerated(GenerateCode(input), input.controller, input.spec.reference,
                               input.spec.implementation->numeric, *input.plant, prefix, dir);
}

// The driver's printed commands: raw integers (fixed point) or hex doubles.
inline std::vector<double> ParseOutputs(const std::string& out, bool fixed, std::string* tail) {
  std::vector<double> values;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line == "end") {
      *tail = "end";
      break;
    }
    if (fixed) {
      values.push_back(static_cast<double>(std::stoll(line)));
    } else {
      const uint64_t bits = std::stoull(line, nullptr, 16);
      double v;
      std::memcpy(&v, &bits, sizeof v);
      values.push_back(v);
    }
  }
  return values;
}

inline void RequireTool(const char* path, const char* package) {
  ASSERT_TRUE(path[0] != '\0') << "tool not found at configure time: install the Debian package '"
                               << package << "' (make setup)";
}


// The replayed commands against the case: the worst |got - model| (raw units
// for fixed point) and the worst |got - float64 loop| in real units, and, for
// float64, the first sample beyond 1e-9 relative of the design stage's update
// (-1 when none).
struct ReplayDeviation {
  double worst_model = 0.0;
  double worst_reference = 0.0;
  long first_float64_miss = -1;
};

inline ReplayDeviation CompareReplay(const Case& c, const std::vector<double>& got) {
  ReplayDeviation d;
  for (size_t k = 0; k < got.size() && k < c.expected.size(); ++k) {
    const double real = IsFixed(c.numeric) ? got[k] * c.u_lsb : got[k];
    d.worst_model = std::max(d.worst_model, std::abs(got[k] - c.expected[k]));
    d.worst_reference = std::max(d.worst_reference, std::abs(real - c.reference[k]));
    if (c.numeric == Numeric::kFloat64 && d.first_float64_miss < 0 &&
        std::abs(got[k] - c.reference[k]) > 1e-9 * std::max(1.0, std::abs(c.reference[k])))
      d.first_float64_miss = static_cast<long>(k);
  }
  return d;
}

}  // namespace qlcc::codegen::testing
