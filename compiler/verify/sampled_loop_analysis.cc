#include "compiler/verify/sampled_loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {

namespace {

// The two discrete blocks of the loop, built once per analysis.
struct DiscreteLoop {
  double T = 0.0;
  Eigen::MatrixXd Ap, Ak;
  Eigen::VectorXd Bp, Bk;
  Eigen::RowVectorXd Cp, Ck;
  double Dk = 0.0;

  std::complex<double> Gain(double w) const {
    const std::complex<double> z = std::polar(1.0, w * T);
    auto eval = [z](const Eigen::MatrixXd& A, const Eigen::VectorXd& B,
                    const Eigen::RowVectorXd& C, double D) {
      if (A.rows() == 0) return std::complex<double>(D, 0.0);
      const Eigen::MatrixXcd M =
          z * Eigen::MatrixXcd::Identity(A.rows(), A.cols()) - A.cast<std::complex<double>>();
      const Eigen::VectorXcd x = lti::LuSolve(M, Eigen::VectorXcd(B.cast<std::complex<double>>()));
      return (C.cast<std::complex<double>>() * x)(0, 0) + D;
    };
    return -eval(Ak, Bk, Ck, Dk) * eval(Ap, Bp, Cp, 0.0);
  }
};

DiscreteLoop BuildLoop(const lti::StateSpace& plant, const DiscreteController& c, int computation_delay = 0) {
  if (plant.B.cols() != 1 || plant.C.rows() != 1) {
    throw NumericalError("sampled-loop check: the plant must be SISO",
                         "select one input and one measured output");
  }
  if (plant.D.size() > 0 && plant.D(0, 0) != 0.0) {
    throw NumericalError("sampled-loop check: the plant has a direct feedthrough",
                         "model the plant as strictly proper");
  }
  if (!(c.sample_time > 0.0)) {
    throw NumericalError(fmt::format("sampled-loop check: sample time {} s", c.sample_time),
                         "discretize the controller at a positive sample time");
  }
  DiscreteLoop loop;
  loop.T = c.sample_time;
  const lti::DiscreteStateSpace zoh = lti::DiscretizeZoh(plant, c.sample_time);
  const lti::DiscreteStateSpace pd = computation_delay ? lti::WithOneSampleInputDelay(zoh) : zoh;
  loop.Ap = pd.A;
  loop.Bp = pd.B.col(0);
  loop.Cp = pd.C.row(0);
  loop.Ak = c.Ac + c.Bv * c.Cc;
  loop.Bk = c.By + c.Bv * c.Dy;
  loop.Ck = c.Cc;
  loop.Dk = c.Dy;
  return loop;
}

// Degrees in (-180, 180].
double WrapDegrees(double deg) {
  double w = std::fmod(deg + 180.0, 360.0);
  if (w <= 0.0) w += 360.0;
  return w - 180.0;
}

// Bisection of a sign change of f on [a, b] (f(a) f(b) <= 0).
template <typename F>
double Bisect(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm <= 0.0) == (fa <= 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Golden-section search for a minimum of f on [a, b] (f unimodal there: the
// bracket is the grid's neighbours of its least point). Returns the abscissa.
template <typename F>
double GoldenMinimum(F f, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 80 && b - a > 1e-15 * std::abs(b); ++i) {
    if (fc <= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  return fc <= fd ? c : d;
}

// The least value of f over the grid w, refined between the neighbours of
// the least grid point; {w, f(w)}.
template <typename F>
std::pair<double, double> RefinedMinimum(F f, const std::vector<double>& w, const std::vector<double>& values) {
  const std::size_t n = w.size();
  std::size_t k = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (values[i] < values[k]) k = i;
  const double a = w[k > 0 ? k - 1 : 0], b = w[k + 1 < n ? k + 1 : n - 1];
  const double x = GoldenMinimum(f, a, b);
  const double fx = f(x);
  return fx < values[k] ? std::pair{x, fx} : std::pair{w[k], values[k]};
}

}  // namespace

std::complex<double> SampledLoopGain(const lti::StateSpace& plant,
                                     const DiscreteController& controller, double w) {
  return BuildLoop(plant, controller).Gain(w);
}

SampledLoopAnalysis AnalyzeSampledLoop(const lti::StateSpace& plant,
                                       const DiscreteController& c,
                                       const SampledLoopOptions& options) {
  const DiscreteLoop loop = BuildLoop(plant, c, options.computation_delay);
  SampledLoopAnalysis a;

  const Eigen::Index np = loop.Ap.rows(), nc = c.Ac.rows();
  Eigen::MatrixXd Acl(np + nc, np + nc);
  Acl.topLeftCorner(np, np) = loop.Ap + loop.Bp * c.Dy * loop.Cp;
  Acl.topRightCorner(np, nc) = loop.Bp * c.Cc;
  Acl.bottomLeftCorner(nc, np) = (c.By + c.Bv * c.Dy) * loop.Cp;
  Acl.bottomRightCorner(nc, nc) = c.Ac + c.Bv * c.Cc;
  // Balanced (DGEEV): the ESO and controller states of a fast loop span many
  // decades, and an unbalanced Schur form loses digits on them.
  a.closed_loop_poles = lti::Eigenvalues(Acl);
  a.max_pole_modulus = a.closed_loop_poles.size() ? a.closed_loop_poles.cwiseAbs().maxCoeff() : 0.0;
  a.stable = a.max_pole_modulus < 1.0 - options.stability_tolerance;

  a.nyquist_rad_s = std::numbers::pi / loop.T;
  const int n = std::max(16, options.frequency_points);
  const double w_lo = options.lowest_frequency_fraction * a.nyquist_rad_s;
  std::vector<double> w(n);
  std::vector<std::complex<double>> L(n);
  for (int i = 0; i < n; ++i) {
    w[i] = (i == n - 1) ? a.nyquist_rad_s
                        : w_lo * std::pow(a.nyquist_rad_s / w_lo, static_cast<double>(i) / (n - 1));
    L[i] = loop.Gain(w[i]);
  }

  a.phase_margin_deg = kInf;
  a.gain_crossover_rad_s = kNaN;
  a.gain_margin_db = kInf;
  a.phase_crossover_rad_s = kNaN;
  a.lower_gain_margin_db = -kInf;
  a.lower_phase_crossover_rad_s = kNaN;
  auto log_mag = [&](double x) { return std::log(std::abs(loop.Gain(x))); };
  auto imag = [&](double x) { return loop.Gain(x).imag(); };
  auto phase_crossover = [&](double wc) {
    const std::complex<double> l = loop.Gain(wc);
    if (l.real() >= 0.0) return;
    const double gm_db = -20.0 * std::log10(std::abs(l));
    a.phase_crossovers.push_back({wc, gm_db});
    if (gm_db > 0.0) {
      if (gm_db < a.gain_margin_db) {
        a.gain_margin_db = gm_db;
        a.phase_crossover_rad_s = wc;
      }
    } else if (gm_db > a.lower_gain_margin_db) {
      a.lower_gain_margin_db = gm_db;
      a.lower_phase_crossover_rad_s = wc;
    }
  };
  for (int i = 1; i < n; ++i) {
    const double m0 = std::abs(L[i - 1]) - 1.0, m1 = std::abs(L[i]) - 1.0;
    if ((m0 < 0.0) != (m1 < 0.0)) {
      const double wc = Bisect(log_mag, w[i - 1], w[i]);
      const double pm = WrapDegrees(180.0 + std::arg(loop.Gain(wc)) * 180.0 / std::numbers::pi);
      a.gain_crossovers.push_back({wc, pm, kNaN});
      if (pm < a.phase_margin_deg) {
        a.phase_margin_deg = pm;
        a.gain_crossover_rad_s = wc;
      }
    }
    // A sign change of Im L with Re L < 0 on either side is a crossing of the
    // negative real axis (a change through Re L > 0 is not a phase crossover).
    if ((L[i - 1].imag() < 0.0) != (L[i].imag() < 0.0) && i != n - 1 &&
        (L[i - 1].real() < 0.0 || L[i].real() < 0.0)) {
      phase_crossover(Bisect(imag, w[i - 1], w[i]));
    }
  }
  // At the Nyquist frequency z = -1 and L is real.
  phase_crossover(a.nyquist_rad_s);

  // The delay margin: the phase lag w tau of a delay tau turns the Nyquist
  // curve at each crossover; the first to reach -180 deg sets it.
  a.delay_margin_s = a.stable ? kInf : kNaN;
  a.delay_margin_rad_s = kNaN;
  for (GainCrossover& c : a.gain_crossovers) {
    if (!a.stable) break;
    const double lag_deg = c.phase_margin_deg >= 0.0 ? c.phase_margin_deg : c.phase_margin_deg + 360.0;
    c.delay_margin_s = lag_deg * std::numbers::pi / 180.0 / c.w_rad_s;
    if (c.delay_margin_s < a.delay_margin_s) {
      a.delay_margin_s = c.delay_margin_s;
      a.delay_margin_rad_s = c.w_rad_s;
    }
  }

  std::vector<double> distance(n), disk(n);
  auto disk_alpha = [](std::complex<double> l) { return 2.0 * std::abs(1.0 + l) / std::abs(1.0 - l); };
  for (int i = 0; i < n; ++i) {
    distance[i] = std::abs(1.0 + L[i]);
    disk[i] = disk_alpha(L[i]);
  }
  const auto [w_modulus, modulus] = RefinedMinimum([&](double x) { return std::abs(1.0 + loop.Gain(x)); }, w, distance);
  a.modulus_margin = modulus;
  a.modulus_margin_rad_s = w_modulus;
  if (a.stable) {
    const auto [w_disk, alpha] = RefinedMinimum([&](double x) { return disk_alpha(loop.Gain(x)); }, w, disk);
    a.disk_margin = alpha;
    a.disk_margin_rad_s = w_disk;
    a.disk_gain_margin_lower_db = alpha >= 2.0 ? -kInf : 20.0 * std::log10((2.0 - alpha) / (2.0 + alpha));
    a.disk_gain_margin_upper_db = alpha >= 2.0 ? kInf : 20.0 * std::log10((2.0 + alpha) / (2.0 - alpha));
    a.disk_phase_margin_deg = 2.0 * std::atan(0.5 * alpha) * 180.0 / std::numbers::pi;
  } else {
    a.disk_margin = a.disk_margin_rad_s = a.disk_gain_margin_lower_db = a.disk_gain_margin_upper_db =
        a.disk_phase_margin_deg = kNaN;
  }

  // The plots' frequency response: every k-th grid point and the last.
  const int kept = std::clamp(options.response_points, 2, n);
  for (int j = 0; j < kept; ++j) {
    const int i = static_cast<int>(std::lround(static_cast<double>(j) * (n - 1) / (kept - 1)));
    a.response_w_rad_s.push_back(w[i]);
    a.response_loop.push_back(L[i]);
  }
  return a;
}

}  // namespace qlcc::verify
