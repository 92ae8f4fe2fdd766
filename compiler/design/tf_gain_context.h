#pragma once
// Internal to the tf gain design (tf_gain_design.cc, tf_closest_gain.cc):
// what the constraint predicates of one design share, and the predicates
// themselves, each a pure function of the gain K (tf_gain_design.h, step 3).
#include <map>
#include <string>
#include <vector>

#include "compiler/design/tf_gain_design.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/quasilinear_loop.h"
#include "compiler/verify/spec_miss.h"

namespace qlcc::design {

struct Simulated {
  bool effort = false;
  bool specs = false;
  verify::SpecMiss miss = verify::UnsimulatedSpecMiss("unstable");
};

// Everything the constraint predicates of one tf gain design share, built once.
struct TfGainContext {
  const lti::TransferFunction& plant;
  const lti::TransferFunction& structure;
  const Saturation& saturation;
  const std::vector<double>& steps;
  const PerformanceSpecs& specs;
  double T;
  const TfGainDesignOptions& options;
  lti::StateSpace plant_ss{};
  lti::DiscreteStateSpace plant_zoh{};
  Prefilter prefilter{};
  qlc::AdjointBandwidth prototype{};
  SPoleRegion region{};
  RandomSignal reference_class{};
  qlc::QuasilinearLoop loop{};
  double P0 = 0.0, C0 = 0.0;  // +-inf for free integrators
  double rest_u_per_y = 0.0;  // 1 / P0, 0 for an integrating plant
  verify::VerifyOptions search_verify{};
  // The predicates below are pure in K; each result is kept, so that a K the
  // grid, a bisection and the final checks all ask about is computed once.
  mutable std::map<double, bool> stable_at{};
  mutable std::map<double, std::vector<qlc::QuasilinearSolution>> solutions_at{};
  mutable std::map<double, Simulated> simulated_at{};
};

TfGainContext MakeTfGainContext(const lti::TransferFunction& plant, const lti::TransferFunction& structure,
                               const Saturation& saturation, const std::vector<double>& steps,
                               const PerformanceSpecs& specs, double sample_time, const TfGainDesignOptions& options);

// The controller K G_C with the pre-filter, realized at the sample time
// (prewarped at the loop's gain crossover, written to *crossover).
TfRealization RealizeAt(const TfGainContext& ctx, double K, double* crossover = nullptr);
// The linear loop (N = 1) is Hurwitz in continuous time.
bool ContinuousStable(const TfGainContext& ctx, double K);
// ... and the sampled loop with the realized controller is Schur.
bool Stable(const TfGainContext& ctx, double K);
// Roots of den_C den_P + K_e num_C num_P.
Eigen::VectorXcd SPoles(const TfGainContext& ctx, double effective_gain);
// Every pole in the admissible region (with the options' relative slack).
bool InRegion(const TfGainContext& ctx, const Eigen::VectorXcd& poles);
// Every quasilinear solution at K, ascending N (none when unstable or failed).
std::vector<qlc::QuasilinearSolution> Solve(const TfGainContext& ctx, double K);
bool RegionHolds(const TfGainContext& ctx, double K);
double TruncationIndicator(const TfGainContext& ctx, double K);
bool TruncationHolds(const TfGainContext& ctx, double K);
// |1 / (1 + K C0 P0)|, 0 with a free integrator in the loop.
double StaticError(const TfGainContext& ctx, double K);
bool SteadyStateHolds(const TfGainContext& ctx, double K);
// The simulated saturated sampled loop at K with the search's options.
Simulated Simulate(const TfGainContext& ctx, double K);

// Figures at the chosen K: the solutions, S-poles, the realization and the
// full verification (feasible and reason from it).
void FinishAt(const TfGainContext& ctx, double K, TfGainDesign* d);
// Step 6 (tf_closest_gain.cc): the closest gain when no K is admissible;
// false when no K is stable.
bool ChooseClosest(const TfGainContext& ctx, TfGainDesign* d);

// Sets of K where `holds` is true: runs of true grid points, each end refined
// by bisection in log K between the last false and the first true point.
std::vector<KInterval> IntervalsOf(const std::vector<double>& grid, const std::vector<bool>& flags,
                                   const std::function<bool(double)>& holds, int iterations);

std::string FormatK(double k);
// A spec miss in words (the closest gain's figures).
std::string FormatMiss(const verify::SpecMiss& m);

}  // namespace qlcc::design
