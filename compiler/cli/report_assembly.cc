#include "compiler/cli/report_assembly.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/report/report_json.h"

namespace qlcc::cli {

namespace {

using nlohmann::json;
using report::JsonComplex;
using report::JsonNumber;

const char* NumericName(Numeric n) {
  switch (n) {
    case Numeric::kFloat32: return "float32";
    case Numeric::kFloat64: return "float64";
    case Numeric::kQ15: return "q15";
    case Numeric::kQ31: return "q31";
  }
  return "float64";
}

const char* PlantKind(PlantSpec::Kind k) {
  switch (k) {
    case PlantSpec::Kind::kTf: return "tf";
    case PlantSpec::Kind::kZpk: return "zpk";
    case PlantSpec::Kind::kSs: return "ss";
    case PlantSpec::Kind::kNonlinear: return "nonlinear";
  }
  return "tf";
}

json Polynomial(const lti::Polynomial& p) {
  json a = json::array();
  for (Eigen::Index i = 0; i < p.size(); ++i) a.push_back(JsonNumber(p(i)));
  return a;
}

// Sorted (real part descending, then imaginary part descending) so that the
// order does not depend on the eigenvalue solver's.
std::vector<std::complex<double>> Sorted(const Eigen::VectorXcd& v) {
  std::vector<std::complex<double>> s(v.data(), v.data() + v.size());
  std::sort(s.begin(), s.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return s;
}

json ComplexList(const std::vector<std::complex<double>>& z) {
  json a = json::array();
  for (auto c : z) a.push_back(JsonComplex(c));
  return a;
}

json Figures(const verify::Verification& v) {
  double os = 0, ts = 0, tr = 0, ess = 0, umax = 0, sat = 0;
  for (const verify::StepRun& r : v.runs) {
    os = std::max(os, r.response.overshoot_pct);
    ts = std::max(ts, r.response.settling_time_s);
    tr = std::max(tr, r.response.rise_time_s);
    ess = std::max(ess, r.response.steady_state_error);
    umax = std::max(umax, r.effort.max_abs_u);
    sat = std::max(sat, r.effort.saturated_fraction);
  }
  return {{"overshoot_pct", JsonNumber(os)},       {"settling_time_s", JsonNumber(ts)},
          {"rise_time_s", JsonNumber(tr)},         {"steady_state_error", JsonNumber(ess)},
          {"max_abs_u", JsonNumber(umax)},         {"saturated_fraction", JsonNumber(sat)}};
}

double PeakLimitUsage(const verify::Verification& v) {
  double usage = 0.0;
  for (const verify::StepRun& r : v.runs) usage = std::max(usage, r.effort.limit_usage);
  return usage;
}

json PlantJson(const Problem& problem) {
  const Eigen::VectorXcd poles = problem.spec.plant.kind == PlantSpec::Kind::kSs
                                     ? lti::Poles(problem.plant_ss)
                                     : lti::Poles(problem.plant_tf);
  double scale = 1.0;
  bool stable = true;
  for (Eigen::Index i = 0; i < poles.size(); ++i) scale = std::max(scale, std::abs(poles(i)));
  // A pole within rounding of the axis (an integrator computed as 1e-17) is on it.
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    if (poles(i).real() >= -1e-9 * scale) stable = false;
  return {{"transfer_function", lti::ToString(problem.plant_tf)},
          {"numerator", Polynomial(problem.plant_tf.num)},
          {"denominator", Polynomial(problem.plant_tf.den)},
          {"poles", ComplexList(Sorted(poles))},
          {"zeros", ComplexList(Sorted(lti::Zeros(problem.plant_tf)))},
          {"dc_gain", JsonNumber(qlc::DcGainValue(problem.plant_dc))},
          {"stable", stable},
          {"order", problem.plant_ss.order()}};
}

json ExistenceJson(const Problem& problem, const design::StepExistence& ex) {
  const Spec& spec = problem.spec;
  if (spec.reference.kind != Reference::Kind::kStep) return nullptr;
  const double e_ss = spec.specs.steady_state_error.value_or(0.0);
  const double step_max = spec.reference.step_max;
  const double step_min = spec.reference.step_min.value_or(-step_max);
  json e = {{"exists", ex.exists},
            {"theory_section", "3"},
            {"P0", JsonNumber(ex.plant_dc_gain)},
            {"C0", "inf"},
            {"C0_reason", "the design assumes a controller with integral action (design::CheckStepExistence)"},
            {"lo", spec.saturation.min},
            {"hi", spec.saturation.max},
            {"r0_max", step_max},
            {"r0_min", step_min},
            {"e_ss_max", e_ss},
            {"trackable_domain", {{"lo", JsonNumber(ex.largest_negative_step)},
                                  {"hi", JsonNumber(ex.largest_positive_step)}}},
            {"largest_trackable_step", {{"positive", JsonNumber(ex.largest_positive_step)},
                                        {"negative", JsonNumber(ex.largest_negative_step)}}},
            {"steady_state_inputs", ex.steady_state_inputs}};
  if (e_ss >= 0.0 && e_ss < 1.0) {
    const qlc::Existence bound =
        qlc::CheckControllerExistence(problem.plant_dc, spec.saturation, step_max, step_min, {e_ss});
    e["bound"] = JsonNumber(bound.max_step);
    e["bound_negative"] = JsonNumber(bound.min_step);
  }
  if (!ex.exists) e["reason"] = ex.reason;
  return e;
}

json MonteCarloJson(const CompileRun& run, const char* loop) {
  const qlc::MonteCarloResult& mc = *run.monte_carlo;
  auto est = [](const qlc::MonteCarloEstimate& e) {
    return json{{"mean", JsonNumber(e.mean)}, {"half_width_95", JsonNumber(e.half_width_95)}};
  };
  return {{"sigma_u", est(mc.sigma_u)},
          {"mu_u", est(mc.mu_u)},
          {"sigma_e", est(mc.sigma_e)},
          {"mu_e", est(mc.mu_e)},
          {"N_effective", JsonNumber(mc.N_effective)},
          {"saturated_fraction", JsonNumber(mc.saturated_fraction)},
          {"samples", mc.samples},
          {"seed", mc.seed},
          {"step_s", mc.step},
          {"loop", loop}};
}

json TfRootLocusJson(const CompileRun& run) {
  const design::TfGainDesign& tf = *run.design->tf;
  json rl = {{"termination_gain", JsonNumber(tf.termination_gain)}};
  if (!run.tf_loci) return rl;
  const TfLocusPlots& loci = *run.tf_loci;
  rl["termination_points"] = ComplexList(loci.root_locus.termination_points);
  if (loci.truncation_gain) rl["truncation_gain"] = JsonNumber(*loci.truncation_gain);
  else if (!loci.truncation_note.empty()) rl["truncation_note"] = loci.truncation_note;
  rl["truncation_points"] = ComplexList(loci.root_locus.truncation_points);
  json in_region = json::array();
  for (const auto& [lo, hi] : loci.region_effective_gains) in_region.push_back({JsonNumber(lo), JsonNumber(hi)});
  rl["region_effective_gains"] = in_region;
  rl["max_effective_gain"] = JsonNumber(loci.max_effective_gain);
  if (loci.root_locus.admissible_region)
    rl["admissible_region"] = {{"max_real_part", JsonNumber(loci.root_locus.admissible_region->max_real_part)},
                               {"min_damping", JsonNumber(loci.root_locus.admissible_region->min_damping)}};
  if (loci.tracking_error) {
    const report::TrackingErrorLocusPlotData& te = *loci.tracking_error;
    json t = {{"reference_mean", JsonNumber(te.reference_mean.value_or(0.0))},
              {"reference_sigma", JsonNumber(te.reference_sigma.value_or(0.0))},
              {"points", te.gain.size()}};
    if (te.permissible_error) t["permissible_error"] = JsonNumber(*te.permissible_error);
    rl["tracking_error_locus"] = t;
  } else if (!loci.tracking_error_note.empty()) {
    rl["tracking_error_locus_note"] = loci.tracking_error_note;
  }
  return rl;
}

// tf and fixed: the continuous quasilinear analysis of u = K G_C (r - y) at
// the chosen gain (design/tf_gain_design.h), against qlc's Monte Carlo.
json TfQuasilinearJson(const CompileRun& run) {
  const design::DesignResult& d = *run.design;
  const design::TfGainDesign& tf = *d.tf;
  json sols = json::array();
  for (const qlc::QuasilinearSolution& s : tf.solutions) {
    sols.push_back({{"N", JsonNumber(s.N)}, {"mu_u", JsonNumber(s.mu_u)}, {"sigma_u", JsonNumber(s.sigma_u)},
                    {"m", JsonNumber(s.m)}, {"asymmetry", JsonNumber(s.asymmetry)},
                    {"sigma_e", JsonNumber(s.sigma_e)}, {"mu_e", JsonNumber(s.mu_e)},
                    {"residual", JsonNumber(s.residual)}});
  }
  json j = {{"theory_section", "2, 5"},
            {"loop", "u = K G_C (r - y) at the chosen K, continuous (qlc/quasilinear_gain.h)"},
            {"reference_class", {{"sigma_r", d.reference_class.sigma},
                                 {"mean", d.reference_class.mean},
                                 {"bandwidth", d.reference_class.bandwidth}}},
            {"solutions", sols},
            {"K", JsonNumber(tf.K)},
            {"truncation_indicator", JsonNumber(tf.truncation_indicator)},
            {"root_locus", TfRootLocusJson(run)}};
  if (!tf.solutions.empty()) {
    j["selected"] = 0;  // the largest-N solution, the one the design uses
    j["srs"] = JsonNumber(tf.solutions.front().srs);
  }
  if (run.monte_carlo) {
    j["monte_carlo"] = MonteCarloJson(run, "u = K G_C (r - y), continuous loop sampled exactly (qlc/monte_carlo.h)");
  } else if (!run.monte_carlo_note.empty()) {
    j["monte_carlo_note"] = run.monte_carlo_note;
  }
  return j;
}

json QuasilinearJson(const CompileRun& run) {
  const design::DesignResult& d = *run.design;
  if (d.tf) return TfQuasilinearJson(run);
  if (!d.quasilinear) return nullptr;
  const design::SampledQuasilinearResult& q = *d.quasilinear;
  json sols = json::array();
  std::optional<std::size_t> selected;
  for (std::size_t i = 0; i < q.solutions.size(); ++i) {
    const auto& s = q.solutions[i];
    // A mean below rounding of sigma_u is zero (the symmetric reference class
    // has mu_r = 0), so its relative difference to the Monte Carlo reads nan
    // instead of a meaningless 1e10.
    const double mu_u = std::abs(s.mu_u) <= 1e-9 * std::abs(s.sigma_u) ? 0.0 : s.mu_u;
    sols.push_back({{"N", JsonNumber(s.N)}, {"mu_u", JsonNumber(mu_u)}, {"sigma_u", JsonNumber(s.sigma_u)},
                    {"sigma_e", JsonNumber(s.sigma_e)}});
    if (!selected && s.N == q.principal.N) selected = i;
  }
  json j = {{"theory_section", "2, 6"},
            {"loop", "the design's sampled two-degree-of-freedom loop with v = N u + m "
                     "(design/sampled_quasilinear_gain.h), reference class r = sigma_r F_Omega_a w"},
            {"reference_class", {{"sigma_r", d.reference_class.sigma},
                                 {"mean", d.reference_class.mean},
                                 {"bandwidth", d.reference_class.bandwidth}}},
            {"solutions", sols},
            {"sigma_u_linear", JsonNumber(q.sigma_u_linear)},
            {"sigma_u_bound", JsonNumber(q.sigma_u_bound)},
            {"n_min", d.n_min}};
  if (selected) {
    j["selected"] = *selected;
    if (d.reference_class.sigma > 0.0) j["srs"] = JsonNumber(q.principal.sigma_e / d.reference_class.sigma);
  }
  if (run.monte_carlo) {
    j["monte_carlo"] = MonteCarloJson(run, "the discrete controller and the ZOH plant, r sampled exactly "
                                           "(cli/sampled_monte_carlo.h)");
  } else if (!run.monte_carlo_note.empty()) {
    j["monte_carlo_note"] = run.monte_carlo_note;
  }
  return j;
}

json StepLimitJson(const verify::LargestStepResult& r) {
  return {{"largest_passing", JsonNumber(r.largest_passing)},
          {"smallest_failing", JsonNumber(r.smallest_failing)},
          {"whole_range_passes", r.largest_passes},
          {"no_step_passes", r.smallest_fails},
          {"converged", r.converged},
          {"evaluations", r.evaluations}};
}

json VerificationJson(const CompileRun& run) {
  const design::DesignResult& d = *run.design;
  if (!d.verification) return nullptr;
  const verify::Verification& linear = *d.verification;
  const ControllerSpec& cs = run.problem->spec.controller;
  json v;
  bool meets = linear.meets_specs;
  const verify::Verification* main = &linear;
  if (run.nonlinear) {
    const NonlinearCheck& nl = *run.nonlinear;
    json nonlinear = {{"error", nl.error.empty() ? json(nullptr) : json(nl.error)}};
    if (nl.largest_steps) {
      nonlinear["largest_passing_steps"] = {{"positive", StepLimitJson(nl.largest_steps->positive)},
                                            {"negative", StepLimitJson(nl.largest_steps->negative)}};
    }
    if (nl.verification) {
      main = &*nl.verification;
      v = verify::ToJson(*nl.verification);
      v["simulation"]["plant_integration"] =
          "the nonlinear equations of plant.nonlinear, adaptive Dormand-Prince 5(4), input held over each sub-step";
      meets = meets && nl.verification->meets_specs;
    } else {
      v = verify::ToJson(linear);
      meets = false;
    }
    v["plant_model"] = nl.verification ? "nonlinear" : "linearized (the nonlinear run failed)";
    v["linear_model"] = verify::ToJson(linear);
    nonlinear["effort_margin"] = 0.0;
    nonlinear["effort_margin_note"] =
        "on the nonlinear model the verdict needs u inside the limits (margin 0): the spec's effort "
        "margin is the reserve, chosen on the linear model, for exactly this model error";
    v["nonlinear"] = nonlinear;
    if (!nl.error.empty()) v["failures"].push_back("nonlinear model: " + nl.error);
  } else {
    v = verify::ToJson(linear);
    v["plant_model"] = run.problem->spec.plant.kind == PlantSpec::Kind::kNonlinear ? "linearized" : "linear";
  }
  v["meets_specs"] = meets;
  const double usage = PeakLimitUsage(*main);
  v["effort"] = {{"peak_limit_usage", JsonNumber(usage)},
                 {"effort_margin_required", run.nonlinear && run.nonlinear->verification ? 0.0 : cs.effort_margin},
                 {"effort_margin_achieved", JsonNumber(1.0 - usage)},
                 {"require_unsaturated", main->require_unsaturated},
                 {"meaning", "limit usage = peak of u / hi (or u / lo) over the simulated steps; the "
                             "inactive intent needs usage <= 1 - effort_margin"}};
  return v;
}

json CodegenJson(const CompileRun& run) {
  if (!run.codegen) return nullptr;
  codegen::CodegenResult c = *run.codegen;
  // ReportJson reads the view model, which a failed generation never built.
  if (!c.view_model.is_object()) c.view_model = json::object();
  json j = c.ReportJson();
  json files = json::array();
  for (const auto& [name, text] : c.files) files.push_back({{"name", name}, {"bytes", text.size()}});
  j["files"] = files;
  j["numeric"] = NumericName(run.problem->spec.implementation->numeric);
  j["prefix"] = run.problem->spec.implementation->prefix;
  j["emitted"] = run.code_emitted;
  j["forced"] = run.forced;
  json diags = json::array();
  for (const Diagnostic& dg : c.diagnostics.items()) {
    diags.push_back({{"severity", SeverityName(dg.severity)}, {"pointer", dg.pointer},
                     {"message", dg.message}, {"hint", dg.hint}});
  }
  j["diagnostics"] = diags;
  if (j.contains("macs_per_step") && !j["macs_per_step"].is_number()) j.erase("macs_per_step");
  return j;
}

// The samples of a run, thinned to at most `max_points` for the plot.
report::StepTrajectory PlotTrajectory(const verify::LoopTrajectory& t, double step, std::size_t max_points) {
  report::StepTrajectory s;
  s.r0 = step;
  const std::size_t n = t.t.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  for (std::size_t k = 0; k < n; k += stride) {
    s.t.push_back(t.t[k]);
    s.r.push_back(t.r[k]);
    s.y.push_back(t.y[k]);
    s.u.push_back(t.u[k]);
    s.v.push_back(t.v[k]);
  }
  return s;
}

}  // namespace

bool IsSeedMaglevPlant(const Problem& problem, double* output_scale) {
  const lti::TransferFunction& g = problem.plant_tf;
  if (g.den.size() != 4 || g.num.size() != 1 || g.den(0) == 0.0) return false;
  const double seed_den[4] = {1.0, 212.615, -980.0, -208362.7};
  for (int i = 0; i < 4; ++i) {
    const double c = g.den(i) / g.den(0);
    if (std::abs(c - seed_den[i]) > 1e-6 * std::max(1.0, std::abs(seed_den[i]))) return false;
  }
  const double gain = g.num(0) / g.den(0);
  for (double scale : {1.0, 1000.0}) {
    const double seed_gain = -3473.12 * scale;
    if (std::abs(gain - seed_gain) <= 1e-6 * std::abs(seed_gain)) {
      if (output_scale) *output_scale = scale;
      return true;
    }
  }
  return false;
}

json SpecEcho(const Spec& spec, const std::string& spec_file) {
  json reference;
  switch (spec.reference.kind) {
    case Reference::Kind::kStep:
      reference = {{"kind", "step"},
                   {"step_max", spec.reference.step_max},
                   {"step_min", spec.reference.step_min.value_or(-spec.reference.step_max)}};
      break;
    case Reference::Kind::kRandom:
      reference = {{"kind", "random"},
                   {"sigma", spec.reference.random.sigma},
                   {"mean", spec.reference.random.mean},
                   {"bandwidth", spec.reference.random.bandwidth}};
      break;
    case Reference::Kind::kNone: reference = {{"kind", "none"}}; break;
  }
  json specs = json::object();
  if (spec.specs.overshoot_pct) specs["overshoot_pct"] = *spec.specs.overshoot_pct;
  if (spec.specs.settling_time_s) specs["settling_time_s"] = *spec.specs.settling_time_s;
  if (spec.specs.rise_time_s) specs["rise_time_s"] = *spec.specs.rise_time_s;
  if (spec.specs.steady_state_error) specs["steady_state_error"] = *spec.specs.steady_state_error;
  const ControllerSpec& c = spec.controller;
  json controller = {{"architecture", ArchitectureKeyword(c.architecture)},
                     {"intent", c.intent},
                     {"n_min", c.n_min},
                     {"effort_margin", c.effort_margin}};
  if (c.architecture == Architecture::kAdrc) {
    controller["observer_bandwidth_ratio"] = c.observer_bandwidth_ratio;
    if (c.b0) controller["b0"] = *c.b0;
  }
  json e = {{"file", spec_file},
            {"name", spec.name},
            {"plant", {{"kind", PlantKind(spec.plant.kind)}, {"transfer_function", lti::ToString(spec.plant.tf)}}},
            {"saturation", {{"min", spec.saturation.min}, {"max", spec.saturation.max}}},
            {"reference", reference},
            {"specs", specs},
            {"controller", controller}};
  if (spec.disturbance) {
    e["disturbance"] = {{"sigma", spec.disturbance->sigma},
                        {"mean", spec.disturbance->mean},
                        {"bandwidth", spec.disturbance->bandwidth}};
  }
  if (spec.implementation) {
    const ImplementationSpec& im = *spec.implementation;
    json impl = {{"sample_time_s", im.sample_time_s},
                 {"numeric", NumericName(im.numeric)},
                 {"prefix", im.prefix},
                 {"force", im.force}};
    if (im.y_range) impl["y_range"] = {im.y_range->first, im.y_range->second};
    if (im.r_range) impl["r_range"] = {im.r_range->first, im.r_range->second};
    e["implementation"] = impl;
  }
  return e;
}

json AssembleReportDocument(const CompileRun& run) {
  const Problem& problem = *run.problem;
  json doc = {{"name", problem.spec.name},
              {"spec", SpecEcho(problem.spec, run.spec_file)},
              {"plant", PlantJson(problem)},
              {"existence", nullptr},
              {"adjoint_bandwidth", nullptr},
              {"quasilinear", nullptr},
              {"design", nullptr},
              {"verification", nullptr},
              {"codegen", nullptr}};
  if (run.design) {
    const design::DesignResult& d = *run.design;
    doc["existence"] = ExistenceJson(problem, d.existence);
    if (d.adjoint_bandwidth) {
      doc["adjoint_bandwidth"] = {{"omega_a", d.adjoint_bandwidth->omega_a},
                                  {"zeta", d.adjoint_bandwidth->zeta},
                                  {"wn", d.adjoint_bandwidth->wn},
                                  {"binding", d.adjoint_bandwidth->binding},
                                  {"theory_section", "4"}};
    }
    doc["quasilinear"] = QuasilinearJson(run);
    if (d.controller || d.servo || d.adrc) {
      json dj = design::ToJson(d)["design"];
      if (run.predicted) {
        dj["predicted"] = Figures(*run.predicted);
        dj["predicted"]["source"] =
            "the same sampled loop without the saturation (N = 1): the linear model the "
            "quasilinear-inactive design relies on";
      }
      json warnings = json::array();
      for (const Diagnostic& w : d.diagnostics.items())
        if (w.severity != Severity::kError) warnings.push_back({{"pointer", w.pointer}, {"message", w.message}});
      dj["warnings"] = warnings;
      doc["design"] = dj;
    }
    doc["verification"] = VerificationJson(run);
  }
  if (run.baselines) doc["baselines"] = design::ToJson(*run.baselines);
  doc["codegen"] = CodegenJson(run);
  doc["verdict"] = {{"code_emitted", run.code_emitted}, {"forced", run.forced}};
  if (doc["verification"].is_object()) doc["verdict"]["meets_specs"] = doc["verification"]["meets_specs"];
  if (run.failure) {
    json f = {{"stage", run.failure->stage}, {"message", run.failure->message}};
    if (!run.failure->hint.empty()) f["hint"] = run.failure->hint;
    doc["failure"] = f;
    doc["verdict"]["failure"] = f;
  } else {
    doc["verdict"]["failure"] = nullptr;
  }
  return doc;
}

report::PlotData AssemblePlotData(const CompileRun& run) {
  report::PlotData plots;
  if (!run.design) return plots;
  const design::DesignResult& d = *run.design;
  const verify::Verification* v = nullptr;
  if (run.nonlinear && run.nonlinear->verification) v = &*run.nonlinear->verification;
  else if (d.verification) v = &*d.verification;
  if (v) {
    report::StepPlotData step;
    step.u_min = run.problem->spec.saturation.min;
    step.u_max = run.problem->spec.saturation.max;
    for (const verify::StepRun& r : v->runs)
      if (r.trajectory) step.steps.push_back(PlotTrajectory(*r.trajectory, r.step, 2000));
    if (!step.steps.empty()) plots.step = step;
  }
  if (run.tf_loci) {
    const TfLocusPlots& loci = *run.tf_loci;
    if (!loci.root_locus.s_branches.empty() || !loci.root_locus.classical_branches.empty())
      plots.root_locus = loci.root_locus;
    if (loci.tracking_error) plots.tracking_error_locus = *loci.tracking_error;
  }
  if (run.monte_carlo && (d.quasilinear || d.tf) && !run.monte_carlo->u_histogram_counts.empty()) {
    report::HistogramPlotData h;
    h.edges = run.monte_carlo->u_histogram_edges;
    h.counts = run.monte_carlo->u_histogram_counts;
    double mu = 0.0, sigma = 0.0;
    if (d.tf && !d.tf->solutions.empty()) {
      mu = d.tf->solutions.front().mu_u;
      sigma = d.tf->solutions.front().sigma_u;
    } else if (d.quasilinear) {
      mu = d.quasilinear->principal.mu_u;
      sigma = d.quasilinear->principal.sigma_u;
    }
    h.predicted_mu_u = std::isfinite(mu) ? mu : 0.0;
    h.predicted_sigma_u = std::isfinite(sigma) ? sigma : 0.0;
    h.u_min = run.problem->spec.saturation.min;
    h.u_max = run.problem->spec.saturation.max;
    plots.u_histogram = h;
  }
  return plots;
}

}  // namespace qlcc::cli
