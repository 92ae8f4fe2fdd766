#include "compiler/design/tf_loci.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/qlc/loop_stability.h"
#include "compiler/qlc/quasilinear_gain.h"
#include "compiler/qlc/quasilinear_loop.h"

namespace qlcc::design {

namespace {

using Roots = std::vector<std::complex<double>>;

Roots ToVector(const Eigen::VectorXcd& v) { return Roots(v.data(), v.data() + v.size()); }

// Roots of den + g num, in the order of `previous` (each previous root keeps
// the nearest new one; pairs are taken closest first), so that consecutive
// grid points continue the same branch.
Roots NextRoots(const lti::Polynomial& den, const lti::Polynomial& num, double g, const Roots& previous) {
  const Roots roots = ToVector(lti::PolyRoots(lti::PolyAdd(den, lti::PolyScale(num, g))));
  if (previous.size() != roots.size()) return roots;
  struct Pair {
    double distance;
    std::size_t from, to;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < previous.size(); ++i)
    for (std::size_t j = 0; j < roots.size(); ++j) pairs.push_back({std::abs(previous[i] - roots[j]), i, j});
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  Roots ordered(roots.size());
  std::vector<bool> from_used(previous.size()), to_used(roots.size());
  for (const Pair& p : pairs) {
    if (from_used[p.from] || to_used[p.to]) continue;
    ordered[p.from] = roots[p.to];
    from_used[p.from] = to_used[p.to] = true;
  }
  return ordered;
}

// Sorted, merged intervals of effective gain reached by K N(K) on the grid.
std::vector<std::pair<double, double>> ReachedEffectiveGains(const std::vector<SLocusPoint>& locus) {
  std::vector<const SLocusPoint*> points;
  for (const auto& p : locus) points.push_back(&p);
  std::stable_sort(points.begin(), points.end(), [](auto* a, auto* b) { return a->K < b->K; });
  std::vector<std::pair<double, double>> reached;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const SLocusPoint& a = *points[i];
    const SLocusPoint& b = *points[i + 1];
    if (a.N.empty() || b.N.empty()) continue;
    reached.emplace_back(std::min(a.effective_gain, b.effective_gain), std::max(a.effective_gain, b.effective_gain));
  }
  // K -> 0: N -> 1 and K_e -> 0, so the locus starts at the open-loop poles.
  if (!points.empty() && !points.front()->N.empty()) reached.emplace_back(0.0, points.front()->effective_gain);
  std::sort(reached.begin(), reached.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& r : reached) {
    if (!merged.empty() && r.first <= merged.back().second) merged.back().second = std::max(merged.back().second, r.second);
    else merged.push_back(r);
  }
  return merged;
}

// N of the largest-N quasilinear solution at K (nullopt: none, or the loop
// is unstable for every N).
std::optional<double> LargestSolutionN(const Problem& problem, const lti::TransferFunction& structure,
                                       const RandomSignal& reference, double K) {
  try {
    const qlc::QuasilinearLoop loop = qlc::BuildQuasilinearLoop(problem.plant_tf, structure, reference, std::nullopt);
    if (qlc::AnalyzeGainStability(loop.char_den, lti::PolyScale(loop.char_num, K), 1.0).stable_intervals.empty())
      return std::nullopt;
    const qlc::QuasilinearGainResult r = qlc::SolveQuasilinearGain(loop, problem.spec.saturation, K);
    if (r.solutions.empty()) return std::nullopt;
    return r.solutions.back().N;
  } catch (const NumericalError&) {
    return std::nullopt;
  }
}

}  // namespace

TfLoci ComputeTfLoci(const Problem& problem, const lti::TransferFunction& structure, const TfGainDesign& design,
                     const TfLociOptions& options) {
  TfLoci out;
  out.truncation_level = options.truncation_level;
  SRootLocus& rl = out.root_locus;
  const lti::Polynomial den = lti::PolyMultiply(structure.den, problem.plant_tf.den);
  const lti::Polynomial num = lti::PolyMultiply(structure.num, problem.plant_tf.num);
  rl.open_loop_poles = ToVector(lti::PolyRoots(den));
  if (lti::PolyDegree(num) > 0) rl.open_loop_zeros = ToVector(lti::PolyRoots(num));
  rl.admissible_region = design.region;

  // One grid of effective gains for both loci: 0, log-spaced points, and the
  // ends of the reached intervals (so the S-locus ends exactly there).
  const std::vector<std::pair<double, double>> reached = ReachedEffectiveGains(design.locus);
  const double k_lo = design.k_min > 0 ? design.k_min * 1e-3 : 1e-6;
  const double k_hi = std::max(design.k_max, k_lo * 10) * options.classical_span;
  std::vector<double> grid = {0.0};
  for (int i = 0; i < options.classical_points; ++i)
    grid.push_back(k_lo * std::pow(k_hi / k_lo, static_cast<double>(i) / (options.classical_points - 1)));
  for (const auto& r : reached) grid.insert(grid.end(), {r.first, r.second});
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  std::vector<Roots> roots;
  Roots previous;
  for (double g : grid) roots.push_back(previous = NextRoots(den, num, g, previous));
  const std::size_t branches = roots.front().size();
  auto is_reached = [&](double g) {
    for (const auto& r : reached)
      if (g >= r.first && g <= r.second) return true;
    return false;
  };
  // Where on the S-locus every S-pole is in the admissible region.
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!is_reached(grid[i])) continue;
    out.max_effective_gain = std::max(out.max_effective_gain, grid[i]);
    bool inside = roots[i].size() == branches;
    for (const auto& z : roots[i]) inside = inside && design.region.contains(z);
    if (!inside) continue;
    auto& r = out.region_effective_gains;
    if (!r.empty() && i > 0 && r.back().second == grid[i - 1]) r.back().second = grid[i];
    else r.emplace_back(grid[i], grid[i]);
  }
  for (std::size_t b = 0; b < branches; ++b) {
    std::vector<std::complex<double>> classical, s_run;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (roots[i].size() != branches) continue;
      classical.push_back(roots[i][b]);
      if (is_reached(grid[i])) {
        s_run.push_back(roots[i][b]);
      } else if (!s_run.empty()) {
        rl.s_branches.push_back(std::move(s_run));
        s_run.clear();
      }
    }
    rl.classical_branches.push_back(std::move(classical));
    if (!s_run.empty()) rl.s_branches.push_back(std::move(s_run));
  }

  if (std::isfinite(design.termination_gain) && design.termination_poles.size() > 0)
    rl.termination_points = ToVector(design.termination_poles);
  if (design.s_poles.size() > 0 && design.K > 0.0 && !design.solutions.empty())
    rl.design_points = ToVector(design.s_poles);

  // Truncation points on the design's (zero-mean) reference class:
  // |1/(K0 C0) + P0| = sigma_r / (level alpha), alpha the nearer limit (the
  // larger side of I0), as qlc::ComputeRootLocus does; the S-poles there.
  const lti::DcGain& P = problem.plant_dc;
  const lti::DcGain C = lti::ComputeDcGain(structure);
  const double alpha = std::min(-problem.spec.saturation.min, problem.spec.saturation.max);
  const double sigma_r = design.reference_class.sigma;
  if (!P.infinite && !C.infinite && C.value != 0.0 && alpha > 0.0 && sigma_r > 0.0) {
    const double c = sigma_r / (options.truncation_level * alpha);
    double K0 = std::numeric_limits<double>::infinity();
    for (double sign : {1.0, -1.0}) {
      const double K = 1.0 / (C.value * (sign * c - P.value));
      if (K > 0.0 && std::isfinite(K)) K0 = std::min(K0, K);
    }
    if (std::isfinite(K0)) {
      out.truncation_gain = K0;
      if (const auto N = LargestSolutionN(problem, structure, design.reference_class, K0))
        rl.truncation_points = ToVector(lti::PolyRoots(lti::PolyAdd(den, lti::PolyScale(num, K0 * *N))));
    }
  }
  if (!out.truncation_gain) {
    // I0 grows with K towards sigma_r / (|P0| alpha) (constant at that value
    // with C0 = inf; 0 with P0 = inf).
    out.truncation_supremum = P.infinite ? 0.0 : sigma_r / (std::abs(P.value) * alpha);
    out.controller_integrates = C.infinite;
  }

  // Tracking-error locus, for the reference with the largest step's mean.
  const double r0 = problem.spec.reference.step_max;
  if (!(r0 != 0.0) || !std::isfinite(r0) || design.k_min <= 0.0 || !(design.k_max > design.k_min)) {
    out.tracking_error_note = "no step or no gain range";
    return out;
  }
  RandomSignal mean_class = design.reference_class;
  mean_class.mean = r0;
  const int gains = std::max(2, static_cast<int>(std::ceil(std::log10(design.k_max / design.k_min) *
                                                           options.tracking_error_per_decade)) + 1);
  TrackingErrorLocus te;
  std::string last_error;
  try {
    const qlc::QuasilinearLoop loop = qlc::BuildQuasilinearLoop(problem.plant_tf, structure, mean_class, std::nullopt);
    for (int i = 0; i < gains; ++i) {
      const double K = design.k_min * std::pow(design.k_max / design.k_min, static_cast<double>(i) / (gains - 1));
      // K whose loop is unstable for every N <= 1 is not on the locus.
      if (qlc::AnalyzeGainStability(loop.char_den, lti::PolyScale(loop.char_num, K), 1.0).stable_intervals.empty())
        continue;
      try {
        const qlc::QuasilinearGainResult r = qlc::SolveQuasilinearGain(loop, problem.spec.saturation, K);
        if (r.solutions.empty()) continue;
        te.gain.push_back(K);
        te.mu_e.push_back(r.solutions.back().mu_e);  // the largest-N solution, the design's choice
      } catch (const NumericalError& e) {
        last_error = e.what();  // a gain where the solver fails is left out
      }
    }
  } catch (const NumericalError& e) {
    last_error = e.what();
  }
  if (te.gain.empty()) {
    out.tracking_error_note = last_error.empty()
                                  ? "no quasilinear solution at any K for the reference with the step's mean"
                                  : last_error;
    return out;
  }
  te.reference_mean = r0;
  te.reference_sigma = mean_class.sigma;
  if (design.K > 0.0 && std::isfinite(design.K)) te.design_gain = design.K;
  if (out.truncation_gain) te.truncation_gain = out.truncation_gain;
  if (problem.spec.specs.steady_state_error)
    te.permissible_error = *problem.spec.specs.steady_state_error * std::abs(r0);
  out.tracking_error = std::move(te);
  return out;
}

}  // namespace qlcc::design
