#include "compiler/verify/sampled_loop_analysis.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/discretize.h"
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
  a.closed_loop_poles = lti::SchurEigenvalues(Acl);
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
  a.modulus_margin = kInf;
  auto log_mag = [&](double x) { return std::log(std::abs(loop.Gain(x))); };
  auto imag = [&](double x) { return loop.Gain(x).imag(); };
  auto phase_crossover = [&](double wc) {
    const std::complex<double> l = loop.Gain(wc);
    if (l.real() >= 0.0) return;
    const double gm_db = -20.0 * std::log10(std::abs(l));
    if (gm_db > 0.0) {
      if (gm_db < a.gain_margin_db) {
        a.gain_margin_db = gm_db;
        a.phase_crossover_rad_s = wc;
      }
    } else if (gm_db > a.lower_gain_margin_db) {
      a.lower_gain_margin_db = gm_db;
    }
  };
  for (int i = 0; i < n; ++i) {
    a.modulus_margin = std::min(a.modulus_margin, std::abs(1.0 + L[i]));
    if (i == 0) continue;
    const double m0 = std::abs(L[i - 1]) - 1.0, m1 = std::abs(L[i]) - 1.0;
    if ((m0 < 0.0) != (m1 < 0.0)) {
      const double wc = Bisect(log_mag, w[i - 1], w[i]);
      const double pm = WrapDegrees(180.0 + std::arg(loop.Gain(wc)) * 180.0 / std::numbers::pi);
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
  return a;
}

}  // namespace qlcc::verify
