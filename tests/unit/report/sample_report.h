#pragma once
// A realistic report for the report tests, computed here because the other
// stages are not all in yet: the plant G_P = 1/(s^2 + 0.4 s + 1) of
// qlc-theory.md section 3 (P0 = 1), actuator limits [-5, 5], e_ss* = 1 %,
// under an integral servo loop (section 6)
//
//   x1' = x2,  x2' = -x1 - 0.4 x2 + v,  eta' = r - x1,
//   u = -k1 x1 - k2 x2 + ki eta,  v = sat(u),
//
// with gains placing the linear closed-loop poles at -3 (triple):
// det(sI - A_cl) = s^3 + (0.4 + k2) s^2 + (1 + k1) s + ki = (s + 3)^3 gives
// k1 = 26, k2 = 8.6, ki = 27; the largest step saturates the actuator briefly. The saturated loop is simulated by RK4 with v
// held over each step (ZOH, as a sampled controller would), for both step
// signs; the "predicted" figures are the same simulation without limits.
// The quasilinear and Monte Carlo numbers are the seed loop of section 9
// and 10 (inputs to the report, not results to test).
// Header-only: shared by tests/unit/report and tests/report/.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "compiler/report/plot_data.h"
#include "compiler/report/report_json.h"

namespace qlcc::report::testing {

struct ServoGains {
  double k1 = 26.0, k2 = 8.6, ki = 27.0;
};

inline StepTrajectory SimulateServoStep(const ServoGains& g, double r0, double lo, double hi,
                                        double t_final = 8.0, double dt = 0.002) {
  StepTrajectory s;
  s.r0 = r0;
  double x1 = 0, x2 = 0, eta = 0;
  const int n = static_cast<int>(std::lround(t_final / dt));
  auto deriv = [&](const std::array<double, 3>& x, double v) {
    return std::array<double, 3>{x[1], -x[0] - 0.4 * x[1] + v, r0 - x[0]};
  };
  for (int k = 0; k <= n; ++k) {
    double u = -g.k1 * x1 - g.k2 * x2 + g.ki * eta;
    double v = std::clamp(u, lo, hi);
    s.t.push_back(k * dt);
    s.r.push_back(r0);
    s.y.push_back(x1);
    s.u.push_back(u);
    s.v.push_back(v);
    std::array<double, 3> x{x1, x2, eta};
    auto add = [](std::array<double, 3> a, const std::array<double, 3>& b, double h) {
      for (int i = 0; i < 3; ++i) a[i] += h * b[i];
      return a;
    };
    auto k1 = deriv(x, v), k2 = deriv(add(x, k1, dt / 2), v), k3 = deriv(add(x, k2, dt / 2), v),
         k4 = deriv(add(x, k3, dt), v);
    for (int i = 0; i < 3; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    x1 = x[0];
    x2 = x[1];
    eta = x[2];
  }
  return s;
}

// Step figures by their definitions (2 % settling, 10-90 % rise, error at
// the end relative to the step, fraction of samples with u outside the limits).
inline nlohmann::json StepFigures(const StepTrajectory& s, double lo, double hi) {
  const double r0 = s.r0;
  double peak = 0, max_u = 0;
  int saturated = 0;
  double t10 = -1, t90 = -1, settle = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    double y = s.y[k] / r0;  // normalised so that both signs read the same
    peak = std::max(peak, y);
    max_u = std::max(max_u, std::abs(s.u[k]));
    if (s.u[k] < lo || s.u[k] > hi) ++saturated;
    if (t10 < 0 && y >= 0.1) t10 = s.t[k];
    if (t90 < 0 && y >= 0.9) t90 = s.t[k];
    if (std::abs(y - 1.0) > 0.02) settle = s.t[std::min(k + 1, s.t.size() - 1)];
  }
  return {{"r0", r0},
          {"overshoot_pct", 100.0 * std::max(0.0, peak - 1.0)},
          {"settling_time_s", settle},
          {"rise_time_s", t90 - t10},
          {"steady_state_error", std::abs(1.0 - s.y.back() / r0)},
          {"max_abs_u", max_u},
          {"saturated_fraction", static_cast<double>(saturated) / static_cast<double>(s.t.size())}};
}

// Worst of the steps' figures.
inline nlohmann::json WorstFigures(const std::vector<nlohmann::json>& steps) {
  nlohmann::json w;
  for (const char* key : {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error",
                          "max_abs_u", "saturated_fraction"}) {
    double m = 0;
    for (const auto& s : steps) m = std::max(m, s[key].get<double>());
    w[key] = m;
  }
  return w;
}

// Roots of s^3 + 0.4 s^2 + (1 + K_e) s + 0.5 K_e (loop K_e (s + 0.5)/s * G_P)
// for K_e on a grid, sorted into continuous branches by nearest neighbour.
inline std::vector<std::vector<std::complex<double>>> PiLocusBranches(double k_max, int points) {
  std::vector<std::vector<std::complex<double>>> branches(3);
  for (int i = 0; i < points; ++i) {
    double ke = k_max * std::pow(static_cast<double>(i) / (points - 1), 2.0);
    Eigen::Matrix3d companion;
    companion << -0.4, -(1 + ke), -0.5 * ke, 1, 0, 0, 0, 1, 0;
    Eigen::Vector3cd roots = companion.eigenvalues();
    std::vector<std::complex<double>> r(roots.data(), roots.data() + 3);
    if (i == 0) {
      std::sort(r.begin(), r.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
      for (int b = 0; b < 3; ++b) branches[b].push_back(r[b]);
      continue;
    }
    for (int b = 0; b < 3; ++b) {
      auto best = std::min_element(r.begin(), r.end(), [&](auto a, auto c) {
        return std::abs(a - branches[b].back()) < std::abs(c - branches[b].back());
      });
      branches[b].push_back(*best);
      r.erase(best);
    }
  }
  return branches;
}

struct SampleReport {
  nlohmann::json document;
  PlotData plots;
};

inline nlohmann::json Complexes(const std::vector<std::complex<double>>& z) {
  nlohmann::json a = nlohmann::json::array();
  for (auto c : z) a.push_back(JsonComplex(c));
  return a;
}

inline SampleReport MakeSampleReport() {
  using nlohmann::json;
  const double lo = -5.0, hi = 5.0, r0 = 4.5, e_ss = 0.01, P0 = 1.0;
  const ServoGains design;
  const double inf = std::numeric_limits<double>::infinity();

  // Adjoint bandwidth of F_d with zeta = 0.6, wn = 1.5 (qlc-theory.md section 4).
  const double zeta = 0.6, wn = 1.5, sigma = zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
  const double omega_a = std::sqrt(2.0) * wn * std::exp(-(sigma / wd) * std::atan(wd / sigma));

  SampleReport out;
  StepPlotData step;
  step.u_min = lo;
  step.u_max = hi;
  std::vector<json> steps, predicted_steps;
  for (double sign : {+1.0, -1.0}) {
    StepTrajectory s = SimulateServoStep(design, sign * r0, lo, hi);
    steps.push_back(StepFigures(s, lo, hi));
    StepTrajectory linear = SimulateServoStep(design, sign * r0, -inf, inf);
    predicted_steps.push_back(StepFigures(linear, -inf, inf));
    step.steps.push_back(std::move(s));
  }
  out.plots.step = step;

  json verification = WorstFigures(steps);
  verification["steps"] = steps;
  json checks = json::array();
  auto check = [&](const char* name, double required, double value) {
    checks.push_back({{"name", name}, {"required", required}, {"value", value}, {"met", value <= required}});
  };
  check("overshoot_pct", 10.0, verification["overshoot_pct"]);
  check("settling_time_s", 6.0, verification["settling_time_s"]);
  check("steady_state_error", e_ss, verification["steady_state_error"]);
  bool met = true;
  for (const auto& c : checks) met = met && c["met"].get<bool>();
  verification["checks"] = checks;
  verification["meets_specs"] = met;

  // A faster linear design (poles at -4: k1 = 47, k2 = 11.6, ki = 64) that
  // ignores the limits, as a baseline.
  json baselines = json::array();
  {
    ServoGains fast{47.0, 11.6, 64.0};
    std::vector<json> b;
    for (double sign : {+1.0, -1.0}) b.push_back(StepFigures(SimulateServoStep(fast, sign * r0, lo, hi), lo, hi));
    json row = WorstFigures(b);
    row["name"] = "linear pole placement at -4 (saturation ignored)";
    row["meets_specs"] = row["overshoot_pct"].get<double>() <= 10.0 &&
                         row["settling_time_s"].get<double>() <= 6.0;
    row["note"] = "k1 = 47, k2 = 11.6, ki = 64 | same plant";
    baselines.push_back(row);
  }

  const auto plant_poles = std::vector<std::complex<double>>{{-0.2, std::sqrt(0.96)}, {-0.2, -std::sqrt(0.96)}};
  const double Ts = 0.01;
  std::vector<std::complex<double>> cl = {{-3, 0}, {-3, 0}, {-3, 0}};
  std::vector<std::complex<double>> cl_z;
  for (auto p : cl) cl_z.push_back(std::exp(p * Ts));

  // Quasilinear numbers: qlc-theory.md section 10 (first row) and the Monte
  // Carlo of section 9, as a stage would report them.
  json quasilinear = {
      {"solutions", json::array({{{"N", 0.6562}, {"mu_u", 0.0}, {"sigma_u", 1.0562}, {"m", 0.0},
                                  {"asymmetry", 0.0}, {"sigma_e", 0.4137}, {"residual", 3.1e-13}}})},
      {"selected", 0},
      {"srs", 0.4137},
      {"truncation_indicator", inf},
      {"root_locus", {{"termination_gain", 6.25}, {"truncation_gain", inf}}},
      {"monte_carlo", {{"sigma_u", {{"mean", 1.55}, {"half_width_95", 0.012}}},
                       {"mu_u", {{"mean", 0.0021}, {"half_width_95", 0.009}}},
                       {"sigma_e", {{"mean", 0.47}, {"half_width_95", 0.004}}},
                       {"N_effective", 0.76},
                       {"saturated_fraction", 0.24},
                       {"samples", 1000000},
                       {"seed", 20261212}}}};

  RootLocusPlotData locus;
  locus.classical_branches = PiLocusBranches(40.0, 400);
  const double ke_star = 6.25;
  locus.s_branches = PiLocusBranches(ke_star, 200);
  for (const auto& b : locus.s_branches) locus.termination_points.push_back(b.back());
  locus.open_loop_poles = {{0, 0}, plant_poles[0], plant_poles[1]};
  locus.open_loop_zeros = {{-0.5, 0}};
  for (const auto& b : PiLocusBranches(2.0, 2)) locus.design_points.push_back(b.back());  // K_e = 2
  // A prototype with zeta = 0.5, zeta wn = 0.5 (wn = 1): the region's corner -0.5 +- 0.866j.
  locus.admissible_region = AdmissibleRegionData{-0.5, 0.5};
  quasilinear["root_locus"]["termination_points"] = Complexes(locus.termination_points);
  quasilinear["root_locus"]["truncation_points"] = json::array();
  out.plots.root_locus = locus;

  TrackingErrorLocusPlotData te;
  for (int i = 0; i <= 60; ++i) {
    double K = std::pow(10.0, -2.0 + 4.0 * i / 60.0);
    te.gain.push_back(K);
    te.mu_e.push_back(r0 / (1.0 + K * P0));  // unsaturated mean error of a P loop
  }
  te.design_gain = 2.0;
  out.plots.tracking_error_locus = te;

  // Histogram of Gaussian samples (own Box-Muller, fixed seed) with the Monte
  // Carlo's sigma, against the predicted sigma.
  HistogramPlotData h;
  h.u_min = -1.0;
  h.u_max = 1.0;
  h.predicted_mu_u = 0.0;
  h.predicted_sigma_u = 1.0562;
  const int bins = 40;
  for (int i = 0; i <= bins; ++i) h.edges.push_back(-6.0 + 12.0 * i / bins);
  h.counts.assign(bins, 0);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
    int b = static_cast<int>(std::floor((1.55 * z + 6.0) / 12.0 * bins));
    if (b >= 0 && b < bins) ++h.counts[b];
  }
  out.plots.u_histogram = h;
  out.plots.output_unit = "m";
  out.plots.input_unit = "V";

  out.document = {
      {"name", "second-order servo"},
      {"spec",
       {{"plant", {{"kind", "tf"}, {"transfer_function", "1 / (s^2 + 0.4 s + 1)"}}},
        {"saturation", {{"min", lo}, {"max", hi}}},
        {"reference", {{"kind", "step"}, {"step_max", r0}}},
        {"specs", {{"overshoot_pct", 10.0}, {"settling_time_s", 6.0}, {"steady_state_error", e_ss}}},
        {"controller", {{"architecture", "servo"}, {"intent", "inactive"}}},
        {"implementation", {{"sample_time_s", Ts}, {"numeric", "q15"}}}}},
      {"plant",
       {{"transfer_function", "1 / (s^2 + 0.4 s + 1)"},
        {"numerator", {1.0}},
        {"denominator", {1.0, 0.4, 1.0}},
        {"poles", Complexes(plant_poles)},
        {"zeros", json::array()},
        {"dc_gain", P0},
        {"stable", true},
        {"order", 2}}},
      {"existence",
       {{"exists", r0 <= hi * P0 / (1 - e_ss)},
        {"theory_section", "3"},
        {"P0", P0},
        {"C0", inf},
        {"lo", lo},
        {"hi", hi},
        {"r0_max", r0},
        {"e_ss_max", e_ss},
        {"bound", hi * P0 / (1 - e_ss)},
        {"trackable_domain", {{"lo", lo * P0}, {"hi", hi * P0}}}}},
      {"adjoint_bandwidth", {{"zeta", zeta}, {"wn", wn}, {"omega_a", omega_a}, {"theory_section", "4"}}},
      {"quasilinear", quasilinear},
      {"design",
       {{"architecture", "servo"},
        {"intent", "inactive"},
        {"gains", {{"k1", design.k1}, {"k2", design.k2}, {"ki", design.ki}}},
        {"N", 1.0},
        {"sample_time_s", Ts},
        {"closed_loop_poles", {{"continuous", Complexes(cl)}, {"discrete", Complexes(cl_z)}}},
        {"margins", {{"gain_margin_db", inf}, {"phase_margin_deg", 61.3}}},
        {"predicted", WorstFigures(predicted_steps)}}},
      {"verification", verification},
      {"baselines", baselines},
      {"codegen",
       {{"files", json::array({{{"name", "servo.c"}, {"bytes", 2417}}, {{"name", "servo.h"}, {"bytes", 911}}})},
        {"numeric", "q15"},
        {"q_formats", {{"y", "Q3.12"}, {"u", "Q4.11"}, {"k1", "Q5.10"}}},
        {"state_bytes", 6},
        {"coefficient_bytes", 24},
        {"instructions_per_step", 58},
        {"emitted", true},
        {"forced", false}}}};
  return out;
}

// The same spec with a step beyond the existence bound: r0* = 6 > 5.0505.
inline nlohmann::json MakeInfeasibleDocument() {
  nlohmann::json d = MakeSampleReport().document;
  d["existence"]["r0_max"] = 6.0;
  d["existence"]["exists"] = false;
  d["spec"]["reference"]["step_max"] = 6.0;
  for (const char* k : {"adjoint_bandwidth", "quasilinear", "design", "verification", "codegen"}) d[k] = nullptr;
  d.erase("baselines");
  return d;
}

}  // namespace qlcc::report::testing
