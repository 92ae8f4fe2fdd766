#include "compiler/report/report_document.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "compiler/codegen/manifest.h"
#include "compiler/lti/pole_stability.h"
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/report/conventions.h"
#include "compiler/report/format_number.h"
#include "compiler/report/report_json.h"
#include "compiler/spec/uncertain_plants.h"
#include "compiler/verify/spec_miss.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

json Num(double x) { return JsonNumber(x); }

json Vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Num(v(i)));
  return a;
}

json Matrix(const Eigen::MatrixXd& m) {
  json a = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(Vector(m.row(i).transpose()));
  return a;
}

json ComplexList(const Eigen::VectorXcd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(JsonComplex(v(i)));
  return a;
}

json ComplexList(const std::vector<std::complex<double>>& v) {
  json a = json::array();
  for (const auto& z : v) a.push_back(JsonComplex(z));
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

const char* PlantKindName(PlantSpec::Kind k) {
  switch (k) {
    case PlantSpec::Kind::kTf: return "tf";
    case PlantSpec::Kind::kZpk: return "zpk";
    case PlantSpec::Kind::kSs: return "ss";
    case PlantSpec::Kind::kNonlinear: return "nonlinear";
  }
  return "tf";
}

// ---------------------------------------------------------------------------
// spec, plant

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
  if (spec.specs.disturbance.any() || spec.specs.disturbance.sigma_y) {
    json d = json::object();
    if (spec.specs.disturbance.peak_deviation) d["peak_deviation"] = *spec.specs.disturbance.peak_deviation;
    if (spec.specs.disturbance.recovery_time_s) d["recovery_time_s"] = *spec.specs.disturbance.recovery_time_s;
    if (spec.specs.disturbance.sigma_y) d["sigma_y"] = *spec.specs.disturbance.sigma_y;
    specs["disturbance"] = d;
  }
  if (spec.specs.noise.any()) {
    json n = json::object();
    if (spec.specs.noise.sigma_u) n["sigma_u"] = *spec.specs.noise.sigma_u;
    if (spec.specs.noise.sigma_u_pct) n["sigma_u_pct"] = *spec.specs.noise.sigma_u_pct;
    n["sigma_u_limit"] = *SigmaULimit(spec.specs.noise, spec.saturation);
    specs["noise"] = n;
  }
  const ControllerSpec& c = spec.controller;
  json controller = {{"architecture", ArchitectureKeyword(c.architecture)},
                     {"intent", IntentKeyword(c.intent)},
                     {"n_min", c.n_min ? json(*c.n_min) : json(nullptr)},
                     {"effort_margin", c.effort_margin}};
  if (c.architecture == Architecture::kAdrc) {
    controller["observer_bandwidth_ratio"] = c.observer_bandwidth_ratio;
    if (c.b0) controller["b0"] = *c.b0;
  }
  json e = {{"file", spec_file},
            {"name", spec.name},
            {"plant", {{"kind", PlantKindName(spec.plant.kind)}, {"transfer_function", lti::ToString(spec.plant.tf)}}},
            {"saturation", {{"min", spec.saturation.min}, {"max", spec.saturation.max}}},
            {"reference", reference},
            {"specs", specs},
            {"controller", controller}};
  if (spec.plant.gain_range) e["plant"]["gain_range"] = {spec.plant.gain_range->first, spec.plant.gain_range->second};
  if (spec.plant.operating_range)
    e["plant"]["operating_range"] = {{"name", spec.plant.operating_range->name},
                                     {"range", {spec.plant.operating_range->lo, spec.plant.operating_range->hi}}};
  if (spec.plant.operating_point)
    e["plant"]["operating_point"] = {{"u0", spec.plant.operating_point->u0}, {"y0", spec.plant.operating_point->y0}};
  if (spec.actuator_range) e["actuator_range"] = {{"min", spec.actuator_range->min}, {"max", spec.actuator_range->max}};
  if (spec.disturbance) {
    e["disturbance"] = {{"sigma", spec.disturbance->sigma},
                        {"mean", spec.disturbance->mean},
                        {"bandwidth", spec.disturbance->bandwidth}};
  }
  if (spec.noise)
    e["noise"] = {{"sigma", spec.noise->sigma},
                  {"bandwidth", spec.noise->bandwidth ? json(*spec.noise->bandwidth) : json(nullptr)}};
  if (!spec.load_steps.empty()) {
    json steps = json::array();
    for (const LoadStep& l : spec.load_steps)
      steps.push_back({{"size", l.size}, {"time_s", l.time_s ? json(*l.time_s) : json(nullptr)}});
    e["load_steps"] = steps;
  }
  if (spec.implementation) {
    const ImplementationSpec& im = *spec.implementation;
    json impl = {{"sample_time_s", im.sample_time_s},
                 {"computation_delay", im.computation_delay},
                 {"numeric", codegen::NumericName(im.numeric)},
                 {"prefix", im.prefix},
                 {"force", im.force}};
    if (im.y_range) impl["y_range"] = {im.y_range->first, im.y_range->second};
    if (im.r_range) impl["r_range"] = {im.r_range->first, im.r_range->second};
    e["implementation"] = impl;
  }
  return e;
}

json Polynomial(const lti::Polynomial& p) {
  json a = json::array();
  for (Eigen::Index i = 0; i < p.size(); ++i) a.push_back(Num(p(i)));
  return a;
}

// Where the emitted C's absolute signals sit: the design works in deviations
// from (u0, y0), the C adds them back.
json OperatingPointJson(const Problem& problem) {
  const SignalOffsets& o = problem.offsets;
  const char* source = problem.spec.plant.kind == PlantSpec::Kind::kNonlinear ? "the solved equilibrium"
                       : problem.spec.plant.operating_point                   ? "plant.operating_point"
                                                                              : "none: signals are deviations";
  return {{"u0", Num(o.u0)}, {"y0", Num(o.y0)}, {"u_min", Num(o.u_min)}, {"u_max", Num(o.u_max)}, {"source", source}};
}

// plant.units as given (null when not), time always in seconds.
json UnitsJson(const PlantSpec::Units& units) {
  const auto name = [](const std::string& unit) { return unit.empty() ? json(nullptr) : json(unit); };
  return {{"input", name(units.input)}, {"output", name(units.output)}, {"time", "s"}};
}

json PlantJson(const Problem& problem) {
  const Eigen::VectorXcd poles = problem.spec.plant.kind == PlantSpec::Kind::kSs ? lti::Poles(problem.plant_ss)
                                                                                  : lti::Poles(problem.plant_tf);
  const bool stable = lti::ClassifyPoles(std::vector<std::complex<double>>(poles.data(), poles.data() + poles.size()))
                          .asymptotically_stable();
  return {{"transfer_function", lti::ToString(problem.plant_tf)},
          {"numerator", Polynomial(problem.plant_tf.num)},
          {"denominator", Polynomial(problem.plant_tf.den)},
          {"poles", ComplexList(Sorted(poles))},
          {"zeros", ComplexList(Sorted(lti::Zeros(problem.plant_tf)))},
          {"dc_gain", Num(qlc::DcGainValue(problem.plant_dc))},
          {"stable", stable},
          {"order", problem.plant_ss.order()},
          {"operating_point", OperatingPointJson(problem)},
          {"units", UnitsJson(problem.spec.plant.units)}};
}

// ---------------------------------------------------------------------------
// existence

// C0 of the loop the design closes: the designed (or given) K G_C(0) of a tf
// or fixed design; a servo or ADRC design has integral action (C0 = inf).
lti::DcGain ControllerDcGain(const Problem& problem, const design::DesignResult& d, std::string* why) {
  lti::DcGain integral{true, 1.0, 1};
  if (d.tf() && problem.spec.controller.tf && std::isfinite(d.tf()->K) && d.tf()->K > 0.0) {
    lti::TransferFunction c = *problem.spec.controller.tf;
    c.num *= d.tf()->K;
    *why = d.tf()->gain_designed ? "K G_C(0) of the designed gain K and the controller structure"
                               : "G_C(0) of the given controller";
    return lti::ComputeDcGain(c);
  }
  *why = "the design has integral action (servo and ADRC: an integrator of the tracking error)";
  return integral;
}

json ExistenceJson(const Problem& problem, const design::DesignResult& d) {
  const Spec& spec = problem.spec;
  if (spec.reference.kind != Reference::Kind::kStep) return nullptr;
  const design::StepExistence& ex = d.existence;
  std::string c0_reason;
  const lti::DcGain c0 = ControllerDcGain(problem, d, &c0_reason);
  const qlc::TrackableDomain domain = qlc::ComputeTrackableDomain(problem.plant_dc, c0, spec.saturation);
  json e = {{"exists", ex.exists},
            {"theory_section", "3"},
            {"C0", Num(qlc::DcGainValue(c0))},
            {"C0_reason", c0_reason},
            {"steady_state_error", ex.steady_state_error},
            {"trackable_domain", {{"lo", Num(domain.min)}, {"hi", Num(domain.max)}}},
            {"largest_trackable_step",
             {{"positive", Num(ex.largest_positive_step)}, {"negative", Num(ex.largest_negative_step)}}},
            {"steady_state_inputs", ex.steady_state_inputs}};
  if (!ex.exists) e["reason"] = ex.reason;
  return e;
}

// ---------------------------------------------------------------------------
// quasilinear

json ReferenceClass(const RandomSignal& r) { return {{"sigma_r", r.sigma}, {"mean", r.mean}}; }

json MonteCarloJson(const qlc::MonteCarloResult& mc, const char* loop) {
  auto est = [](const qlc::MonteCarloEstimate& e) {
    return json{{"mean", Num(e.mean)}, {"half_width_95", Num(e.half_width_95)}};
  };
  return {{"sigma_u", est(mc.sigma_u)},
          {"mu_u", est(mc.mu_u)},
          {"sigma_e", est(mc.sigma_e)},
          {"mu_e", est(mc.mu_e)},
          {"N_effective", Num(mc.N_effective)},
          {"saturated_fraction", Num(mc.saturated_fraction)},
          {"samples", mc.samples},
          {"seed", mc.seed},
          {"step_s", mc.step},
          {"loop", loop}};
}

void AddMonteCarlo(const CompileResults& run, const char* loop, json& q) {
  if (run.monte_carlo) {
    q["monte_carlo"] = MonteCarloJson(*run.monte_carlo, loop);
  } else if (!run.monte_carlo_note.empty()) {
    q["monte_carlo_note"] = run.monte_carlo_note;
  }
}

// The note of a tf locus without a truncation point.
std::string TruncationNote(const design::TfLoci& loci) {
  const std::string sup = FormatNumber(loci.truncation_supremum);
  const std::string level = FormatNumber(loci.truncation_level);
  if (loci.truncation_supremum >= loci.truncation_level)
    return fmt::format("I0(K) = {} >= {} for every K (C0 = inf): truncation at every gain", sup, level);
  return fmt::format("I0(K) = sigma_r / (|1/(K C0) + P0| alpha) {} {} < {}: no amplitude truncation at any K",
                     loci.controller_integrates ? "is, for every K (C0 = inf),"
                                                : "stays below its supremum sigma_r / (|P0| alpha) =",
                     sup, level);
}

json TfRootLocusJson(const CompileResults& run) {
  const design::TfGainDesign& tf = *run.design->tf();
  json rl = {{"termination_gain", Num(tf.termination_gain)}};
  if (!run.tf_loci) return rl;
  const design::TfLoci& loci = *run.tf_loci;
  rl["termination_points"] = ComplexList(loci.root_locus.termination_points);
  if (loci.truncation_gain) rl["truncation_gain"] = Num(*loci.truncation_gain);
  else rl["truncation_note"] = TruncationNote(loci);
  rl["truncation_points"] = ComplexList(loci.root_locus.truncation_points);
  json in_region = json::array();
  for (const auto& [lo, hi] : loci.region_effective_gains) in_region.push_back({Num(lo), Num(hi)});
  rl["region_effective_gains"] = in_region;
  rl["max_effective_gain"] = Num(loci.max_effective_gain);
  if (loci.root_locus.admissible_region)
    rl["admissible_region"] = {{"max_real_part", Num(loci.root_locus.admissible_region->max_real_part)},
                               {"min_damping", Num(loci.root_locus.admissible_region->min_damping)}};
  if (loci.tracking_error) {
    const design::TrackingErrorLocus& te = *loci.tracking_error;
    json t = {{"reference_mean", Num(te.reference_mean.value_or(0.0))},
              {"reference_sigma", Num(te.reference_sigma.value_or(0.0))},
              {"points", te.gain.size()}};
    if (te.permissible_error) t["permissible_error"] = Num(*te.permissible_error);
    rl["tracking_error_locus"] = t;
  } else if (!loci.tracking_error_note.empty()) {
    rl["tracking_error_locus_note"] = loci.tracking_error_note;
  }
  return rl;
}

// tf and fixed: the continuous quasilinear analysis of u = K G_C (r - y) at
// the chosen gain, every solution in ascending N; the design uses the
// largest-N one.
json TfQuasilinearJson(const CompileResults& run) {
  const design::DesignResult& d = *run.design;
  const design::TfGainDesign& tf = *d.tf();
  json sols = json::array();
  for (const qlc::QuasilinearSolution& s : tf.solutions) {
    sols.push_back({{"N", Num(s.N)}, {"mu_u", Num(s.mu_u)}, {"sigma_u", Num(s.sigma_u)}, {"m", Num(s.m)},
                    {"asymmetry", Num(s.asymmetry)}, {"sigma_e", Num(s.sigma_e)}, {"mu_e", Num(s.mu_e)},
                    {"residual", Num(s.residual)}});
  }
  json j = {{"theory_section", "2, 5"},
            {"loop", "u = K G_C (r - y) at the chosen K, continuous (qlc/quasilinear_gain.h)"},
            {"reference_class", ReferenceClass(d.reference_class)},
            {"solutions", sols},
            {"truncation_indicator", Num(tf.truncation_indicator)},
            {"root_locus", TfRootLocusJson(run)}};
  if (!tf.solutions.empty()) {
    j["selected"] = tf.solutions.size() - 1;
    j["srs"] = Num(tf.solutions.back().srs);
  }
  AddMonteCarlo(run, "u = K G_C (r - y), continuous loop sampled exactly (qlc/monte_carlo.h)", j);
  return j;
}

// The index of the solution the servo or ADRC design continued from its
// linear loop (the principal one).
std::optional<std::size_t> SelectedSolution(const design::SampledQuasilinearResult& q) {
  for (std::size_t i = 0; i < q.solutions.size(); ++i)
    if (q.solutions[i].N == q.principal.N) return i;
  return std::nullopt;
}

json QuasilinearJson(const CompileResults& run) {
  const design::DesignResult& d = *run.design;
  if (d.tf()) return TfQuasilinearJson(run);
  if (!d.quasilinear) return nullptr;
  const design::SampledQuasilinearResult& q = *d.quasilinear;
  json sols = json::array();
  for (const auto& s : q.solutions) {
    // A mean below rounding of sigma_u is zero (the symmetric reference class
    // has mu_r = 0), so its relative difference to the Monte Carlo reads nan
    // instead of a meaningless 1e10.
    const double mu_u = std::abs(s.mu_u) <= 1e-9 * std::abs(s.sigma_u) ? 0.0 : s.mu_u;
    sols.push_back({{"N", Num(s.N)}, {"mu_u", Num(mu_u)}, {"sigma_u", Num(s.sigma_u)}, {"sigma_e", Num(s.sigma_e)}});
  }
  json j = {{"theory_section", "2, 6"},
            {"loop", "the design's sampled two-degree-of-freedom loop with v = N u + m "
                     "(design/sampled_quasilinear_gain.h), reference class r = sigma_r F_Omega_a w"},
            {"reference_class", ReferenceClass(d.reference_class)},
            {"solutions", sols},
            {"sigma_u_linear", Num(q.sigma_u_linear)},
            {"sigma_u_bound", Num(q.sigma_u_bound)}};
  if (const std::optional<std::size_t> selected = SelectedSolution(q)) {
    j["selected"] = *selected;
    if (d.reference_class.sigma > 0.0) j["srs"] = Num(q.principal.sigma_e / d.reference_class.sigma);
  }
  AddMonteCarlo(run,
                "the discrete controller and the ZOH plant, r sampled exactly (verify/sampled_monte_carlo.h)",
                j);
  return j;
}

// ---------------------------------------------------------------------------
// design

struct StepFigures {
  double overshoot_pct = 0, settling_time_s = 0, rise_time_s = 0, steady_state_error = 0, max_abs_u = 0,
         saturated_fraction = 0;
};

// The worst response over every run; the worst effort over the declared
// steps (the transition between the extremes is a larger step, and may
// saturate: its own row says how much).
StepFigures WorstFigures(const verify::Verification& v) {
  StepFigures f;
  for (const verify::StepRun& r : v.runs) {
    f.overshoot_pct = std::max(f.overshoot_pct, r.response.overshoot_pct);
    f.settling_time_s = std::max(f.settling_time_s, r.response.settling_time_s);
    f.rise_time_s = std::max(f.rise_time_s, r.response.rise_time_s);
    f.steady_state_error = std::max(f.steady_state_error, r.response.steady_state_error);
    if (r.kind != verify::StepRun::Kind::kStep) continue;
    f.max_abs_u = std::max(f.max_abs_u, r.effort.max_abs_u);
    f.saturated_fraction = std::max(f.saturated_fraction, r.effort.saturated_fraction);
  }
  // The load step runs' effort is bounded as the steps' is.
  for (const verify::LoadStepRun& r : v.load_steps) {
    f.max_abs_u = std::max(f.max_abs_u, r.effort.max_abs_u);
    f.saturated_fraction = std::max(f.saturated_fraction, r.effort.saturated_fraction);
  }
  return f;
}

void PutFigures(const StepFigures& f, json& j) {
  j["overshoot_pct"] = Num(f.overshoot_pct);
  j["settling_time_s"] = Num(f.settling_time_s);
  j["rise_time_s"] = Num(f.rise_time_s);
  j["steady_state_error"] = Num(f.steady_state_error);
  j["max_abs_u"] = Num(f.max_abs_u);
  j["saturated_fraction"] = Num(f.saturated_fraction);
}

json IntervalList(const std::vector<design::KInterval>& v) {
  json a = json::array();
  for (const design::KInterval& i : v) a.push_back({Num(i.lower), Num(i.upper)});
  return a;
}

json SosJson(const design::SosCascade& sos) {
  json sections = json::array();
  for (const design::SecondOrderSection& s : sos.sections)
    sections.push_back({Num(s.b0), Num(s.b1), Num(s.b2), Num(s.a1), Num(s.a2)});
  return {{"gain", Num(sos.gain)}, {"sections", sections}, {"layout", "b0 b1 b2 a1 a2"}};
}

json ViolatedNames(const std::vector<design::Constraint>& violated) {
  json a = json::array();
  for (design::Constraint c : violated) a.push_back(design::ConstraintKeyword(c));
  return a;
}

// The tf design's own figures; K is in design.gains, the quasilinear
// solutions and the S-root locus figures under quasilinear.
json TfDesignJson(const design::TfGainDesign& d) {
  json j;
  j["notes"] = d.notes;
  j["gain_designed"] = d.gain_designed;
  j["choice"] = d.choice;
  j["prefilter"] = {{"zeta", Num(d.prefilter.zeta)},
                    {"wn", Num(d.prefilter.wn)},
                    {"num", Vector(d.prefilter.tf.num)},
                    {"den", Vector(d.prefilter.tf.den)},
                    {"omega_a", Num(d.prefilter.omega_a)},
                    {"overshoot_pct", Num(d.prefilter.overshoot_pct)},
                    {"settling_time_s", Num(d.prefilter.settling_time_s)},
                    {"rise_time_s", Num(d.prefilter.rise_time_s)},
                    {"binding", d.prefilter.binding}};
  j["k_range"] = {Num(d.k_min), Num(d.k_max)};
  json constraints = json::array();
  for (const design::TfGainConstraint& c : d.constraints)
    constraints.push_back({{"name", c.name()}, {"meaning", c.meaning}, {"intervals", IntervalList(c.intervals)}});
  j["constraints"] = constraints;
  j["admissible"] = IntervalList(d.admissible);
  j["meets_specs"] = IntervalList(d.meets_specs);
  j["at_K"] = {{"effective_gain", Num(d.effective_gain)},
               {"s_poles", ComplexList(d.s_poles)},
               {"static_error", Num(d.static_error)},
               {"crossover_frequency", Num(d.crossover_frequency)}};
  if (d.realization) {
    const design::TfRealization& r = *d.realization;
    j["realization"] = {{"controller_method", r.controller_method},
                        {"prewarp_frequency", Num(r.prewarp_frequency)},
                        {"prefilter_method", r.prefilter_method},
                        {"anti_windup", r.anti_windup},
                        {"anti_windup_gain", Vector(r.anti_windup_gain)},
                        {"anti_windup_poles_z", ComplexList(r.anti_windup_poles_z)},
                        {"controller_poles_z", ComplexList(r.controller_poles_z)}};
    const design::TfControllerSections sos = design::SecondOrderSectionsOf(r);
    j["sos"] = {{"controller", SosJson(sos.controller)}, {"prefilter", SosJson(sos.prefilter)}};
  }
  json locus = json::array();
  for (const design::SLocusPoint& p : d.locus) {
    json n = json::array();
    for (double x : p.N) n.push_back(Num(x));
    locus.push_back({{"K", Num(p.K)},
                     {"spec_miss", Num(p.spec_miss)},
                     {"N", n},
                     {"effective_gain", Num(p.effective_gain)},
                     {"s_poles", ComplexList(p.s_poles)},
                     {"in_region", p.in_region},
                     {"truncation_indicator", Num(p.truncation_indicator)},
                     {"static_error", Num(p.static_error)}});
  }
  j["locus"] = locus;
  if (d.closest) {
    const design::TfClosestGain& c = *d.closest;
    j["closest"] = {{"rule", c.rule},
                    {"violated", ViolatedNames(c.violated)},
                    {"simulation_meets_specs", c.simulation_meets_specs},
                    {"worst_miss", Num(c.miss.worst)},
                    {"worst_metric", verify::WorstMissName(c.miss)},
                    {"worst_step", Num(c.miss.step)},
                    {"total_miss", Num(c.miss.total)},
                    {"failed_checks", c.miss.failed_checks}};
  } else {
    j["closest"] = nullptr;
  }
  return j;
}

json Gains(const design::DesignResult& d) {
  json g = json::object();
  if (d.servo()) {
    for (Eigen::Index i = 0; i < d.servo()->K.size(); ++i) g[fmt::format("K{}", i + 1)] = Num(d.servo()->K(i));
    g["k_i"] = Num(d.servo()->k_i);
    if (d.servo()->controller.state_names.size() > static_cast<std::size_t>(d.servo()->K.size()) + 1)
      g["k_w"] = Num(d.servo()->k_w);
    g["k_aw"] = Num(d.servo()->k_aw);
    for (Eigen::Index i = 0; i < d.servo()->L.size(); ++i) g[fmt::format("L{}", i + 1)] = Num(d.servo()->L(i));
  } else if (d.adrc()) {
    g["b0"] = Num(d.adrc()->b0);
    g["wc"] = Num(d.adrc()->wc);
    g["wo"] = Num(d.adrc()->wo);
    for (Eigen::Index i = 0; i < d.adrc()->k.size(); ++i) g[fmt::format("k{}", i + 1)] = Num(d.adrc()->k(i));
    for (Eigen::Index i = 0; i < d.adrc()->L.size(); ++i) g[fmt::format("L{}", i + 1)] = Num(d.adrc()->L(i));
  } else if (d.pid()) {
    const design::PidGains& p = d.pid()->gains;
    g["kp"] = Num(p.sign * p.kp);
    g["ti"] = Num(p.ti);
    g["td"] = Num(p.td);
    g["b"] = Num(p.b);
    g["n"] = Num(p.n);
    g["tt"] = Num(p.tt);
  } else if (d.tf() && d.tf()->gain_designed && std::isfinite(d.tf()->K) && d.tf()->K > 0.0) {
    // The closest gain of a failed design under its own name.
    g[d.tf()->closest ? "K_closest" : "K"] = Num(d.tf()->K);
  }
  return g;
}

json ControllerJson(const DiscreteController& c) {
  return {{"order", c.order()},         {"sample_time", c.sample_time},
          {"Ac", Matrix(c.Ac)},         {"Br", Vector(c.Br)},
          {"By", Vector(c.By)},         {"Bv", Vector(c.Bv)},
          {"Cc", Vector(c.Cc.transpose())}, {"Dr", Num(c.Dr)},
          {"Dy", Num(c.Dy)},            {"init_per_y", Vector(c.init_per_y)},
          {"state_names", c.state_names}};
}

json DesignJson(const CompileResults& run) {
  const design::DesignResult& d = *run.design;
  if (!d.controller && !d.servo() && !d.adrc()) return nullptr;
  json j = {{"architecture", ArchitectureKeyword(d.architecture)},
            {"intent", IntentKeyword(d.intent)},
            {"feasible", d.feasible},
            {"reason", d.reason}};
  if (d.adjoint_bandwidth && !d.tf()) {
    j["pole_selection"] = {{"zeta", d.pair.zeta},
                           {"wn", d.pair.wn},
                           {"wn_from", d.pair.wn_from},
                           {"far_pole_ratio", d.far_pole_ratio},
                           {"observer_ratio", d.observer_ratio}};
  }
  j["search"] = {{"speed", Num(d.speed)},
                 {"speed_meaning", d.speed_meaning},
                 {"limiting_constraint", d.limiting_constraint},
                 {"evaluations", d.evaluations}};
  if (!d.alternatives.empty()) {
    json alternatives = json::array();
    for (const design::DesignResult::Alternative& a : d.alternatives) {
      alternatives.push_back({{"architecture", ArchitectureKeyword(a.architecture)},
                              {"intent", IntentKeyword(a.intent)},
                              {"meets_specs", a.meets_specs},
                              {"settling_time_s", Num(a.settling_time_s)},
                              {"limit_usage", Num(a.limit_usage)},
                              {"reason", a.reason}});
    }
    j["alternatives"] = alternatives;
  }
  j["gains"] = Gains(d);
  if (d.servo()) {
    const design::ServoDesign& s = *d.servo();
    j["closed_loop_poles"] = {{"continuous", ComplexList(s.poles_s)}, {"discrete", ComplexList(s.achieved_poles_z)}};
    j["servo"] = {{"observer_form", "current"},
                  {"requested_poles_z", ComplexList(s.poles_z)},
                  {"observer_poles_s", ComplexList(s.observer_poles_s)},
                  {"observer_poles_z", ComplexList(s.observer_poles_z)},
                  {"achieved_observer_poles_z", ComplexList(s.achieved_observer_poles_z)},
                  {"gain_boost", d.gain_boost},
                  // The realization K and L act on: without it the gains
                  // cannot be recomputed from the report.
                  {"plant_zoh",
                   {{"A", Matrix(s.plant_zoh.A)},
                    {"B", Matrix(s.plant_zoh.B)},
                    {"C", Matrix(s.plant_zoh.C)},
                    {"D", Matrix(s.plant_zoh.D)}}}};
  }
  if (d.adrc()) {
    const design::AdrcDesign& a = *d.adrc();
    j["closed_loop_poles"] = {{"continuous", ComplexList(a.closed_loop_poles_s)},
                              {"discrete", ComplexList(a.closed_loop_poles_z)}};
    j["adrc"] = {{"observer_bandwidth_ratio", a.observer_bandwidth_ratio},
                 {"observer_bandwidth_rad_s", Num(a.wo)},
                 {"l_continuous", Vector(a.l_continuous)},
                 {"achieved_observer_poles_z", ComplexList(a.achieved_observer_poles_z)},
                 {"observer_form", "current"}};
  }
  if (d.tf()) j["tf"] = TfDesignJson(*d.tf());
  if (d.controller) j["controller"] = ControllerJson(*d.controller);
  if (run.predicted) {
    json p;
    PutFigures(WorstFigures(*run.predicted), p);
    p["duration_s"] = Num(run.predicted->duration_s);
    p["source"] =
        "linear: the same sampled loop without the saturation (N = 1), the linear model the "
        "quasilinear-inactive design relies on";
    j["predicted"] = p;
  }
  if (run.quasilinear_predicted) {
    json p;
    PutFigures(WorstFigures(*run.quasilinear_predicted), p);
    p["duration_s"] = Num(run.quasilinear_predicted->duration_s);
    p["N"] = Num(run.quasilinear_gain);
    p["source"] =
        "quasilinear: the same sampled loop with the saturation replaced by its equivalent gain, "
        "v = N u for the plant and for the controller's own input, N of the design's quasilinear "
        "solution for its reference class (qlc-theory.md sections 2, 4 and 6)";
    j["predicted_quasilinear"] = p;
  }
  json warnings = json::array();
  for (const Diagnostic& w : d.diagnostics.items())
    if (w.severity != Severity::kError) warnings.push_back({{"pointer", w.pointer}, {"message", w.message}});
  j["warnings"] = warnings;
  return j;
}

// ---------------------------------------------------------------------------
// verification

json HoldJson(const verify::HoldFigures& h) {
  return {{"start_s", h.start_s},
          {"end_s", h.end_s},
          {"peak_to_peak_u", Num(h.peak_to_peak_u)},
          {"peak_to_peak_y", Num(h.peak_to_peak_y)},
          {"period_s", h.period_s > 0.0 ? Num(h.period_s) : json(nullptr)},
          {"limit_cycle", h.limit_cycle},
          {"y_tolerance", Num(h.y_tolerance)},
          {"u_tolerance", Num(h.u_tolerance)},
          {"met", h.met}};
}

// The checked value of each is the run's own figure of that name.
json ChecksJson(const std::vector<verify::SpecCheck>& checks) {
  json out = json::array();
  for (const verify::SpecCheck& c : checks)
    out.push_back(
        {{"metric", verify::MetricKey(c.metric)}, {"limit", Num(c.limit)}, {"met", c.pass}, {"margin", Num(c.margin)}});
  return out;
}

json LoadStepJson(const verify::LoadStepRun& r) {
  return {{"level", r.load.level},
          {"size", r.load.size},
          {"start_s", r.load.start_s.value_or(0.0)},
          {"band", Num(r.band)},
          {"peak_deviation", Num(r.peak_deviation)},
          {"peak_time_s", Num(r.peak_time_s)},
          {"recovery_time_s", Num(r.recovery_time_s)},
          {"max_abs_u", Num(r.effort.max_abs_u)},
          {"min_u", Num(r.effort.min_u)},
          {"max_u", Num(r.effort.max_u)},
          {"saturated_fraction", Num(r.effort.saturated_fraction)},
          {"limit_usage", Num(r.effort.limit_usage)},
          {"checks", ChecksJson(r.checks)},
          {"meets_specs", r.meets_specs}};
}

json EstimateJson(const qlc::MonteCarloEstimate& e) {
  return {{"value", Num(e.mean)}, {"half_width_95", Num(e.half_width_95)}};
}

json RandomRunJson(const verify::RandomRun& r) {
  return {{"level", r.level},
          {"settle_s", r.settle_s},
          {"samples", r.samples},
          {"sigma_u", EstimateJson(r.sigma_u)},
          {"mu_u", EstimateJson(r.mu_u)},
          {"sigma_y", EstimateJson(r.sigma_y)},
          {"saturated_fraction", Num(r.saturated_fraction)},
          {"N", Num(r.N_effective)},
          {"checks", ChecksJson(r.checks)},
          {"meets_specs", r.meets_specs}};
}

json RandomSolutionJson(const design::RandomInputSolution& s) {
  return {{"N", Num(s.N)},
          {"mu_u", Num(s.mu_u)},
          {"sigma_u", Num(s.sigma_u)},
          {"sigma_y", Num(s.sigma_y)},
          {"saturated_fraction", Num(s.saturated_fraction)}};
}

// Each point of plant.uncertainty.operating_point with the worst figures of
// the step runs from rest there (the verification's runs whose `from` is
// the point's level).
json OperatingRangeJson(const PlantSpec& plant, const verify::Verification& v) {
  json points = json::array();
  std::size_t worst = 0;
  double worst_ratio = -1.0;
  for (const PlantSpec::OperatingLevel& l : plant.operating_levels) {
    double overshoot = 0.0, settling = 0.0, rise = 0.0, usage = 0.0;
    bool met = true, any = false;
    // The check closest to its limit (value / limit) over the point's runs.
    verify::TightestCheck tightest;
    for (const verify::StepRun& r : v.runs) {
      if (r.kind != verify::StepRun::Kind::kStep || r.from != l.level) continue;
      any = true;
      verify::Verification one;
      one.runs.push_back(r);
      const verify::TightestCheck t = verify::FindTightestCheck(one);
      if (t.metric && (!tightest.metric || t.ratio > tightest.ratio)) tightest = t;
      overshoot = std::max(overshoot, r.response.overshoot_pct);
      settling = std::max(settling, r.response.settling_time_s);
      rise = std::max(rise, r.response.rise_time_s);
      usage = std::max(usage, r.effort.limit_usage);
      met = met && r.meets_specs;
    }
    points.push_back({{"value", l.value},
                      {"kind", l.kind},
                      {"level", l.level},
                      {"rest_input", l.u},
                      {"overshoot_pct", any ? Num(overshoot) : json(nullptr)},
                      {"settling_time_s", any ? Num(settling) : json(nullptr)},
                      {"rise_time_s", any ? Num(rise) : json(nullptr)},
                      {"limit_usage", any ? Num(usage) : json(nullptr)},
                      {"tightest_check", tightest.metric ? json{{"metric", verify::MetricKey(*tightest.metric)},
                                                                {"ratio", Num(tightest.ratio)}}
                                                         : json(nullptr)},
                      {"meets_specs", any && met}});
    const double ratio = !(any && met) ? std::numeric_limits<double>::infinity() : tightest.ratio;
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = points.size() - 1;
    }
  }
  return {{"name", plant.operating_range->name},
          {"range", {plant.operating_range->lo, plant.operating_range->hi}},
          {"samples_seed", kGainSampleSeed},
          {"points", points},
          {"worst_point", {{"value", points[worst]["value"]}, {"tightest_check", points[worst]["tightest_check"]}}}};
}

// The random inputs, the seeds of their runs and the quasilinear prediction
// at each level of the random runs.
json RandomInputsJson(const Spec& spec, const std::vector<design::RandomInputPrediction>& predictions) {
  json j;
  j["noise"] = spec.noise ? json{{"sigma", spec.noise->sigma},
                                 {"bandwidth", spec.noise->bandwidth ? json(*spec.noise->bandwidth) : json(nullptr)},
                                 {"seed", verify::MeasurementNoise{}.seed}}
                          : json(nullptr);
  j["load"] = spec.disturbance ? json{{"sigma", spec.disturbance->sigma},
                                      {"mean", spec.disturbance->mean},
                                      {"bandwidth", spec.disturbance->bandwidth},
                                      {"seed", verify::LoadDisturbance{}.seed}}
                               : json(nullptr);
  json levels = json::array();
  for (const design::RandomInputPrediction& p : predictions) {
    json solutions = json::array();
    for (const design::RandomInputSolution& s : p.solutions) solutions.push_back(RandomSolutionJson(s));
    levels.push_back({{"level", p.level},
                      {"linear", RandomSolutionJson(p.linear)},
                      {"principal", RandomSolutionJson(p.principal)},
                      {"solutions", solutions}});
  }
  j["predicted"] = levels;
  j["prediction_model"] =
      "the design's float64 loop on the nominal linear model, the saturation replaced by its quasilinear gain, "
      "the mean balance of integral action (design/random_input_gain.h)";
  return j;
}

json RunJson(const verify::StepRun& r) {
  const json checks = ChecksJson(r.checks);
  return {{"kind", r.kind == verify::StepRun::Kind::kTransition ? "transition" : "step"},
          {"from", r.from},
          {"to", r.from + r.step},
          {"step_time_s", r.step_time_s},
          {"step", r.step},
          {"hold", HoldJson(r.hold)},
          {"overshoot_pct", Num(r.response.overshoot_pct)},
          {"settling_time_s", Num(r.response.settling_time_s)},
          {"settled", r.response.settled},
          {"rise_time_s", Num(r.response.rise_time_s)},
          {"steady_state_error", Num(r.response.steady_state_error)},
          {"final_value", Num(r.response.final_value)},
          {"peak_time_s", Num(r.response.peak_time_s)},
          {"max_abs_u", Num(r.effort.max_abs_u)},
          {"min_u", Num(r.effort.min_u)},
          {"max_u", Num(r.effort.max_u)},
          {"saturated_fraction", Num(r.effort.saturated_fraction)},
          {"limit_usage", Num(r.effort.limit_usage)},
          {"checks", checks},
          {"meets_specs", r.meets_specs}};
}

json SampledLoopJson(const verify::SampledLoopAnalysis& s, double sample_time) {
  json gain_crossovers = json::array(), phase_crossovers = json::array();
  for (const verify::GainCrossover& c : s.gain_crossovers)
    gain_crossovers.push_back({{"w_rad_s", Num(c.w_rad_s)},
                               {"phase_margin_deg", Num(c.phase_margin_deg)},
                               {"delay_margin_s", Num(c.delay_margin_s)}});
  for (const verify::PhaseCrossover& c : s.phase_crossovers)
    phase_crossovers.push_back({{"w_rad_s", Num(c.w_rad_s)}, {"gain_margin_db", Num(c.gain_margin_db)}});
  return {{"stable", s.stable},
          {"max_pole_modulus", Num(s.max_pole_modulus)},
          {"closed_loop_poles_z", ComplexList(s.closed_loop_poles)},
          {"phase_margin_deg", Num(s.phase_margin_deg)},
          {"gain_crossover_rad_s", Num(s.gain_crossover_rad_s)},
          {"gain_margin_db", Num(s.gain_margin_db)},
          {"phase_crossover_rad_s", Num(s.phase_crossover_rad_s)},
          {"lower_gain_margin_db", Num(s.lower_gain_margin_db)},
          {"lower_phase_crossover_rad_s", Num(s.lower_phase_crossover_rad_s)},
          {"delay_margin_s", Num(s.delay_margin_s)},
          {"delay_margin_samples", Num(s.delay_margin_s / sample_time)},
          {"modulus_margin", Num(s.modulus_margin)},
          {"modulus_margin_rad_s", Num(s.modulus_margin_rad_s)},
          {"disk_margin",
           {{"alpha", Num(s.disk_margin)},
            {"w_rad_s", Num(s.disk_margin_rad_s)},
            {"gain_margin_lower_db", Num(s.disk_gain_margin_lower_db)},
            {"gain_margin_upper_db", Num(s.disk_gain_margin_upper_db)},
            {"phase_margin_deg", Num(s.disk_phase_margin_deg)}}},
          {"gain_crossovers", gain_crossovers},
          {"phase_crossovers", phase_crossovers},
          {"nyquist_rad_s", Num(s.nyquist_rad_s)},
          {"loop_break", "plant input (L = -K P, ZOH plant, controller sees its own v = u)"}};
}

// One verification: the worst figures, the runs, the simulation settings.
// The sampled loop (margins, poles) belongs to the linear model and is
// written once, at the top of the verification section.
json VerificationRunsJson(const verify::Verification& v, const char* plant_integration) {
  json j;
  PutFigures(WorstFigures(v), j);
  j["meets_specs"] = v.meets_specs;
  j["arithmetic"] = v.arithmetic;
  j["command_resolution"] = Num(v.command_resolution);
  if (v.bumpless) {
    const verify::BumplessStart& b = *v.bumpless;
    j["bumpless_start"] = {{"level", b.level},         {"peak_deviation", Num(b.peak_deviation)},
                           {"limit", Num(b.limit)},    {"first_u", Num(b.first_u)},
                           {"hold", HoldJson(b.hold)}, {"met", b.met}};
  } else if (!v.bumpless_note.empty()) {
    j["bumpless_start"] = {{"not_run", v.bumpless_note}};
  }
  json runs = json::array();
  for (const verify::StepRun& r : v.runs) runs.push_back(RunJson(r));
  j["runs"] = runs;
  if (!v.load_steps.empty()) {
    json loads = json::array();
    for (const verify::LoadStepRun& r : v.load_steps) loads.push_back(LoadStepJson(r));
    j["load_steps"] = loads;
  }
  if (!v.random_runs.empty()) {
    json randoms = json::array();
    for (const verify::RandomRun& r : v.random_runs) randoms.push_back(RandomRunJson(r));
    j["random_runs"] = randoms;
  }
  j["simulation"] = {{"duration_s", v.duration_s}, {"sub_steps", v.sub_steps}, {"plant_integration", plant_integration}};
  j["failures"] = v.failures;
  if (v.disturbance) {
    const verify::DisturbanceRun& d = *v.disturbance;
    json dj = {{"kind", d.disturbance.kind == verify::LoadDisturbance::Kind::kStep ? "step" : "random"},
               {"peak_deviation", Num(d.peak_deviation)},
               {"peak_time_s", Num(d.peak_time_s)},
               {"rms_deviation", Num(d.rms_deviation)},
               {"final_deviation", Num(d.final_deviation)},
               {"max_abs_u", Num(d.effort.max_abs_u)},
               {"min_u", Num(d.effort.min_u)},
               {"max_u", Num(d.effort.max_u)},
               {"saturated_fraction", Num(d.effort.saturated_fraction)},
               {"limit_usage", Num(d.effort.limit_usage)}};
    if (d.disturbance.kind == verify::LoadDisturbance::Kind::kStep) {
      dj["step"] = d.disturbance.step;
    } else {
      dj["sigma"] = d.disturbance.random.sigma;
      dj["mean"] = d.disturbance.random.mean;
      dj["bandwidth"] = d.disturbance.random.bandwidth;
      dj["seed"] = d.disturbance.seed;
    }
    j["disturbance"] = dj;
  }
  return j;
}

// One plant of plant.uncertainty: the worst figures of its runs, its peak
// limit usage, the load steps' worst figures, the tightest check.
json PlantFiguresJson(double gain, const std::string& kind, const verify::Verification& v) {
  json j = {{"gain", gain}, {"kind", kind}, {"meets_specs", v.meets_specs}};
  PutFigures(WorstFigures(v), j);
  j["limit_usage"] = Num(verify::PeakLimitUsage(v));
  if (!v.load_steps.empty()) {
    double peak = 0.0, recovery = 0.0;
    for (const verify::LoadStepRun& r : v.load_steps) {
      peak = std::max(peak, r.peak_deviation);
      recovery = std::max(recovery, r.recovery_time_s);
    }
    j["load_peak_deviation"] = Num(peak);
    j["load_recovery_time_s"] = Num(recovery);
  }
  if (!v.random_runs.empty()) {
    double sigma_u = 0.0, sigma_y = 0.0;
    for (const verify::RandomRun& r : v.random_runs) {
      sigma_u = std::max(sigma_u, r.sigma_u.mean);
      sigma_y = std::max(sigma_y, r.sigma_y.mean);
    }
    j["random_sigma_u"] = Num(sigma_u);
    j["random_sigma_y"] = Num(sigma_y);
  }
  const verify::TightestCheck t = verify::FindTightestCheck(v);
  j["tightest_check"] =
      t.metric ? json{{"metric", verify::MetricKey(*t.metric)}, {"ratio", Num(t.ratio)}} : json(nullptr);
  return j;
}

// The nominal plant (the verdict's verification) and every other plant of
// the gain range, and the worst of them: the one whose tightest check comes
// closest to its limit or furthest beyond it.
json UncertainPlantsJson(const verify::Verification& nominal, const std::vector<verify::PlantVerification>& plants,
                         bool shipped) {
  json rows = json::array();
  rows.push_back(PlantFiguresJson(1.0, "nominal", nominal));
  for (const verify::PlantVerification& p : plants) rows.push_back(PlantFiguresJson(p.gain, p.kind, p.verification));
  std::size_t worst = 0;
  double worst_ratio = -1.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const verify::TightestCheck t = verify::FindTightestCheck(i == 0 ? nominal : plants[i - 1].verification);
    const bool failed = !(i == 0 ? nominal : plants[i - 1].verification).meets_specs;
    const double ratio = failed && t.ratio <= 1.0 ? std::numeric_limits<double>::infinity() : t.ratio;
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = i;
    }
  }
  return {{"loop", shipped ? "the emitted arithmetic (the shipped loop's runs)" : "the float64 design loop"},
          {"gain_samples_seed", kGainSampleSeed},
          {"plants", rows},
          {"worst_plant",
           {{"gain", rows[worst]["gain"]},
            {"kind", rows[worst]["kind"]},
            {"tightest_check", rows[worst]["tightest_check"]}}}};
}

constexpr const char* kExactZoh = "exact zero-order hold between samples";
constexpr const char* kNonlinearIntegration =
    "the nonlinear equations of plant.nonlinear, adaptive Dormand-Prince 5(4), input held over each sub-step";

json StepLimitJson(const verify::LargestStepResult& r) {
  return {{"largest_passing", Num(r.largest_passing)},
          {"smallest_failing", Num(r.smallest_failing)},
          {"whole_range_passes", r.largest_passes},
          {"no_step_passes", r.smallest_fails},
          {"converged", r.converged},
          {"evaluations", r.evaluations}};
}

json VerificationJson(const CompileResults& run) {
  const design::DesignResult& d = *run.design;
  if (!d.verification) return nullptr;
  const verify::Verification& linear = *d.verification;
  const verify::Verification* main = run.verdict_verification();
  const bool nonlinear_plant = run.problem->spec.plant.kind == PlantSpec::Kind::kNonlinear;
  json v;
  if (run.shipped) {
    v = VerificationRunsJson(*run.shipped, nonlinear_plant ? kNonlinearIntegration : kExactZoh);
    v["plant_model"] = nonlinear_plant ? "nonlinear" : "linear";
    v["shipped_meets_specs"] = run.shipped->meets_specs;
    // The verdict also needs the design loop and the nonlinear model's runs:
    // their failures are listed with the shipped loop's.
    if (!linear.meets_specs)
      for (const std::string& f : linear.failures) v["failures"].push_back("design loop: " + f);
    if (run.nonlinear && run.nonlinear->verification && !run.nonlinear->verification->meets_specs)
      for (const std::string& f : run.nonlinear->verification->failures)
        v["failures"].push_back("nonlinear model, float64 update: " + f);
    // The design search's own loop, where it is a different one: the
    // linearized model of a nonlinear plant (else float64_reference, or the
    // shipped runs themselves for float64 C, cover it).
    if (nonlinear_plant) v["design_loop"] = VerificationRunsJson(linear, kExactZoh);
    if (run.shipped_reference)
      v["float64_reference"] =
          VerificationRunsJson(*run.shipped_reference, nonlinear_plant ? kNonlinearIntegration : kExactZoh);
  } else if (run.nonlinear) {
    const verify::NonlinearCheck& nl = *run.nonlinear;
    v = VerificationRunsJson(*main, nl.verification ? kNonlinearIntegration : kExactZoh);
    v["plant_model"] = nl.verification ? "nonlinear" : "linearized (the nonlinear run failed)";
    v["design_loop"] = VerificationRunsJson(linear, kExactZoh);
  } else {
    v = VerificationRunsJson(linear, kExactZoh);
    v["plant_model"] = nonlinear_plant ? "linearized" : "linear";
  }
  if (!run.shipped_error.empty()) v["failures"].push_back("emitted arithmetic: " + run.shipped_error);
  v["shipped"] = run.shipped.has_value();
  if (!run.problem->spec.plant.operating_levels.empty() && main)
    v["operating_range"] = OperatingRangeJson(run.problem->spec.plant, *main);
  if (verify::SpecRandomInputs(run.problem->spec).any())
    v["random_inputs"] = RandomInputsJson(run.problem->spec, run.random_predictions);
  const std::vector<verify::PlantVerification>& plants =
      run.shipped_uncertain.empty() ? d.uncertain_plants : run.shipped_uncertain;
  if (!plants.empty() && main) {
    v["uncertain_plants"] = UncertainPlantsJson(*main, plants, !run.shipped_uncertain.empty());
    for (const verify::PlantVerification& p : plants)
      for (const std::string& f : p.verification.failures)
        v["failures"].push_back(fmt::format("plant gain {}: {}", FormatNumber(p.gain), f));
  }
  if (run.recovery) {
    const verify::RecoveryLimits& rl = *run.recovery;
    auto bound = [](const verify::RecoveryBound& b) {
      return json{{"largest_recovered", Num(b.largest_recovered)}, {"smallest_failed", Num(b.smallest_failed)}};
    };
    json pulses = json::array();
    for (const verify::PulseRecovery& p : rl.pulses) {
      json pj = bound(p.size);
      pj["duration_s"] = p.duration_s;
      pulses.push_back(pj);
    }
    json r = {{"pulses", pulses},
              {"band", Num(rl.band)},
              {"run_s", rl.run_s},
              {"criterion",
               "from rest, a load pulse at the plant input (or the plant released from rest at a "
               "deviation, the controller at the operating point); recovered when y ends (the last "
               "10 % of the run) inside the band around the operating point; bisection on a log scale"}};
    if (rl.deviation_positive && rl.deviation_negative)
      r["initial_deviation"] = {{"positive", bound(*rl.deviation_positive)},
                                {"negative", bound(*rl.deviation_negative)}};
    else
      r["initial_deviation"] = {{"not_measured", rl.deviation_note}};
    v["recovery"] = r;
  }
  if (run.word_length) {
    const codegen::WordLengthDiagnosis& w = *run.word_length;
    json signals = json::array();
    for (const codegen::SignalResolution& r : w.signals)
      signals.push_back({{"signal", r.signal},
                         {"lsb", Num(r.lsb)},
                         {"gain_to_y", Num(r.gain_to_y)},
                         {"y_bound", Num(r.y_bound)},
                         {"extra_bits", r.extra_bits}});
    v["word_length"] = {
        {"needed_y_resolution", Num(w.needed)},
        {"word_bits", w.word_bits},
        {"needed_word_bits", w.needed_word_bits},
        {"signals", signals},
        {"numeric_that_meets", run.numeric_that_meets.empty() ? json(nullptr) : json(run.numeric_that_meets)}};
  }
  if (run.nonlinear) {
    const verify::NonlinearCheck& nl = *run.nonlinear;
    json nonlinear = {{"error", nl.error.empty() ? json(nullptr) : json(nl.error)},
                      {"effort_margin_note",
                       "on the nonlinear model the verdict needs u inside the limits (margin 0): the spec's effort "
                       "margin is the reserve, chosen on the linear model, for exactly this model error"}};
    if (nl.verification)
      nonlinear["float64_extreme_steps"] = VerificationRunsJson(*nl.verification, kNonlinearIntegration);
    if (nl.largest_steps)
      nonlinear["largest_passing_steps"] = {{"positive", StepLimitJson(nl.largest_steps->positive)},
                                            {"negative", StepLimitJson(nl.largest_steps->negative)}};
    v["nonlinear"] = nonlinear;
    if (!nl.error.empty()) v["failures"].push_back("nonlinear model: " + nl.error);
  }
  v["meets_specs"] = run.meets_specs();
  v["require_unsaturated"] = main->require_unsaturated;
  v["sampled_loop"] =
      SampledLoopJson(linear.sampled_loop,
                      d.controller ? d.controller->sample_time : std::numbers::pi / linear.sampled_loop.nyquist_rad_s);
  const double usage = verify::PeakLimitUsage(*main);
  v["effort"] = {{"peak_limit_usage", Num(usage)},
                 {"effort_margin_required",
                  run.nonlinear && run.nonlinear->verification ? 0.0 : run.problem->spec.controller.effort_margin},
                 {"effort_margin_achieved", Num(1.0 - usage)},
                 {"meaning", "limit usage = peak of u / hi (or u / lo) over the simulated steps; the "
                             "inactive intent needs usage <= 1 - effort_margin"}};
  return v;
}

// ---------------------------------------------------------------------------
// baselines, codegen, verdict

json BaselinesJson(const std::vector<design::BaselineRow>& rows) {
  json a = json::array();
  for (const design::BaselineRow& r : rows) {
    auto figure = [&](double x) { return r.stable ? Num(x) : json(nullptr); };
    a.push_back({{"name", r.name},
                 {"note", r.note},
                 {"stable", r.stable},
                 {"overshoot_pct", figure(r.overshoot_pct)},
                 {"settling_time_s", figure(r.settling_time_s)},
                 {"rise_time_s", figure(r.rise_time_s)},
                 {"steady_state_error", figure(r.steady_state_error)},
                 {"max_abs_u", figure(r.max_abs_u)},
                 {"saturated_fraction", figure(r.saturated_fraction)},
                 {"meets_specs", r.meets_specs}});
  }
  return a;
}

// The baselines and the design in one run under the step and the random
// load (design/random_load_comparison.h); null without that scenario.
json ComparisonJson(const CompileResults& run) {
  const std::optional<design::RandomLoadScenario> s = design::RandomLoadComparisonScenario(*run.problem);
  if (!s || !run.baselines || !run.design_random_load) return nullptr;
  const Spec& spec = run.problem->spec;
  json scenario = {{"step", Num(s->step)},
                   {"duration_s", Num(s->duration_s)},
                   {"window_start_s", Num(s->window_start_s)},
                   {"random_load",
                    {{"sigma", Num(spec.disturbance->sigma)},
                     {"mean", Num(spec.disturbance->mean)},
                     {"bandwidth", Num(spec.disturbance->bandwidth)}}},
                   {"load_seed", verify::LoadDisturbance{}.seed},
                   {"noise", nullptr},
                   {"meaning",
                    "every row: r steps by `step` at t = 0 while the random load (and the sensor noise) act from "
                    "t = 0, one realization (the seeds) for every row, the controller's float64 update on the "
                    "saturated sampled loop; overshoot and rise time (10-90 %) of y as a step response over the first "
                    "half, the step's transient (the positive step only; no settling time: under the random load y "
                    "leaves any fixed band now and then), max_abs_u and saturated_fraction of u "
                    "over the run, deviation_rms of y - r and sigma_u of u from window_start_s on"}};
  if (spec.noise) {
    scenario["noise"] = {{"sigma", Num(spec.noise->sigma)},
                         {"bandwidth", spec.noise->bandwidth ? Num(*spec.noise->bandwidth) : json(nullptr)},
                         {"seed", verify::MeasurementNoise{}.seed}};
  }
  json rows = json::array();
  auto row = [&](const std::string& name, const std::optional<design::RandomLoadRun>& r, const std::string& why) {
    const bool ok = r && r->stable;
    auto figure = [&](double x) { return ok ? Num(x) : json(nullptr); };
    rows.push_back({{"name", name},
                    {"stable", ok},
                    {"note", r ? r->note : why},
                    {"overshoot_pct", figure(ok ? r->overshoot_pct : 0.0)},
                    {"rise_time_s", figure(ok ? r->rise_time_s : 0.0)},
                    {"max_abs_u", figure(ok ? r->max_abs_u : 0.0)},
                    {"saturated_fraction", figure(ok ? r->saturated_fraction : 0.0)},
                    {"deviation_rms", figure(ok ? r->deviation_rms : 0.0)},
                    {"sigma_u", figure(ok ? r->sigma_u : 0.0)}});
  };
  row("qlcc design", run.design_random_load, "");
  for (const design::BaselineRow& b : *run.baselines)
    row(b.name, b.random_load, "no loop was built (the note of its baseline row says why)");
  return {{"scenario", scenario}, {"rows", rows}};
}

json FixedSignalJson(const codegen::FixedSignal& s, int word_bits) {
  // Q<integer bits>.<fraction bits> of a signed word (the sign bit not counted).
  return {{"name", s.name},
          {"bound", Num(s.bound)},
          {"headroom", Num(s.headroom)},
          {"frac_bits", s.frac_bits},
          {"q_format", fmt::format("Q{}.{}", word_bits - 1 - s.frac_bits, s.frac_bits)},
          {"bound_source", s.bound_source}};
}

json CodegenJson(const CompileResults& run) {
  if (!run.codegen) return nullptr;
  const codegen::CodegenResult& c = *run.codegen;
  json j;
  json files = json::array();
  for (const auto& [name, text] : c.files) files.push_back({{"name", name}, {"bytes", text.size()}});
  j["files"] = files;
  j["numeric"] = codegen::NumericName(run.problem->spec.implementation->numeric);
  j["emitted"] = run.code_emitted;
  j["forced"] = run.forced;
  const ImplementationSpec& impl = *run.problem->spec.implementation;
  j["layout"] = codegen::LayoutName(codegen::EmittedLayout(impl.numeric, impl.layout));
  json diags = json::array();
  for (const Diagnostic& dg : c.diagnostics.items())
    diags.push_back({{"severity", SeverityName(dg.severity)}, {"pointer", dg.pointer}, {"message", dg.message},
                     {"hint", dg.hint}});
  j["diagnostics"] = diags;
  if (!c.files.empty()) {
    j["state_bytes"] = c.state_bytes;
    j["step_cost"] = c.step_cost.ToJson();
  }
  if (c.target_size) j["target_size"] = c.target_size->ToJson();
  if (c.loop) {
    j["quantized_loop"] = {{"passed", c.loop->passed},
                           {"worst_u_deviation", Num(c.loop->worst_u_deviation)},
                           {"u_deviation_limit", Num(c.loop->u_deviation_limit)},
                           {"worst_run", c.loop->worst_run},
                           {"state_saturations", c.loop->state_saturations},
                           {"poles_checked", c.loop->poles_checked},
                           // Against verification.sampled_loop.max_pole_modulus, the
                           // same loop with the float64 coefficients.
                           {"spectral_radius_quantized", Num(c.loop->spectral_radius_quantized)}};
  }
  if (c.fixed_point) {
    const codegen::FixedPointRealization& f = *c.fixed_point;
    json states = json::array();
    for (const auto& s : f.states) states.push_back(FixedSignalJson(s, f.word_bits));
    // Each row's accumulator and its error bound before the store
    // (FixedRow::ErrorBound), also in steps of the row's output format.
    std::vector<int> operand_frac_bits;
    for (int k = 0; k < f.order + 3; ++k) operand_frac_bits.push_back(f.operand_frac_bits(k));
    json rows = json::array();
    auto add_row = [&](const std::string& name, const codegen::FixedRow& row) {
      const double bound = row.ErrorBound(f.word_bits, operand_frac_bits);
      rows.push_back({{"row", name},
                      {"terms", row.terms.size()},
                      {"dropped", row.dropped.size()},
                      {"acc_frac_bits", row.acc_frac_bits},
                      {"out_frac_bits", row.out_frac_bits},
                      {"error_bound", Num(bound)},
                      {"error_bound_output_steps", Num(std::ldexp(bound, row.out_frac_bits))}});
    };
    add_row("u", f.u_row);
    for (size_t i = 0; i < f.state_rows.size(); ++i) add_row(fmt::format("x[{}]+", i), f.state_rows[i]);
    for (size_t i = 0; i < f.init_rows.size(); ++i) add_row(fmt::format("x[{}] at init", i), f.init_rows[i]);
    j["fixed_point"] = {
        {"products", f.aligned ? "aligned" : "shifted"},
        {"rows", rows},
        {"signals",
         {FixedSignalJson(f.r, f.word_bits), FixedSignalJson(f.y, f.word_bits), FixedSignalJson(f.u, f.word_bits)}},
        {"states", states},
        {"max_coefficient_error", Num(f.max_coefficient_error)},
        {"offsets_raw", {{"r0", f.r0_raw}, {"y0", f.y0_raw}, {"u0", f.u0_raw}}},
        {"input_box_raw", {{"r", {f.r_box_lo_raw, f.r_box_hi_raw}}, {"y", {f.y_box_lo_raw, f.y_box_hi_raw}}}}};
  }
  return j;
}

json VerdictJson(const CompileResults& run, const json& doc) {
  json v = {{"kind", VerdictKindName(run.verdict_kind())},
            {"code_emitted", run.code_emitted},
            {"forced", run.forced}};
  const json& existence = doc["existence"];
  v["exists"] = existence.is_object() ? existence["exists"] : json(nullptr);
  const verify::Verification* main = run.design ? run.verdict_verification() : nullptr;
  v["meets_specs"] = main ? json(run.meets_specs()) : json(nullptr);
  v["saturation_reached"] = main ? json(WorstFigures(*main).saturated_fraction > 0.0) : json(nullptr);
  if (run.failure) {
    json f = {{"stage", PipelineStageName(run.failure->stage)}, {"message", run.failure->diagnostic.message}};
    if (!run.failure->diagnostic.hint.empty()) f["hint"] = run.failure->diagnostic.hint;
    if (!run.failure->diagnostic.pointer.empty()) f["pointer"] = run.failure->diagnostic.pointer;
    v["failure"] = f;
  } else {
    v["failure"] = nullptr;
  }
  return v;
}

// The samples of a run, thinned to at most `max_points` for the plot.
StepTrajectory PlotTrajectory(const verify::LoopTrajectory& t, double step, std::size_t max_points) {
  StepTrajectory s;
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

// A load step run from its start sample: t from the load step, y as the
// deviation from the level held; its label with the units after d and the
// level (" V", " mm", or "").
StepTrajectory LoadStepPlotTrajectory(const verify::LoadStepRun& run, std::size_t max_points, const std::string& d_unit,
                                      const std::string& level_unit) {
  const verify::LoopTrajectory& t = *run.trajectory;
  StepTrajectory s;
  s.r0 = run.load.size;
  s.label = fmt::format("d = {}{}{}, level {}{}", run.load.size > 0 ? "+" : "", FormatNumber(run.load.size), d_unit,
                        FormatNumber(run.load.level), level_unit);
  const double start = run.load.start_s.value_or(0.0);
  const std::size_t first = static_cast<std::size_t>(std::lround(start / t.sample_time));
  const std::size_t n = t.t.size() - std::min(first, t.t.size());
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  for (std::size_t k = first; k < t.t.size(); k += stride) {
    s.t.push_back(t.t[k] - start);
    s.y.push_back(t.y[k] - t.y0 - run.load.level);
    s.u.push_back(t.u[k]);
    s.v.push_back(t.v[k]);
  }
  return s;
}

}  // namespace

json BuildReportDocument(const CompileResults& run) {
  const Problem& problem = *run.problem;
  json doc = {{"report_version", kReportVersion},
              {"name", problem.spec.name},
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
    doc["existence"] = ExistenceJson(problem, d);
    if (d.adjoint_bandwidth) {
      doc["adjoint_bandwidth"] = {{"omega_a", Num(d.adjoint_bandwidth->omega_a)},
                                  {"zeta", Num(d.adjoint_bandwidth->zeta)},
                                  {"wn", Num(d.adjoint_bandwidth->wn)},
                                  {"binding", d.adjoint_bandwidth->binding},
                                  {"theory_section", "4"}};
    }
    doc["quasilinear"] = QuasilinearJson(run);
    doc["design"] = DesignJson(run);
    doc["verification"] = VerificationJson(run);
  }
  if (run.baselines) doc["baselines"] = BaselinesJson(*run.baselines);
  doc["comparison"] = ComparisonJson(run);
  doc["codegen"] = CodegenJson(run);
  doc["verdict"] = VerdictJson(run, doc);
  doc["conventions"] = ConventionsJson(doc);
  return doc;
}

PlotData BuildPlotData(const CompileResults& run) {
  PlotData plots;
  if (run.problem) {
    const PlantSpec::Units& units = run.problem->spec.plant.units;
    if (!units.output.empty()) plots.output_unit = units.output;
    if (!units.input.empty()) plots.input_unit = units.input;
  }
  if (!run.design) return plots;
  const design::DesignResult& d = *run.design;
  // The units after a value in a legend: " mm", or nothing when undeclared.
  const PlantSpec::Units& units = run.problem->spec.plant.units;
  const std::string y_unit = units.output.empty() ? "" : " " + units.output;
  const std::string u_unit = units.input.empty() ? "" : " " + units.input;
  if (const verify::Verification* v = run.verdict_verification()) {
    StepPlotData step;
    step.u_min = run.problem->spec.saturation.min;
    step.u_max = run.problem->spec.saturation.max;
    step.u_unit = u_unit;
    // The extreme steps: the ladder's smaller ones are scaled copies to the eye.
    const double hi = run.problem->spec.reference.step_max;
    const double lo = run.problem->spec.reference.step_min.value_or(-hi);
    bool all_from_rest = true;  // at the operating point: the envelope is about r0 itself
    for (const verify::StepRun& r : v->runs)
      if (r.trajectory && r.kind == verify::StepRun::Kind::kStep && (r.step == hi || r.step == lo)) {
        step.steps.push_back(PlotTrajectory(*r.trajectory, r.step, kPlotPoints));
        step.steps.back().unit = y_unit;
        all_from_rest = all_from_rest && r.from == 0.0;
      }
    if (all_from_rest) {
      step.envelope.overshoot_pct = run.problem->spec.specs.overshoot_pct;
      step.envelope.settling_time_s = run.problem->spec.specs.settling_time_s;
    }
    if (!step.steps.empty()) plots.step = step;
    StepPlotData load = step;
    load.steps.clear();
    load.envelope = {};
    for (const verify::LoadStepRun& r : v->load_steps)
      if (r.trajectory) load.steps.push_back(LoadStepPlotTrajectory(r, kPlotPoints, u_unit, y_unit));
    if (!load.steps.empty()) plots.load_step = load;
  }
  if (run.tf_loci) {
    const design::TfLoci& loci = *run.tf_loci;
    if (!loci.root_locus.s_branches.empty() || !loci.root_locus.classical_branches.empty())
      plots.root_locus = loci.root_locus;
    if (loci.tracking_error) plots.tracking_error_locus = *loci.tracking_error;
  }
  if (run.monte_carlo && (d.quasilinear || d.tf()) && !run.monte_carlo->u_histogram_counts.empty()) {
    HistogramPlotData h;
    h.edges = run.monte_carlo->u_histogram_edges;
    h.counts = run.monte_carlo->u_histogram_counts;
    double mu = 0.0, sigma = 0.0;
    if (d.tf() && !d.tf()->solutions.empty()) {
      mu = d.tf()->solutions.back().mu_u;  // the largest-N solution, the one the design uses
      sigma = d.tf()->solutions.back().sigma_u;
    } else if (d.quasilinear) {
      mu = d.quasilinear->principal.mu_u;
      sigma = d.quasilinear->principal.sigma_u;
    }
    h.predicted_mu_u = std::isfinite(mu) ? mu : 0.0;
    h.predicted_sigma_u = std::isfinite(sigma) ? sigma : 0.0;
    h.u_min = run.problem->spec.saturation.min;
    h.u_max = run.problem->spec.saturation.max;
    h.u_unit = u_unit;
    plots.u_histogram = h;
  }
  if (run.design_random_load && run.baselines) {
    ComparisonPlotData c;
    c.u_min = run.problem->spec.saturation.min;
    c.u_max = run.problem->spec.saturation.max;
    c.u_unit = u_unit;
    auto add = [&](const std::string& name, const std::optional<design::RandomLoadRun>& r) {
      if (!r || !r->stable || r->t.empty()) return;
      ComparisonTrajectory tr;
      tr.label = name;
      tr.t = r->t;
      tr.r = r->r;
      tr.y = r->y;
      tr.u = r->u;
      c.runs.push_back(std::move(tr));
    };
    add("qlcc design", run.design_random_load);
    for (const design::BaselineRow& b : *run.baselines) add(b.name, b.random_load);
    if (!c.runs.empty()) plots.comparison = c;
  }
  // The loop plots need L, S and T finite at every point: a controller or
  // plant pole on the unit circle (L infinite there) or a closed-loop pole
  // on it (1 + L = 0) has no such plot; the table still has the margins.
  auto drawable = [](const std::vector<std::complex<double>>& L) {
    return std::all_of(L.begin(), L.end(), [](const std::complex<double>& l) {
      return std::isfinite(l.real()) && std::isfinite(l.imag()) && std::abs(1.0 + l) > 0.0;
    });
  };
  if (d.verification && !d.verification->sampled_loop.response_w_rad_s.empty() &&
      drawable(d.verification->sampled_loop.response_loop)) {
    const verify::SampledLoopAnalysis& a = d.verification->sampled_loop;
    LoopResponsePlotData loop;
    loop.w = a.response_w_rad_s;
    loop.L = a.response_loop;
    loop.gain_crossover_rad_s = a.gain_crossover_rad_s;
    loop.phase_crossover_rad_s = a.phase_crossover_rad_s;
    loop.modulus_margin = a.modulus_margin;
    loop.stable = a.stable;
    plots.loop_response = loop;
  }
  const verify::Verification* v = run.verdict_verification();
  if (v && !v->random_runs.empty() && !v->random_runs.front().u_histogram_counts.empty()) {
    const verify::RandomRun& r = v->random_runs.front();
    HistogramPlotData h;
    h.edges = r.u_histogram_edges;
    h.counts = r.u_histogram_counts;
    if (!run.random_predictions.empty()) {
      const design::RandomInputSolution& p = run.random_predictions.front().principal;
      h.predicted_mu_u = std::isfinite(p.mu_u) ? p.mu_u : 0.0;
      h.predicted_sigma_u = std::isfinite(p.sigma_u) ? p.sigma_u : 0.0;
    }
    h.u_min = run.problem->spec.saturation.min;
    h.u_max = run.problem->spec.saturation.max;
    h.u_unit = u_unit;
    plots.random_u_histogram = h;
  }
  return plots;
}

}  // namespace qlcc::report
