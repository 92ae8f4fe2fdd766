// The maglev example and its variants compiled once per test run, for every
// test that reads the emitted C (tests/codegen/CMakeLists.txt, fixture
// maglev_variants): each spec through driver::RunCompilePipeline, the
// pipeline qlcc compile runs, its files written into OUT/<name>/ as qlcc
// compile writes them, and into OUT/<name>/b2b/ the back-to-back replay: the
// compiler's loop scenarios on the plant sampled exactly (ZOH) as inputs.h
// with the driver (driver.c.in), and expected.json with the commands of the
// C++ model of the C and of the float64 loop.
//
//   qlcc_example_fixture OUT NAME=SPEC...
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/driver/compile_pipeline.h"
#include "compiler/design/sampled_plant.h"
#include "compiler/lti/discretize.h"
#include "compiler/spec/parse_spec.h"
#include "tests/codegen/codegen_harness.h"

namespace fs = std::filesystem;
using namespace qlcc;
using namespace qlcc::codegen::testing;

namespace {

int Fail(const std::string& what) {
  std::fprintf(stderr, "qlcc_example_fixture: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return Fail("usage: qlcc_example_fixture OUT NAME=SPEC...");
  const fs::path out = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) return Fail("not NAME=SPEC: " + arg);
    const std::string name = arg.substr(0, eq);
    std::string spec_arg = arg.substr(eq + 1);
    const bool force = spec_arg.size() > 6 && spec_arg.ends_with("+force");
    if (force) spec_arg.resize(spec_arg.size() - 6);
    const fs::path spec_path = fs::path(QLCC_SOURCE_DIR) / spec_arg;
    const std::string text = Read(spec_path);
    const ParseResult parsed = ParseSpec(text);
    if (!parsed.spec) return Fail(spec_path.string() + " does not parse");
    const LowerResult lowered = Lower(*parsed.spec);
    if (!lowered.problem) return Fail(spec_path.string() + " does not lower");
    const Problem& problem = *lowered.problem;
    driver::CompileOptions options;
    options.spec_file = spec_path.filename().string();
    options.spec_text = text;
    options.force = force;
    const driver::CompileRun run = driver::RunCompilePipeline(problem, options);
    if (run.exit_code() != (force ? 1 : 0) || !run.results.code_emitted)
      return Fail(spec_path.string() +
                  (force ? ": the forced compile did not emit C after failing verification (exit "
                         : ": the compile did not meet its specs (exit ") +
                  std::to_string(run.exit_code()) + ")");
    const fs::path dir = out / name;
    fs::remove_all(dir);
    for (const auto& [file, content] : run.files) Write(dir / file, content);

    const DiscreteController& controller = *run.results.design->controller;
    const lti::DiscreteStateSpace zoh = design::SampledPlant(problem, controller.sample_time);
    const Numeric numeric = problem.spec.implementation->numeric;
    const Case c = MakeCaseFromGenerated(*run.results.codegen, controller, problem.spec.reference, numeric,
                                         codegen::DiscretePlant{zoh.A, zoh.B.col(0), zoh.C.row(0)},
                                         problem.spec.implementation->prefix, dir / "b2b");
    const nlohmann::json expected = {
        {"prefix", c.prefix},
        {"numeric", codegen::NumericName(numeric)},
        {"expected", c.expected},
        {"reference", c.reference},
        {"model_real", c.model_real},
        {"u_lsb", c.u_lsb},
        {"actuator_range", problem.spec.saturation.max - problem.spec.saturation.min},
        {"worst_u_deviation", c.generated.loop ? c.generated.loop->worst_u_deviation : 0.0}};
    Write(dir / "b2b" / "expected.json", expected.dump() + "\n");
    std::printf("[ fixture ] %-22s %s: %zu files, %zu replay samples\n", name.c_str(), spec_arg.c_str(),
                run.files.size(), c.expected.size());
  }
  return 0;
}
