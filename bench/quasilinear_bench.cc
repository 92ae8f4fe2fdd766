// One quasilinear solve for the maglev with the seed's loop-shaping
// controller (qlc-theory.md section 8; total order 8 with the coloring filter),
// target under 1 ms median; a 200-gain S-root locus, target under 200 ms.
#include <benchmark/benchmark.h>

#include "compiler/lti/polynomial.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/quasilinear_gain.h"
#include "compiler/qlc/root_locus.h"

namespace {

using qlcc::lti::MakeTransferFunction;
using qlcc::lti::Polynomial;

Polynomial P(std::initializer_list<double> c) {
  Polynomial p(static_cast<Eigen::Index>(c.size()));
  Eigen::Index i = 0;
  for (double v : c) p(i++) = v;
  return p;
}

// qlc-theory.md section 8: the maglev in metres and volts, and the seed's
// controller (2.32) G_C = -1.086e5 (s + 1.705)(s + 5.15) / (s (s + 7821)).
qlcc::lti::TransferFunction MaglevPlant() {
  return MakeTransferFunction(P({-3473.12}), P({1, 212.615, -980, -208362.7}));
}
qlcc::lti::TransferFunction SeedLoopShaping() {
  const Polynomial num = qlcc::lti::PolyScale(
      qlcc::lti::PolyMultiply(P({1, 1.705}), P({1, 5.15})), -1.086e5);
  return MakeTransferFunction(num, P({1, 7821, 0}));
}

void BM_QuasilinearSolveMaglevLoopShaping(benchmark::State& state) {
  const auto plant = MaglevPlant();
  const auto controller = SeedLoopShaping();
  const qlcc::Saturation saturation{-18.0, 18.0};
  // A millimetre-scale random reference at 10 rad/s.
  const qlcc::RandomSignal reference{1e-3, 0.0, 10.0};
  for (auto _ : state) {
    auto result = qlcc::qlc::SolveQuasilinearGain(plant, controller, saturation, reference,
                                                  std::nullopt);
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_QuasilinearSolveMaglevLoopShaping)->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)->ReportAggregatesOnly(true);

void BM_RootLocus200Gains(benchmark::State& state) {
  // G_P = 1/(s(s+1)), G_C = K, Omega = 1, alpha = sigma_r = 1.
  const auto plant = MakeTransferFunction(P({1}), P({1, 1, 0}));
  const auto controller = MakeTransferFunction(P({1}), P({1}));
  const qlcc::Saturation saturation{-1.0, 1.0};
  const qlcc::RandomSignal reference{1.0, 0.0, 1.0};
  qlcc::qlc::RootLocusOptions options;
  options.gains = 200;
  for (auto _ : state) {
    auto locus = qlcc::qlc::ComputeRootLocus(plant, controller, saturation, reference, options);
    benchmark::DoNotOptimize(locus);
  }
}
BENCHMARK(BM_RootLocus200Gains)->Unit(benchmark::kMillisecond)
    ->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
