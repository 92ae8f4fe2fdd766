#include "compiler/cli/analysis_output.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <fmt/format.h>

#include "compiler/cli/human_number.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/stochastic_linearization.h"
#include "compiler/report/report_document.h"
#include "compiler/report/report_json.h"

namespace qlcc::cli {

namespace {

std::string Percent(double relative) {
  if (!std::isfinite(relative)) return HumanNumber(relative);
  return fmt::format("{:+.1f} %", 100.0 * relative);
}

std::string SignalText(const RandomSignal& s) {
  return fmt::format("sigma = {}, mean = {}, bandwidth = {} rad/s", HumanNumber(s.sigma), HumanNumber(s.mean),
                     HumanNumber(s.bandwidth));
}

std::string Intervals(const qlc::GainStability& st) {
  std::string text;
  for (const qlc::GainInterval& iv : st.stable_intervals) {
    text += fmt::format("{}({}, {}{}", text.empty() ? "" : " U ", HumanNumber(iv.lower), HumanNumber(iv.upper),
                        iv.upper == 1.0 ? "]" : ")");
  }
  return text.empty() ? "none" : text;
}

std::string CriticalList(const qlc::GainStability& st) {
  std::string text;
  for (double c : st.critical_gains) text += (text.empty() ? "" : ", ") + fmt::format("{:.9g}", c);
  return text.empty() ? "none" : text;
}

// The design stage reports N, mu_u, sigma_u, sigma_e of its sampled
// solutions; the rest of a solution's keys follow from section 1 at that
// (mu_u, sigma_u): m and A directly, and the residual of both equations,
// max(|N - F_N|, |F_M - mu_r/P0|) (the mean balance of a loop with integral
// action, sampled_quasilinear_gain.h).
OutputJson SampledSolutionJson(const design::SampledQuasilinearSolution& s, const Saturation& sat,
                               const RandomSignal& reference, const lti::DcGain& plant_dc) {
  OutputJson j = {{"N", JsonNumber(s.N)},         {"mu_u", JsonNumber(s.mu_u)},
                  {"sigma_u", JsonNumber(s.sigma_u)}};
  if (std::isfinite(s.sigma_u) && s.sigma_u > 0.0 && std::isfinite(s.mu_u)) {
    const qlc::StochasticLinearization sl = qlc::LinearizeSaturation(sat.min, sat.max, s.mu_u, s.sigma_u);
    const double mean_target = plant_dc.infinite ? 0.0 : reference.mean / plant_dc.value;
    j["m"] = JsonNumber(sl.m);
    j["asymmetry"] = JsonNumber(sl.asymmetry);
    j["sigma_e"] = JsonNumber(s.sigma_e);
    j["residual"] = JsonNumber(std::max(std::abs(s.N - sl.N), std::abs(sl.M - mean_target)));
  } else {
    j["m"] = nullptr;
    j["asymmetry"] = nullptr;
    j["sigma_e"] = JsonNumber(s.sigma_e);
    j["residual"] = nullptr;
  }
  return j;
}

OutputJson ExistenceJson(const StepExistenceVerdict& v) {
  OutputJson j = {{"applicable", true},
                  {"exists", v.existence.exists},
                  {"max_step", JsonNumber(v.existence.max_step)},
                  {"min_step", JsonNumber(v.existence.min_step)},
                  {"max_step_infinite", std::isinf(v.existence.max_step)},
                  {"required_max", v.required_max},
                  {"required_min", v.required_min},
                  {"steady_state_error", v.steady_state_error}};
  if (!v.existence.exists) j["violated"] = v.existence.violated;
  j["reachable_output"] = {{"min", JsonNumber(v.existence.reachable_min)},
                           {"max", JsonNumber(v.existence.reachable_max)}};
  j["condition"] = "r0* <= hi P0 / (1 - e_ss*) (qlc-theory.md section 3)";
  return j;
}

OutputJson ReferenceClassJson(const ReferenceClass& rc) {
  OutputJson j = {{"source", rc.source}};
  if (rc.signal) {
    j["sigma_r"] = JsonNumber(rc.signal->sigma);
    j["mean"] = JsonNumber(rc.signal->mean);
    j["bandwidth"] = JsonNumber(rc.signal->bandwidth);
  }
  j["statement"] = rc.statement;
  return j;
}

// The designed loop (servo / ADRC): the design stage's own sampled
// quasilinear analysis under the keys of qlc::ToJson.
void AddDesignedLoop(const AnalyzedLoop& loop, OutputJson& j) {
  const design::DesignResult& d = *loop.design;
  const Problem& problem = *loop.problem;
  const Saturation& sat = problem.spec.saturation;
  OutputJson sols = OutputJson::array();
  if (d.quasilinear) {
    // qlc::ToJson lists solutions by increasing N; the design stage by decreasing N.
    std::vector<design::SampledQuasilinearSolution> ordered = d.quasilinear->solutions;
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.N < b.N; });
    for (const auto& s : ordered) sols.push_back(SampledSolutionJson(s, sat, d.reference_class, problem.plant_dc));
  }
  OutputJson q = {{"solutions", sols}, {"loop", "sampled (the designed discrete controller, ZOH plant)"}};
  if (d.quasilinear) {
    q["principal"] = SampledSolutionJson(d.quasilinear->principal, sat, d.reference_class, problem.plant_dc);
    q["sigma_u_linear"] = JsonNumber(d.quasilinear->sigma_u_linear);
    q["sigma_u_bound"] = JsonNumber(d.quasilinear->sigma_u_bound);
  } else {
    q["note"] = d.reason.empty() ? "the design stage produced no quasilinear analysis" : d.reason;
  }
  j["quasilinear"] = q;
  j["saturation"] = {{"min", sat.min}, {"max", sat.max}};
  if (d.adjoint_bandwidth) {
    j["adjoint_bandwidth"] = {{"omega_a", JsonNumber(d.adjoint_bandwidth->omega_a)},
                              {"zeta", JsonNumber(d.adjoint_bandwidth->zeta)},
                              {"wn", JsonNumber(d.adjoint_bandwidth->wn)},
                              {"binding", d.adjoint_bandwidth->binding}};
  }
  const qlc::TrackableDomain domain =
      qlc::ComputeTrackableDomain(problem.plant_dc, lti::DcGain{true, 1.0, 0}, sat);
  j["trackable_domain"] = {{"min", JsonNumber(domain.min)},
                           {"max", JsonNumber(domain.max)},
                           {"steady_gain", JsonNumber(domain.steady_gain)}};
  j["monte_carlo"] = nullptr;
  j["notes"] = OutputJson::array(
      {"the designed loop is sampled: its Monte Carlo counterpart is the simulation of the saturated "
       "sampled loop for steps of both signs, under verification as in qlcc compile's report"});
  // The design and its verification as the compile report writes them.
  report::CompileResults results;
  results.problem = &problem;
  results.design = d;
  const nlohmann::json doc = report::BuildReportDocument(results);
  j["design"] = OutputJson(report::ReplaceNonFinite(doc["design"]));
  j["verification"] = OutputJson(report::ReplaceNonFinite(doc["verification"]));
}

}  // namespace

OutputJson DiagnosticListJson(const Diagnostics& ds) {
  OutputJson list = OutputJson::array();
  for (const Diagnostic& d : ds.items()) {
    OutputJson o = {{"severity", SeverityName(d.severity)}, {"code", d.code},
                    {"pointer", d.pointer}, {"message", d.message}};
    if (!d.hint.empty()) o["hint"] = d.hint;
    if (d.line > 0) {
      o["line"] = d.line;
      o["column"] = d.column;
    }
    list.push_back(std::move(o));
  }
  return list;
}

OutputJson InvalidSpecJson(const Diagnostics& diagnostics) {
  return {{"valid", false}, {"diagnostics", DiagnosticListJson(diagnostics)}};
}

OutputJson AnalysisJson(const AnalyzedLoop& loop) {
  const Problem& problem = *loop.problem;
  const Spec& spec = problem.spec;
  OutputJson j = {{"valid", true}, {"name", spec.name},
                  {"architecture", ArchitectureKeyword(spec.controller.architecture)},
                  {"analyzed", loop.analysis.has_value() || loop.design.has_value()}};
  OutputJson l = {{"plant", lti::ToString(problem.plant_tf)}};
  if (spec.controller.tf) {
    l["controller"] = lti::ToString(*spec.controller.tf);
    l["free_gain"] = spec.controller.architecture == Architecture::kTf;
    l["analysed_gain"] = 1.0;
  }
  j["loop"] = l;
  j["reference_class"] = ReferenceClassJson(loop.reference_class);
  if (loop.analysis) {
    // nlohmann::json keeps its keys sorted; they are copied in that order.
    const nlohmann::json a = qlc::ToJson(*loop.analysis);
    for (const auto& [key, value] : a.items()) j[key] = OutputJson(value);
    if (loop.analysis->monte_carlo) {
      const qlc::MonteCarloOptions& o = loop.monte_carlo_options;
      j["monte_carlo"]["options"] = {{"horizon_time_constants", o.horizon_time_constants},
                                     {"burn_in_time_constants", o.burn_in_time_constants},
                                     {"step_fraction", o.step_fraction},
                                     {"batches", o.batches}};
    } else if (!j.contains("monte_carlo")) {
      // Requested but not run: why (the engine's note), and whether the
      // simulated loop diverged (a finding, not a failure of the analysis).
      std::string reason;
      for (const std::string& n : loop.analysis->notes)
        if (n.rfind("Monte Carlo not run", 0) == 0) reason = n;
      if (reason.empty()) {
        j["monte_carlo"] = nullptr;
      } else {
        j["monte_carlo"] = {{"run", false},
                            {"diverged", reason.find("diverged") != std::string::npos},
                            {"reason", reason},
                            {"seed", loop.monte_carlo_options.seed}};
      }
    }
  } else if (loop.design) {
    AddDesignedLoop(loop, j);
  }
  if (loop.existence) j["existence"] = ExistenceJson(*loop.existence);
  j["diagnostics"] = DiagnosticListJson(loop.diagnostics);
  return j;
}

namespace {

void PrintSolutions(const qlc::Analysis& a, bool verbose, std::ostream& out) {
  const auto& q = a.quasilinear;
  out << fmt::format("stability in N:   stable for N in {}; critical N: {}\n", Intervals(q.stability),
                     CriticalList(q.stability));
  out << fmt::format("solutions:        {} (N in (0, 1] with the loop stable{})\n", q.solutions.size(),
                     q.symmetric_zero_mean ? "; symmetric, zero mean: mu_u = 0" : "");
  for (const qlc::QuasilinearSolution& s : q.solutions) {
    out << fmt::format(
        "  N = {:<10}  mu_u = {:<11}  sigma_u = {:<10}  m = {:<11}  A = {:<9}  sigma_e = {:<10}  "
        "residual = {:.2g}\n",
        HumanNumber(s.N), HumanNumber(s.mu_u), HumanNumber(s.sigma_u), HumanNumber(s.m), HumanNumber(s.asymmetry),
        HumanNumber(s.sigma_e), s.residual);
    if (verbose) {
      out << fmt::format("      mu_e = {}  SRS = {}  I0 = {}  dsigma_u/dN = {}  solver: {}\n", HumanNumber(s.mu_e),
                         HumanNumber(s.srs), HumanNumber(s.i0), HumanNumber(s.dsigma_u_dN), s.method);
    }
  }
}

void PrintMonteCarlo(const qlc::Analysis& a, const qlc::MonteCarloOptions& o, bool verbose, std::ostream& out) {
  if (!a.monte_carlo) {
    out << "Monte Carlo:      not run\n";
    return;
  }
  const qlc::MonteCarloResult& mc = *a.monte_carlo;
  out << fmt::format(
      "Monte Carlo:      saturated loop simulated, {} samples, step {} s, seed {}, "
      "horizon {} time constants\n",
      mc.samples, HumanNumber(mc.step), mc.seed, HumanNumber(o.horizon_time_constants));
  auto figure = [&](const char* name, const qlc::MonteCarloEstimate& e) {
    return verbose ? fmt::format("{} = {} +- {}", name, HumanNumber(e.mean), HumanNumber(e.half_width_95))
                   : fmt::format("{} = {}", name, HumanNumber(e.mean));
  };
  out << "  simulated:      " << figure("sigma_u", mc.sigma_u) << "  " << figure("mu_u", mc.mu_u) << "  "
      << figure("sigma_e", mc.sigma_e)
      << fmt::format("  N_eff = {}  saturated {} %\n", HumanNumber(mc.N_effective),
                     HumanNumber(100.0 * mc.saturated_fraction));
  for (std::size_t i = 0; i < a.quasilinear.solutions.size() && i < a.monte_carlo_errors.size(); ++i) {
    const qlc::QuasilinearSolution& s = a.quasilinear.solutions[i];
    const qlc::PredictionError& e = a.monte_carlo_errors[i];
    out << fmt::format(
        "  vs N = {:<9}   sigma_u {} predicted / {} simulated ({}); sigma_e {} / {} ({}); "
        "N {} / {} ({})\n",
        HumanNumber(s.N), HumanNumber(s.sigma_u), HumanNumber(mc.sigma_u.mean), Percent(e.sigma_u),
        HumanNumber(s.sigma_e), HumanNumber(mc.sigma_e.mean), Percent(e.sigma_e), HumanNumber(s.N),
        HumanNumber(mc.N_effective), Percent(e.N));
  }
}

void PrintRootLocus(const qlc::RootLocus& rl, bool verbose, std::ostream& out) {
  const double k_lo = rl.points.empty() ? 0.0 : rl.points.front().K;
  const double k_hi = rl.points.empty() ? 0.0 : rl.points.back().K;
  out << fmt::format("S-root locus:     K G_C for K in [{}, {}] ({} gains); termination gain K_e* = {}\n",
                     HumanNumber(k_lo), HumanNumber(k_hi), rl.points.size(), HumanNumber(rl.termination_gain));
  if (rl.truncation) {
    std::string poles;
    for (const Eigen::VectorXcd& p : rl.truncation->poles)
      for (Eigen::Index i = 0; i < p.size(); ++i) poles += (poles.empty() ? "" : ", ") + HumanComplex(p(i));
    out << fmt::format("  truncation:     K0 = {} (I0 = {}), S-poles {}\n", HumanNumber(rl.truncation->K0),
                       HumanNumber(rl.truncation->I0), poles.empty() ? "none" : poles);
  } else {
    out << "  truncation:     I0 never reaches the truncation level\n";
  }
  if (!verbose) return;
  for (const qlc::RootLocusPoint& p : rl.points) {
    for (std::size_t i = 0; i < p.N.size(); ++i) {
      std::string poles;
      for (Eigen::Index k = 0; k < p.poles[i].size(); ++k)
        poles += (poles.empty() ? "" : ", ") + HumanComplex(p.poles[i](k));
      out << fmt::format("  K = {:<10} N = {:<10} K_e = {:<10} poles {}\n", HumanNumber(p.K), HumanNumber(p.N[i]),
                         HumanNumber(p.effective_gain[i]), poles);
    }
  }
}

void PrintExistence(const StepExistenceVerdict& v, std::ostream& out) {
  out << fmt::format("existence:        {} for steps {} .. {} (largest trackable {} .. {}, e_ss* = {})\n",
                     v.existence.exists ? "a controller exists" : "no controller exists", HumanNumber(v.required_min),
                     HumanNumber(v.required_max), HumanNumber(v.existence.min_step), HumanNumber(v.existence.max_step),
                     HumanNumber(v.steady_state_error));
}

void PrintDesignedLoop(const AnalyzedLoop& loop, std::ostream& out) {
  const design::DesignResult& d = *loop.design;
  out << fmt::format("designed loop:    {} ({}), {}\n", ArchitectureKeyword(d.architecture), IntentKeyword(d.intent),
                     d.feasible ? "meets the specs in simulation" : "not feasible: " + d.reason);
  if (d.adjoint_bandwidth) {
    out << fmt::format("adjoint bandwidth: Omega_a = {} rad/s (zeta = {}, wn = {} rad/s, binding {})\n",
                       HumanNumber(d.adjoint_bandwidth->omega_a), HumanNumber(d.adjoint_bandwidth->zeta),
                       HumanNumber(d.adjoint_bandwidth->wn), d.adjoint_bandwidth->binding);
  }
  if (!d.quasilinear) {
    out << "quasilinear:      none (the design stage stopped before it)\n";
    return;
  }
  const design::SampledQuasilinearResult& q = *d.quasilinear;
  out << fmt::format("quasilinear (sampled loop): sigma_u linear = {}, bound sqrt(2/pi) min(|lo|, hi) = {}\n",
                     HumanNumber(q.sigma_u_linear), HumanNumber(q.sigma_u_bound));
  for (const auto& s : q.solutions) {
    out << fmt::format("  N = {:<10}  mu_u = {:<11}  sigma_u = {:<10}  sigma_e = {}\n", HumanNumber(s.N),
                       HumanNumber(s.mu_u), HumanNumber(s.sigma_u), HumanNumber(s.sigma_e));
  }
  out << "Monte Carlo:      the designed (sampled) loop is checked by simulating steps; see qlcc compile's "
         "report (verification)\n";
}

}  // namespace

void PrintAnalysisText(const std::string& path, const AnalyzedLoop& loop, bool verbose, std::ostream& out) {
  const Problem& problem = *loop.problem;
  const Spec& spec = problem.spec;
  out << fmt::format("{}: analysis of \"{}\" (architecture {})\n", TerminalText(path), spec.name,
                     ArchitectureKeyword(spec.controller.architecture));
  out << "plant:            G_P(s) = " << lti::ToString(problem.plant_tf) << "\n";
  if (spec.controller.tf && loop.analysis) {
    out << "controller:       G_C(s) = " << lti::ToString(*spec.controller.tf)
        << (spec.controller.architecture == Architecture::kTf ? "  (free gain K: analysed at K = 1)" : "") << "\n";
  }
  out << fmt::format("saturation:       [{}, {}]\n", HumanNumber(spec.saturation.min),
                     HumanNumber(spec.saturation.max));
  out << "reference:        " << loop.reference_class.statement << "\n";
  if (spec.disturbance) out << "disturbance:      " << SignalText(*spec.disturbance) << " (at the plant input)\n";
  if (loop.analysis) {
    const qlc::Analysis& a = *loop.analysis;
    if (a.adjoint_bandwidth) {
      out << fmt::format("adjoint bandwidth: Omega_a = {} rad/s (zeta = {}, wn = {} rad/s, binding {})\n",
                         HumanNumber(a.adjoint_bandwidth->omega_a), HumanNumber(a.adjoint_bandwidth->zeta),
                         HumanNumber(a.adjoint_bandwidth->wn), a.adjoint_bandwidth->binding);
    }
    PrintSolutions(a, verbose, out);
    PrintMonteCarlo(a, loop.monte_carlo_options, verbose, out);
    if (a.root_locus) PrintRootLocus(*a.root_locus, verbose, out);
    out << fmt::format("trackable domain: {} < r0 < {}   ((1/C0 + P0) [lo, hi], C0 = {}, P0 = {})\n",
                       HumanNumber(a.trackable_domain.min), HumanNumber(a.trackable_domain.max),
                       HumanNumber(qlc::DcGainValue(a.controller_dc)), HumanNumber(qlc::DcGainValue(a.plant_dc)));
    for (const std::string& n : a.notes) out << "note:             " << n << "\n";
  } else if (loop.design) {
    PrintDesignedLoop(loop, out);
  } else {
    out << "analysis:         none (see the diagnostics on stderr)\n";
  }
  if (loop.existence) PrintExistence(*loop.existence, out);
}

}  // namespace qlcc::cli
