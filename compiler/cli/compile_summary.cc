#include "compiler/cli/compile_summary.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/cli/human_number.h"
#include "compiler/codegen/manifest.h"

namespace qlcc::cli {
namespace {

const char* ArchitectureLabel(Architecture a) {
  switch (a) {
    case Architecture::kServo: return "servo";
    case Architecture::kAdrc: return "ADRC";
    case Architecture::kPid:
      return "PID";
    case Architecture::kTf: return "tf (gain by the S-root locus)";
    case Architecture::kFixed: return "fixed-controller";
  }
  return "servo";
}

void PrintChecks(const std::vector<verify::SpecCheck>& checks, std::ostream& out) {
  for (const verify::SpecCheck& c : checks)
    out << fmt::format("    {:<20} {:>12} vs limit {:<12} {}\n", verify::MetricKey(c.metric), HumanNumber(c.value),
                       HumanNumber(c.limit), c.pass ? "met" : "MISSED");
}

// One line per verified run for the summary.
void PrintVerification(const verify::Verification& v, bool verbose, std::ostream& out) {
  for (const verify::StepRun& r : v.runs) {
    const std::string name = r.kind == verify::StepRun::Kind::kTransition
                                 ? fmt::format("transition {:+g} -> {:+g}", r.from, r.from + r.step)
                             : r.from != 0.0 ? fmt::format("step {:+g} from rest at {:+g}", r.step, r.from)
                                             : fmt::format("step {:+g}", r.step);
    out << fmt::format(
        "  {}: overshoot {} %, settling {} s, rise {} s, steady-state error {}, "
        "u in [{}, {}] (limit usage {}){}{}\n",
        name, HumanNumber(r.response.overshoot_pct), HumanNumber(r.response.settling_time_s),
        HumanNumber(r.response.rise_time_s), HumanNumber(r.response.steady_state_error), HumanNumber(r.effort.min_u),
        HumanNumber(r.effort.max_u), HumanNumber(r.effort.limit_usage),
        r.hold.limit_cycle ? fmt::format(", limit cycle of y {} peak to peak", HumanNumber(r.hold.peak_to_peak_y)) : "",
        r.meets_specs ? "" : "  -- misses a spec");
    if (verbose) PrintChecks(r.checks, out);
  }
  for (const verify::LoadStepRun& r : v.load_steps) {
    out << fmt::format("  load step {:+g} at level {:+g}: peak deviation {}, recovery {} s, u in [{}, {}]{}\n",
                       r.load.size, r.load.level, HumanNumber(r.peak_deviation), HumanNumber(r.recovery_time_s),
                       HumanNumber(r.effort.min_u), HumanNumber(r.effort.max_u),
                       r.meets_specs ? "" : "  -- misses a spec");
    if (verbose) PrintChecks(r.checks, out);
  }
  for (const verify::RandomRun& r : v.random_runs) {
    out << fmt::format("  random inputs at level {:+g}: sigma_u {}, sigma_y {}, u inside the limits {} of the time{}\n",
                       r.level, HumanNumber(r.sigma_u.mean), HumanNumber(r.sigma_y.mean), HumanNumber(r.N_effective),
                       r.meets_specs ? "" : "  -- misses a spec");
    if (verbose) PrintChecks(r.checks, out);
  }
}

}  // namespace

void PrintSuccess(const std::string& path, const driver::CompileRun& run, const std::string& shown, bool verbose,
                  bool removed_failed, const std::string& failed_dir, std::ostream& out) {
  const report::CompileResults& r = run.results;
  const Spec& spec = r.problem->spec;
  const verify::Verification& v = *r.verdict_verification();
  out << fmt::format("{}: {} design meets every spec in simulation of the saturated loop of the emitted {} C{}\n", path,
                     ArchitectureLabel(spec.controller.architecture), v.arithmetic,
                     r.nonlinear ? " (nonlinear model)" : "");
  PrintVerification(v, verbose, out);
  const double usage = verify::PeakLimitUsage(v);  // the transition may saturate
  if (r.nonlinear) {
    out << fmt::format(
        "  peak use of the limits {} on the nonlinear model (inside the limits required; "
        "the design kept the effort margin {} on the linear model)\n",
        HumanNumber(usage), HumanNumber(spec.controller.effort_margin));
  } else {
    out << fmt::format("  peak use of the limits {} (effort margin {} required, {} left)\n", HumanNumber(usage),
                       HumanNumber(spec.controller.effort_margin), HumanNumber(1.0 - usage));
  }
  if (r.nonlinear && r.nonlinear->largest_steps) {
    out << fmt::format("  nonlinear model: largest passing steps {} and {}\n",
                       HumanNumber(r.nonlinear->largest_steps->positive.largest_passing),
                       HumanNumber(r.nonlinear->largest_steps->negative.largest_passing));
  }
  const codegen::CodegenResult& c = *r.codegen;
  out << fmt::format("  C: {}, state {} bytes{}\n", codegen::NumericName(spec.implementation->numeric), c.state_bytes,
                     c.loop ? fmt::format(", quantized loop re-verified (worst |u - u_float64| = {})",
                                          HumanNumber(c.loop->worst_u_deviation))
                            : std::string());
  std::string files;
  for (const auto& [name, text] : run.files) files += (files.empty() ? "" : " ") + name;
  out << fmt::format("wrote {}/: {}\n", shown, files);
  if (removed_failed) out << fmt::format("removed the outdated {}/\n", failed_dir);
}

void PrintMissedSpecs(const std::string& path, const driver::CompileRun& run, bool verbose, std::ostream& out) {
  const report::CompileResults& r = run.results;
  if (!r.design || !r.design->verification) return;
  out << fmt::format("{}: qlcc found no {} design that meets every spec; the closest (simulated saturated loop):\n",
                     path, ArchitectureLabel(r.problem->spec.controller.architecture));
  PrintVerification(*r.verdict_verification(), verbose, out);
}

}  // namespace qlcc::cli
