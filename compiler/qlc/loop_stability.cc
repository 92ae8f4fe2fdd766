#include "compiler/qlc/loop_stability.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace qlcc::qlc {
namespace {

using Complex = std::complex<double>;

// c(s) = den(s) + g num(s), both padded to the same length.
lti::Polynomial Combine(const lti::Polynomial& den, const lti::Polynomial& num, double g) {
  return lti::PolyAdd(den, lti::PolyScale(num, g));
}

lti::Polynomial Derivative(const lti::Polynomial& p) {
  const int n = static_cast<int>(p.size()) - 1;
  if (n <= 0) return lti::Polynomial::Zero(1);
  lti::Polynomial d(n);
  for (int i = 0; i < n; ++i) d(i) = p(i) * (n - i);
  return d;
}

// Real and imaginary parts of p(j w) as polynomials in w (descending).
void SplitOnAxis(const lti::Polynomial& p, lti::Polynomial* re, lti::Polynomial* im) {
  const int n = static_cast<int>(p.size()) - 1;
  *re = lti::Polynomial::Zero(n + 1);
  *im = lti::Polynomial::Zero(n + 1);
  for (int k = 0; k <= n; ++k) {  // term c[n-k] (j w)^k
    const double c = p(n - k);
    const double sign = (k % 4 == 0 || k % 4 == 1) ? 1.0 : -1.0;
    (k % 2 == 0 ? *re : *im)(n - k) = sign * c;
  }
}

}  // namespace

double MaxRealPart(const lti::Polynomial& den, const lti::Polynomial& num, double g) {
  const Eigen::VectorXcd r = lti::PolyRoots(Combine(den, num, g));
  double m = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < r.size(); ++i) m = std::max(m, r(i).real());
  return m;
}

GainStability AnalyzeGainStability(const lti::Polynomial& den, const lti::Polynomial& num,
                                   double gain_max) {
  GainStability out;
  lti::Polynomial dr, di, nr, ni;
  SplitOnAxis(den, &dr, &di);
  SplitOnAxis(num, &nr, &ni);
  const lti::Polynomial h =
      lti::PolyTrim(lti::PolyAdd(lti::PolyMultiply(di, nr), lti::PolyScale(lti::PolyMultiply(dr, ni), -1.0)));
  std::vector<double> omegas = {0.0};
  if (!lti::PolyIsZero(h)) {
    const Eigen::VectorXcd w = lti::PolyRoots(h);
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      if (w(i).real() > 0.0 && std::abs(w(i).imag()) <= 1e-6 * std::abs(w(i))) omegas.push_back(w(i).real());
    }
  }
  const lti::Polynomial dden = Derivative(den), dnum = Derivative(num);
  std::vector<double> critical;
  for (double w : omegas) {
    const Complex s(0.0, w);
    const Complex nv = lti::PolyEvaluate(num, s);
    if (std::norm(nv) == 0.0) continue;  // a fixed root of den on the axis: no crossing gain
    double g = -(lti::PolyEvaluate(den, s) * std::conj(nv)).real() / std::norm(nv);
    if (w > 0.0) {
      // Newton on F(w, g) = den(jw) + g num(jw) = 0 (two real equations).
      for (int it = 0; it < 4; ++it) {
        const Complex sj(0.0, w);
        const Complex F = lti::PolyEvaluate(den, sj) + g * lti::PolyEvaluate(num, sj);
        const Complex Fw = Complex(0.0, 1.0) * (lti::PolyEvaluate(dden, sj) + g * lti::PolyEvaluate(dnum, sj));
        const Complex Fg = lti::PolyEvaluate(num, sj);
        const double det = Fw.real() * Fg.imag() - Fw.imag() * Fg.real();
        if (det == 0.0) break;
        const double dw = (F.real() * Fg.imag() - F.imag() * Fg.real()) / det;
        const double dg = (Fw.real() * F.imag() - Fw.imag() * F.real()) / det;
        w -= dw;
        g -= dg;
      }
    }
    if (std::isfinite(g) && g > 0.0 && g < gain_max) critical.push_back(g);
  }
  std::sort(critical.begin(), critical.end());
  // Merge numerically identical crossings (a pair of roots crossing together).
  for (double g : critical) {
    if (out.critical_gains.empty() || g - out.critical_gains.back() > 1e-10 * g) out.critical_gains.push_back(g);
  }
  std::vector<double> edges = {0.0};
  edges.insert(edges.end(), out.critical_gains.begin(), out.critical_gains.end());
  edges.push_back(gain_max);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double mid = 0.5 * (edges[i] + edges[i + 1]);
    if (MaxRealPart(den, num, mid) < 0.0) {
      if (!out.stable_intervals.empty() && out.stable_intervals.back().upper == edges[i]) {
        // Stable on both sides: a touch of the axis, not a crossing.
        out.stable_intervals.back().upper = edges[i + 1];
        std::erase(out.critical_gains, edges[i]);
      } else {
        out.stable_intervals.push_back({edges[i], edges[i + 1]});
      }
    }
  }
  return out;
}

}  // namespace qlcc::qlc
