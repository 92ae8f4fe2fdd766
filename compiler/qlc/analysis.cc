#include "compiler/qlc/analysis.h"

#include <cmath>
#include <limits>

#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/quasilinear_loop.h"

namespace qlcc::qlc {
namespace {

nlohmann::json Num(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

nlohmann::json Complexes(const Eigen::VectorXcd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back({Num(v(i).real()), Num(v(i).imag())});
  return a;
}

nlohmann::json Signal(const RandomSignal& s) {
  return {{"sigma", Num(s.sigma)}, {"mean", Num(s.mean)}, {"bandwidth", Num(s.bandwidth)}};
}

double RelativeError(double simulated, double predicted) {
  return predicted == 0.0 ? (simulated == 0.0 ? 0.0 : std::numeric_limits<double>::infinity())
                          : (simulated - predicted) / std::abs(predicted);
}

}  // namespace

Analysis AnalyzeLoop(const lti::TransferFunction& plant, const lti::TransferFunction& controller,
                     const Saturation& saturation, const std::optional<RandomSignal>& reference,
                     const std::optional<RandomSignal>& disturbance,
                     const std::optional<PerformanceSpecs>& step_specs, const AnalysisOptions& options) {
  Analysis a;
  a.saturation = saturation;
  a.reference = reference;
  a.disturbance = disturbance;
  const QuasilinearLoop loop = BuildQuasilinearLoop(plant, controller, reference, disturbance);
  a.plant_dc = loop.plant_dc;
  a.controller_dc = loop.controller_dc;
  a.quasilinear = SolveQuasilinearGain(loop, saturation, 1.0, options.gain);
  if (!a.quasilinear.note.empty()) a.notes.push_back(a.quasilinear.note);
  a.trackable_domain = ComputeTrackableDomain(loop.plant_dc, loop.controller_dc, saturation);
  if (step_specs && step_specs->any_transient()) {
    a.adjoint_bandwidth = ComputeAdjointBandwidth(step_specs->overshoot_pct, step_specs->settling_time_s,
                                                  step_specs->rise_time_s, options.adjoint_bandwidth);
  }
  if (options.free_gain && reference) {
    a.root_locus = ComputeRootLocus(plant, controller, saturation, *reference, options.root_locus);
  }
  if (options.monte_carlo) {
    try {
      a.monte_carlo =
          SimulateSaturatedLoop(plant, controller, saturation, reference, disturbance, options.monte_carlo_options);
      for (const QuasilinearSolution& s : a.quasilinear.solutions) {
        PredictionError e;
        e.sigma_u = RelativeError(a.monte_carlo->sigma_u.mean, s.sigma_u);
        e.mu_u = RelativeError(a.monte_carlo->mu_u.mean, s.mu_u);
        e.sigma_e = RelativeError(a.monte_carlo->sigma_e.mean, s.sigma_e);
        e.N = RelativeError(a.monte_carlo->N_effective, s.N);
        a.monte_carlo_errors.push_back(e);
      }
    } catch (const NumericalError& e) {
      a.notes.push_back(std::string("Monte Carlo not run: ") + e.what());
    }
  }
  return a;
}

nlohmann::json ToJson(const Analysis& a) {
  nlohmann::json j;
  nlohmann::json sols = nlohmann::json::array();
  for (const QuasilinearSolution& s : a.quasilinear.solutions) {
    sols.push_back({{"N", Num(s.N)},
                    {"mu_u", Num(s.mu_u)},
                    {"sigma_u", Num(s.sigma_u)},
                    {"m", Num(s.m)},
                    {"asymmetry", Num(s.asymmetry)},
                    {"sigma_e", Num(s.sigma_e)},
                    {"mu_e", Num(s.mu_e)},
                    {"srs", Num(s.srs)},
                    {"i0", Num(s.i0)},
                    {"residual", Num(s.residual)},
                    {"dsigma_u_dN", Num(s.dsigma_u_dN)},
                    {"method", s.method}});
  }
  nlohmann::json crit = nlohmann::json::array(), intervals = nlohmann::json::array();
  for (double c : a.quasilinear.stability.critical_gains) crit.push_back(Num(c));
  for (const GainInterval& iv : a.quasilinear.stability.stable_intervals)
    intervals.push_back({{"lower", Num(iv.lower)}, {"upper", Num(iv.upper)}, {"lower_included", false},
                         {"upper_included", iv.upper == 1.0}});
  j["quasilinear"] = {{"solutions", sols},
                      {"symmetric_zero_mean", a.quasilinear.symmetric_zero_mean},
                      {"stability", {{"critical_N", crit}, {"stable_intervals", intervals}}},
                      {"note", a.quasilinear.note}};
  j["saturation"] = {{"min", Num(a.saturation.min)}, {"max", Num(a.saturation.max)}};
  if (a.reference) j["reference"] = Signal(*a.reference);
  if (a.disturbance) j["disturbance"] = Signal(*a.disturbance);
  auto dc = [](const lti::DcGain& g) { return Num(g.infinite ? g.value * INFINITY : g.value); };
  j["dc_gains"] = {{"P0", dc(a.plant_dc)}, {"C0", dc(a.controller_dc)}};
  j["trackable_domain"] = {{"min", Num(a.trackable_domain.min)},
                           {"max", Num(a.trackable_domain.max)},
                           {"steady_gain", Num(a.trackable_domain.steady_gain)}};
  if (a.adjoint_bandwidth) {
    const AdjointBandwidth& b = *a.adjoint_bandwidth;
    j["adjoint_bandwidth"] = {{"omega_a", Num(b.omega_a)},         {"zeta", Num(b.zeta)},
                              {"wn", Num(b.wn)},                   {"wn_settling", Num(b.wn_settling)},
                              {"wn_rise", Num(b.wn_rise)},         {"binding", b.binding}};
  }
  if (a.root_locus) {
    const RootLocus& rl = *a.root_locus;
    nlohmann::json pts = nlohmann::json::array();
    for (const RootLocusPoint& p : rl.points) {
      nlohmann::json poles = nlohmann::json::array(), n = nlohmann::json::array(), ke = nlohmann::json::array(),
                     mue = nlohmann::json::array();
      for (std::size_t i = 0; i < p.N.size(); ++i) {
        n.push_back(Num(p.N[i]));
        ke.push_back(Num(p.effective_gain[i]));
        poles.push_back(Complexes(p.poles[i]));
        mue.push_back(Num(p.mu_e[i]));
      }
      pts.push_back({{"K", Num(p.K)}, {"N", n}, {"effective_gain", ke}, {"poles", poles}, {"mu_e", mue}});
    }
    nlohmann::json term = nlohmann::json::array();
    for (double t : rl.termination_gains) term.push_back(Num(t));
    j["root_locus"] = {{"points", pts}, {"termination_gain", Num(rl.termination_gain)}, {"termination_gains", term}};
    if (rl.truncation) {
      nlohmann::json poles = nlohmann::json::array(), n = nlohmann::json::array();
      for (std::size_t i = 0; i < rl.truncation->N.size(); ++i) {
        n.push_back(Num(rl.truncation->N[i]));
        poles.push_back(Complexes(rl.truncation->poles[i]));
      }
      j["root_locus"]["truncation"] = {{"K0", Num(rl.truncation->K0)}, {"I0", Num(rl.truncation->I0)},
                                       {"N", n}, {"poles", poles}};
    } else {
      j["root_locus"]["truncation"] = nullptr;
    }
  }
  if (a.monte_carlo) {
    const MonteCarloResult& mc = *a.monte_carlo;
    auto est = [](const MonteCarloEstimate& e) {
      return nlohmann::json{{"mean", Num(e.mean)}, {"half_width_95", Num(e.half_width_95)}};
    };
    nlohmann::json errs = nlohmann::json::array();
    for (const PredictionError& e : a.monte_carlo_errors)
      errs.push_back({{"sigma_u", Num(e.sigma_u)}, {"mu_u", Num(e.mu_u)}, {"sigma_e", Num(e.sigma_e)}, {"N", Num(e.N)}});
    j["monte_carlo"] = {{"figures",
                         {{"sigma_u", est(mc.sigma_u)},
                          {"mu_u", est(mc.mu_u)},
                          {"sigma_e", est(mc.sigma_e)},
                          {"mu_e", est(mc.mu_e)},
                          {"saturated_fraction", Num(mc.saturated_fraction)},
                          {"N_effective", Num(mc.N_effective)}}},
                        {"samples", mc.samples},
                        {"seed", mc.seed},
                        {"step", Num(mc.step)},
                        {"relative_error", errs}};
  }
  j["notes"] = a.notes;
  return j;
}

}  // namespace qlcc::qlc
