#include "compiler/design/tf_realization.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <cmath>
#include <complex>
#include <numbers>

#include <fmt/format.h>

#include "compiler/design/integrator_rest_state.h"
#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/pole_placement.h"
#include "compiler/lti/polynomial.h"

namespace qlcc::design {
namespace {

using Complex = std::complex<double>;

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return Eigen::VectorXcd(0);
  return lti::Eigenvalues(A);
}

double MaxModulus(const Eigen::VectorXcd& v) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) m = std::max(m, std::abs(v(i)));
  return m;
}

// A proper SISO transfer function as a state-space model; a constant has no
// state (lti::ToStateSpace is used for order >= 1).
lti::StateSpace Realize(const lti::TransferFunction& g, const char* what) {
  if (!lti::IsProper(g)) {
    throw NumericalError(fmt::format("the {} {} is improper", what, lti::ToString(g)),
                         "add far poles so that deg(num) <= deg(den)");
  }
  if (lti::PolyDegree(g.den) == 0) {
    lti::StateSpace s;
    s.A = Eigen::MatrixXd(0, 0);
    s.B = Eigen::MatrixXd(0, 1);
    s.C = Eigen::MatrixXd(1, 0);
    s.D = Eigen::MatrixXd::Constant(1, 1, g.num(0) / g.den(0));
    return s;
  }
  return lti::ToStateSpace(g);
}

// One numerator or denominator factor of degree 1 or 2 in z^-1, as
// coefficients [1, c1, c2] (or [0, 1, c] for a delay times a real root).
using Factor = std::vector<double>;  // ascending powers of z^-1

Factor Multiply(const Factor& a, const Factor& b) {
  Factor r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

// Root groups: a conjugate pair (kept together) or up to two real roots.
struct RootGroup {
  std::vector<Complex> roots;  // 1 or 2
  double modulus = 0.0;        // largest |root|
  Factor factor() const {
    if (roots.size() == 1) return {1.0, -roots[0].real()};
    const Complex s = roots[0] + roots[1], p = roots[0] * roots[1];
    return {1.0, -s.real(), p.real()};
  }
};

std::vector<RootGroup> GroupRoots(const Eigen::VectorXcd& roots, const char* what) {
  const double tol = 1e-8;
  std::vector<Complex> reals;
  std::vector<RootGroup> groups;
  std::vector<bool> used(roots.size(), false);
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    if (used[i]) continue;
    const Complex r = roots(i);
    if (std::abs(r.imag()) <= tol * std::max(1.0, std::abs(r))) {
      reals.push_back(Complex(r.real(), 0.0));
      used[i] = true;
      continue;
    }
    // Its conjugate: the nearest unused root to conj(r).
    Eigen::Index best = -1;
    double best_d = 0.0;
    for (Eigen::Index j = 0; j < roots.size(); ++j) {
      if (j == i || used[j]) continue;
      const double d = std::abs(roots(j) - std::conj(r));
      if (best < 0 || d < best_d) best = j, best_d = d;
    }
    if (best < 0 || best_d > 1e-6 * std::max(1.0, std::abs(r))) {
      throw NumericalError(fmt::format("second-order sections: the {} {}{:+}j has no conjugate", what,
                                       r.real(), r.imag()));
    }
    used[i] = used[best] = true;
    groups.push_back({{r, std::conj(r)}, std::abs(r)});
  }
  std::sort(reals.begin(), reals.end(),
            [](const Complex& a, const Complex& b) { return std::abs(a) > std::abs(b); });
  for (size_t i = 0; i < reals.size(); i += 2) {
    RootGroup g;
    g.roots.push_back(reals[i]);
    if (i + 1 < reals.size()) g.roots.push_back(reals[i + 1]);
    g.modulus = std::abs(reals[i]);
    groups.push_back(g);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const RootGroup& a, const RootGroup& b) { return a.modulus > b.modulus; });
  return groups;
}

double GroupDistance(const RootGroup& a, const RootGroup& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const Complex& x : a.roots)
    for (const Complex& y : b.roots) d = std::min(d, std::abs(x - y));
  return d;
}

}  // namespace

lti::DiscreteStateSpace DiscretizeTustinPrewarped(const lti::StateSpace& sys, double sample_time,
                                                  double prewarp_frequency) {
  const double T = sample_time;
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw NumericalError(fmt::format("Tustin: the sample time must be positive, got {}", T));
  }
  const double wp = prewarp_frequency;
  if (!(wp >= 0.0) || !(wp * T < std::numbers::pi)) {
    throw NumericalError(
        fmt::format("Tustin: the prewarping frequency {} rad/s is not below the Nyquist frequency "
                    "{} rad/s",
                    wp, std::numbers::pi / T),
        "shorten the sample time");
  }
  const double c = wp > 0.0 ? wp / std::tan(0.5 * wp * T) : 2.0 / T;
  const int n = sys.order();
  lti::DiscreteStateSpace d;
  d.sample_time = T;
  if (n == 0) {
    d.A = sys.A;
    d.B = sys.B;
    d.C = sys.C;
    d.D = sys.D;
    return d;
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd shifted = c * I - sys.A;
  if (!(std::abs(lti::LuDeterminant(shifted)) > 0.0)) {
    throw NumericalError(fmt::format("Tustin: the model has an eigenvalue at s = {} (cI - A singular)", c),
                         "change the sample time slightly");
  }
  const Eigen::MatrixXd R = lti::LuInverse(shifted);
  const double root = std::sqrt(2.0 * c);
  d.A = R * (c * I + sys.A);
  d.B = root * R * sys.B;
  d.C = root * sys.C * R;
  d.D = sys.D + sys.C * R * sys.B;
  return d;
}

double GainCrossoverFrequency(const lti::TransferFunction& plant,
                              const lti::TransferFunction& controller, double w_min, double w_max) {
  assert(w_min > 0.0 && w_max > w_min);
  auto mag = [&](double w) {
    const Complex s(0.0, w);
    return std::abs(lti::Evaluate(controller, s) * lti::Evaluate(plant, s));
  };
  const int points = 2000;
  const double ratio = std::log(w_max / w_min);
  double prev_w = w_max, prev = mag(w_max);
  if (prev > 1.0) return w_max;
  for (int i = points - 1; i >= 0; --i) {
    const double w = w_min * std::exp(ratio * i / (points - 1));
    const double m = mag(w);
    if (m >= 1.0 && prev < 1.0) {
      double lo = w, hi = prev_w;  // |L(lo)| >= 1 > |L(hi)|
      for (int k = 0; k < 100 && hi - lo > 1e-13 * hi; ++k) {
        const double mid = std::sqrt(lo * hi);
        (mag(mid) >= 1.0 ? lo : hi) = mid;
      }
      return std::sqrt(lo * hi);
    }
    prev_w = w;
    prev = m;
  }
  return 0.0;
}

TfRealization RealizeTfController(const lti::TransferFunction& controller,
                                  const lti::TransferFunction& prefilter, double sample_time,
                                  const Saturation& limits, const TfRealizationOptions& options) {
  TfRealization out;
  const double T = sample_time;
  const lti::StateSpace cs = Realize(controller, "controller");
  const lti::StateSpace fs = Realize(prefilter, "pre-filter");
  out.prewarp_frequency = options.prewarp_frequency;
  out.controller_method = options.prewarp_frequency > 0.0 ? "tustin-prewarped" : "tustin";
  out.controller_z = DiscretizeTustinPrewarped(cs, T, options.prewarp_frequency);
  if (fs.order() > 0) {
    if (!lti::IsHurwitz(fs.A)) {
      throw NumericalError(fmt::format("the pre-filter {} is unstable", lti::ToString(prefilter)));
    }
    out.prefilter_z = lti::DiscretizeZoh(fs, T);
  } else {
    out.prefilter_z = {fs.A, fs.B, fs.C, fs.D, T};
  }
  const lti::DiscreteStateSpace& k = out.controller_z;
  const lti::DiscreteStateSpace& f = out.prefilter_z;
  const int nf = f.order(), nk = k.order(), n = nf + nk;
  const double Dk = k.D(0, 0), Df = f.D(0, 0);
  out.controller_poles_z = Eigenvalues(k.A);

  // Anti-windup gain L.
  Eigen::VectorXd L = Eigen::VectorXd::Zero(nk);
  const bool winds_up = nk > 0 && MaxModulus(out.controller_poles_z) >= 1.0 - 1e-9;
  if (options.anti_windup && winds_up) {
    bool done = false;
    if (std::abs(Dk) > 1e-12 * std::max(1.0, k.B.norm() * k.C.norm())) {
      const Eigen::VectorXd hanus = k.B.col(0) / Dk;
      const Eigen::VectorXcd zeros = Eigenvalues(k.A - hanus * k.C);
      if (MaxModulus(zeros) < options.anti_windup_max_modulus) {
        L = hanus;
        out.anti_windup = "self-conditioned";
        out.anti_windup_poles_z = zeros;
        done = true;
      }
    }
    if (!done) {
      double w = options.anti_windup_frequency > 0.0 ? options.anti_windup_frequency
                                                     : options.prewarp_frequency;
      if (!(w > 0.0)) w = 0.1 / T;
      const Eigen::VectorXcd target = Eigen::VectorXcd::Constant(nk, std::exp(-w * T));
      // Observer-form placement by duality: eig(Ak - L Ck) = target.
      const Eigen::MatrixXd Lt = lti::PlacePoles(k.A.transpose(), k.C.transpose(), target);
      L = Lt.transpose().col(0);
      out.anti_windup = "back-calculation";
      out.anti_windup_poles_z = Eigenvalues(k.A - L * k.C);
    }
  }
  out.anti_windup_gain = L;

  DiscreteController& c = out.controller;
  c.architecture = Architecture::kTf;
  c.sample_time = T;
  c.limits = limits;
  c.Ac = Eigen::MatrixXd::Zero(n, n);
  c.Br = Eigen::VectorXd::Zero(n);
  c.By = Eigen::VectorXd::Zero(n);
  c.Bv = Eigen::VectorXd::Zero(n);
  c.Cc = Eigen::RowVectorXd::Zero(n);
  // u = [Dk Cf, Ck] x + Dk Df r - Dk y
  c.Cc.head(nf) = Dk * f.C.row(0);
  c.Cc.tail(nk) = k.C.row(0);
  c.Dr = Dk * Df;
  c.Dy = -Dk;
  // x_f+ = Af x_f + Bf r
  c.Ac.topLeftCorner(nf, nf) = f.A;
  c.Br.head(nf) = f.B.col(0);
  // x_c+ = Bk Cf x_f + Ak x_c + Bk Df r - Bk y + L (v - u)
  c.Ac.block(nf, 0, nk, nf) = k.B.col(0) * f.C.row(0);
  c.Ac.bottomRightCorner(nk, nk) = k.A;
  c.Br.tail(nk) = k.B.col(0) * Df;
  c.By.tail(nk) = -k.B.col(0);
  if (nk > 0) {
    c.Ac.bottomRows(nk) -= L * c.Cc;
    c.Br.tail(nk) -= L * c.Dr;
    c.By.tail(nk) -= L * c.Dy;
    c.Bv.tail(nk) = L;
  }
  // At rest with r = y0: the pre-filter holds its steady state for y0; the
  // controller (e = 0) holds the plant's rest input y0 / P(0) along its
  // integrator (the null vector of I - A_k, x = A_k x, C_k x = u), or sits at
  // zero when it has none.
  c.init_per_y = Eigen::VectorXd::Zero(n);
  if (nf > 0) {
    c.init_per_y.head(nf) =
        lti::LuSolve(Eigen::MatrixXd(Eigen::MatrixXd::Identity(nf, nf) - f.A), Eigen::VectorXd(f.B.col(0)));
  }
  if (nk > 0) c.init_per_y.tail(nk) = IntegratorRestState(k.A, k.C.row(0), options.rest_u_per_y);
  for (int i = 0; i < nf; ++i) c.state_names.push_back(fmt::format("prefilter_{}", i));
  for (int i = 0; i < nk; ++i) c.state_names.push_back(fmt::format("controller_{}", i));
  return out;
}

// ---------------------------------------------------------------------------
// Second-order sections.

SosCascade ToSecondOrderSections(const lti::DiscreteStateSpace& sys) {
  SosCascade sos;
  const int n = sys.order();
  if (n == 0) {
    sos.gain = sys.D(0, 0);
    return sos;
  }
  const lti::TransferFunction h =
      lti::ToTransferFunction(lti::StateSpace{sys.A, sys.B, sys.C, sys.D});
  const int m = lti::PolyDegree(h.num);
  if (lti::PolyIsZero(h.num)) {
    sos.gain = 0.0;
    return sos;
  }
  // H = (num_0 / den_0) z^(m - n) prod (1 - z_i z^-1) / prod (1 - p_i z^-1).
  sos.gain = h.num(0) / h.den(0);
  std::vector<RootGroup> poles = GroupRoots(lti::PolyRoots(h.den), "pole");
  std::vector<RootGroup> zeros =
      m > 0 ? GroupRoots(lti::PolyRoots(h.num), "zero") : std::vector<RootGroup>{};
  int delays = lti::PolyDegree(h.den) - m;  // the relative degree in z
  std::vector<bool> zero_used(zeros.size(), false);
  for (const RootGroup& pg : poles) {
    // The nearest unused zero group (pole/zero pairing keeps the sections'
    // gains moderate).
    int best = -1;
    double best_d = 0.0;
    for (size_t j = 0; j < zeros.size(); ++j) {
      if (zero_used[j]) continue;
      const double d = GroupDistance(pg, zeros[j]);
      if (best < 0 || d < best_d) best = static_cast<int>(j), best_d = d;
    }
    Factor num{1.0};
    int num_degree = 0;
    if (best >= 0) {
      zero_used[best] = true;
      num = zeros[best].factor();
      num_degree = static_cast<int>(zeros[best].roots.size());
    }
    // Delays fill the section's numerator up to the degree of its denominator.
    while (num_degree < static_cast<int>(pg.roots.size()) && delays > 0) {
      num = Multiply(num, {0.0, 1.0});
      ++num_degree;
      --delays;
    }
    const Factor den = pg.factor();
    SecondOrderSection s;
    s.b0 = num.size() > 0 ? num[0] : 0.0;
    s.b1 = num.size() > 1 ? num[1] : 0.0;
    s.b2 = num.size() > 2 ? num[2] : 0.0;
    s.a1 = den.size() > 1 ? den[1] : 0.0;
    s.a2 = den.size() > 2 ? den[2] : 0.0;
    sos.sections.push_back(s);
  }
  // Zero groups and delays left over (more zeros than pole slots can only
  // happen for an improper H, excluded by construction) are invariants.
  for ([[maybe_unused]] bool used : zero_used) assert(used);
  assert(delays == 0);
  return sos;
}

std::complex<double> EvaluateSos(const SosCascade& sos, std::complex<double> z) {
  const Complex zi = 1.0 / z;
  Complex h = sos.gain;
  for (const SecondOrderSection& s : sos.sections) {
    h *= (s.b0 + s.b1 * zi + s.b2 * zi * zi) / (1.0 + s.a1 * zi + s.a2 * zi * zi);
  }
  return h;
}

TfControllerSections SecondOrderSectionsOf(const TfRealization& realization) {
  return {ToSecondOrderSections(realization.controller_z),
          ToSecondOrderSections(realization.prefilter_z)};
}

}  // namespace qlcc::design
