#include "compiler/qlc/root_locus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/loop_stability.h"
#include "compiler/qlc/scalar_root.h"

namespace qlcc::qlc {
namespace {

double Alpha(const Saturation& sat) { return std::min(-sat.min, sat.max); }

// S(g): sigma_u of the unit-gain controller at effective gain g.
double S(const QuasilinearLoop& loop, double g) { return EvaluateLoopVariance(loop, g, false).sigma_u; }

Eigen::VectorXcd SPoles(const QuasilinearLoop& loop, double effective_gain) {
  return lti::PolyRoots(lti::PolyAdd(loop.char_den, lti::PolyScale(loop.char_num, effective_gain)));
}

}  // namespace

std::vector<double> TerminationGains(const QuasilinearLoop& loop, const Saturation& saturation,
                                     double effective_gain_max) {
  const double target = std::sqrt(2.0 / std::numbers::pi) * Alpha(saturation);
  const GainStability st = AnalyzeGainStability(loop.char_den, loop.char_num, effective_gain_max);
  std::vector<double> roots;
  auto h = [&](double g) { return g * S(loop, g) - target; };
  for (const GainInterval& iv : st.stable_intervals) {
    // Log-spaced in g over the interval, dense at its ends.
    const double lo = iv.lower > 0.0 ? iv.lower : iv.upper * 1e-9;
    const int n = 80;
    std::vector<double> g(n + 1), v(n + 1);
    for (int i = 0; i <= n; ++i) {
      g[i] = lo * std::pow(iv.upper / lo, static_cast<double>(i) / n);
      if (i == 0 && iv.lower > 0.0) g[i] = iv.lower + 1e-12 * (iv.upper - iv.lower);
      if (i == n && iv.upper != effective_gain_max) g[i] = iv.upper - 1e-12 * (iv.upper - iv.lower);
      v[i] = h(g[i]);
    }
    for (int i = 0; i < n; ++i) {
      if ((v[i] > 0) != (v[i + 1] > 0) || v[i + 1] == 0.0) {
        roots.push_back(FindRootBrent(h, g[i], g[i + 1], v[i], v[i + 1], 1e-13 * g[i + 1]));
      }
    }
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

GainCalibration CalibrateGain(const QuasilinearLoop& loop, const Saturation& saturation, double Ke) {
  if (!(Ke > 0.0) || !std::isfinite(Ke)) {
    throw NumericalError(fmt::format("gain calibration: the effective gain must be positive, got {}", Ke));
  }
  if (!(MaxRealPart(loop.char_den, loop.char_num, Ke) < 0.0)) {
    throw NumericalError(fmt::format("gain calibration: the loop is unstable at the effective gain {}", Ke),
                         "pick an S-pole location on a stable part of the root locus");
  }
  const double c = Alpha(saturation) / (std::numbers::sqrt2 * S(loop, Ke));
  const double sup = 2.0 / std::sqrt(std::numbers::pi) * c;  // lim K erf(c/K)
  if (!(Ke < sup)) {
    throw NumericalError(
        fmt::format("gain calibration: the effective gain {} is beyond the termination gain (K N(K) < {} for "
                    "every K)",
                    Ke, sup),
        "saturation limits the effective gain; choose a pole closer to the open-loop poles or widen the limits");
  }
  auto f = [&](double K) { return K * std::erf(c / K) - Ke; };
  double a = Ke, b = 2.0 * Ke;
  while (f(b) < 0.0) b *= 2.0;
  GainCalibration r;
  r.K = FindRootBrent(f, a, b, f(a), f(b), 1e-14 * b);
  r.effective_gain = Ke;
  r.N = Ke / r.K;
  return r;
}

GainCalibration CalibrateGainForPole(const QuasilinearLoop& loop, const Saturation& saturation,
                                     std::complex<double> pole) {
  const std::complex<double> num = lti::PolyEvaluate(loop.char_num, pole);
  const std::complex<double> Ke = -lti::PolyEvaluate(loop.char_den, pole) / num;
  if (std::abs(Ke.imag()) > 1e-8 * std::abs(Ke) || !(Ke.real() > 0.0)) {
    throw NumericalError(
        fmt::format("gain calibration: s = {}{:+}j is not on the root locus for a positive gain (K_e = {}{:+}j)",
                    pole.real(), pole.imag(), Ke.real(), Ke.imag()),
        "pick a point of the classical root locus of G_C G_P");
  }
  return CalibrateGain(loop, saturation, Ke.real());
}

RootLocus ComputeRootLocus(const lti::TransferFunction& plant, const lti::TransferFunction& controller,
                           const Saturation& saturation, const RandomSignal& reference,
                           const RootLocusOptions& options) {
  const QuasilinearLoop loop = BuildQuasilinearLoop(plant, controller, reference, std::nullopt);
  double kmin = options.gain_min, kmax = options.gain_max;
  if (kmin <= 0.0) {
    // Start below the first stable effective gain (the locus is empty where
    // the loop is unstable for every N <= 1).
    const GainStability st = AnalyzeGainStability(loop.char_den, loop.char_num, 1e12);
    if (st.stable_intervals.empty()) {
      throw NumericalError("root locus: the loop is unstable for every effective gain up to 1e12",
                           "the controller shape cannot stabilize the plant; redesign it");
    }
    kmin = 1e-3 * std::max(st.stable_intervals.front().lower, 1.0);
    if (st.stable_intervals.front().lower > 0.0) kmin = st.stable_intervals.front().lower * 1.0001;
  }
  if (kmax <= 0.0) kmax = kmin * 1e6;
  RootLocus out;
  out.points.reserve(options.gains);
  for (int i = 0; i < options.gains; ++i) {
    const double K = kmin * std::pow(kmax / kmin, options.gains > 1 ? double(i) / (options.gains - 1) : 0.0);
    RootLocusPoint p;
    p.K = K;
    // K whose loop is unstable for every N is not on the S-locus.
    if (!AnalyzeGainStability(loop.char_den, lti::PolyScale(loop.char_num, K), 1.0).stable_intervals.empty()) {
      const QuasilinearGainResult r = SolveQuasilinearGain(loop, saturation, K, options.gain);
      for (const QuasilinearSolution& s : r.solutions) {
        p.N.push_back(s.N);
        p.effective_gain.push_back(K * s.N);
        p.poles.push_back(SPoles(loop, K * s.N));
        p.mu_e.push_back(s.mu_e);
      }
    }
    out.points.push_back(std::move(p));
  }
  out.termination_gains = TerminationGains(loop, saturation, options.effective_gain_span * kmax);
  out.termination_gain = out.termination_gains.empty() ? kInf : out.termination_gains.front();
  // Truncation: |1/(K C0) + P0| = sigma_r / (level alpha).
  if (!loop.plant_dc.infinite && !loop.controller_dc.infinite && loop.controller_dc.value != 0.0) {
    const double c = reference.sigma / (options.truncation_level * Alpha(saturation));
    const double C0 = loop.controller_dc.value, P0 = loop.plant_dc.value;
    double K0 = kInf;
    for (double sign : {1.0, -1.0}) {
      const double K = 1.0 / (C0 * (sign * c - P0));
      if (K > 0.0 && std::isfinite(K)) K0 = std::min(K0, K);
    }
    if (std::isfinite(K0)) {
      Truncation t;
      t.K0 = K0;
      t.I0 = AmplitudeTruncationIndicator(loop, saturation, K0);
      if (!AnalyzeGainStability(loop.char_den, lti::PolyScale(loop.char_num, K0), 1.0).stable_intervals.empty()) {
        for (const QuasilinearSolution& s : SolveQuasilinearGain(loop, saturation, K0, options.gain).solutions) {
          t.N.push_back(s.N);
          t.poles.push_back(SPoles(loop, K0 * s.N));
        }
      }
      out.truncation = t;
    }
  }
  return out;
}

}  // namespace qlcc::qlc
