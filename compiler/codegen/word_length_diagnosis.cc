#include "compiler/codegen/word_length_diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace qlcc::codegen {
namespace {

// sum_k |c A^k b| for a stable A, until the state is negligible (+inf when
// the sum overflows, or has not converged after kMaxSteps).
double OutputPeakGain(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::RowVectorXd& c) {
  Eigen::VectorXd x = b;
  Eigen::VectorXd next(x.size());
  double sum = 0.0;
  constexpr int kMaxSteps = 1000000;
  for (int k = 0; k < kMaxSteps; ++k) {
    const double h = std::abs(c.dot(x));
    sum += h;
    if (!std::isfinite(sum) || x.norm() > 1e150) return std::numeric_limits<double>::infinity();
    if (k > 100 && x.norm() <= 1e-14 * (b.norm() + 1e-300)) break;
    next.noalias() = A * x;
    x.swap(next);
    if (k == kMaxSteps - 1) return std::numeric_limits<double>::infinity();
  }
  return sum;
}

}  // namespace

WordLengthDiagnosis DiagnoseWordLength(const DiscretePlant& p, const DiscreteController& c,
                                       const FixedPointRealization& fixed, double needed) {
  const Eigen::Index np = p.A.rows();
  const Eigen::Index nc = c.order();
  const Eigen::MatrixXd A = ClosedLoopMatrix(p, c);
  Eigen::RowVectorXd out = Eigen::RowVectorXd::Zero(np + nc);
  out.head(np) = p.C;

  // A loop at or beyond the unit circle has no finite l1 gain.
  const bool stable = ClosedLoopSpectralRadius(p, c) < 1.0 - 1e-9;
  WordLengthDiagnosis d;
  d.needed = needed;
  d.word_bits = fixed.word_bits;
  auto add = [&](const std::string& name, int frac_bits, const Eigen::VectorXd& injection) {
    SignalResolution s;
    s.signal = name;
    s.lsb = std::ldexp(1.0, -frac_bits);
    s.gain_to_y = stable ? OutputPeakGain(A, injection, out) : std::numeric_limits<double>::infinity();
    s.y_bound = s.gain_to_y * s.lsb / 2.0;
    if (needed > 0.0 && s.y_bound > needed)
      s.extra_bits = std::isfinite(s.y_bound) ? static_cast<int>(std::ceil(std::log2(s.y_bound / needed))) : 99;
    d.signals.push_back(s);
  };
  // The measurement: y + e enters u through Dy and the states through By.
  Eigen::VectorXd b(np + nc);
  b.head(np) = p.B * c.Dy;
  b.tail(nc) = c.By + c.Bv * c.Dy;
  add("y", fixed.y.frac_bits, b);
  b.head(np) = p.B * c.Dr;
  b.tail(nc) = c.Br + c.Bv * c.Dr;
  add("r", fixed.r.frac_bits, b);
  b.head(np) = p.B;
  b.tail(nc) = c.Bv;
  add("u", fixed.u.frac_bits, b);
  for (Eigen::Index i = 0; i < nc && i < static_cast<Eigen::Index>(fixed.states.size()); ++i) {
    b.setZero();
    b(np + i) = 1.0;
    add(fixed.states[static_cast<std::size_t>(i)].name, fixed.states[static_cast<std::size_t>(i)].frac_bits, b);
  }
  std::stable_sort(d.signals.begin(), d.signals.end(),
                   [](const SignalResolution& a, const SignalResolution& b) { return a.y_bound > b.y_bound; });
  d.needed_word_bits = d.word_bits + (d.signals.empty() ? 0 : d.signals.front().extra_bits);
  return d;
}

}  // namespace qlcc::codegen
