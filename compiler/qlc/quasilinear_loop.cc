#include "compiler/qlc/quasilinear_loop.h"

#include <cmath>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "compiler/lti/lyapunov.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/coloring_filter.h"

namespace qlcc::qlc {
namespace {

void CheckSignal(const RandomSignal& s, const char* what) {
  if (!std::isfinite(s.sigma) || !(s.sigma > 0.0)) {
    throw NumericalError(
        fmt::format("quasilinear loop: the {} standard deviation must be positive, got {}", what, s.sigma),
        "a random signal with sigma = 0 has no quasilinear gain; drop it or give sigma > 0");
  }
  if (!std::isfinite(s.bandwidth) || !(s.bandwidth > 0.0)) {
    throw NumericalError(
        fmt::format("quasilinear loop: the {} bandwidth must be positive, got {} rad/s", what, s.bandwidth),
        "give the random signal a positive bandwidth in rad/s");
  }
  if (!std::isfinite(s.mean)) {
    throw NumericalError(fmt::format("quasilinear loop: the {} mean is not finite", what));
  }
}

// A X + X A' + Q = 0 for small n through its symmetric Kronecker form: the
// n(n+1)/2 unknowns X_ij (i <= j) from one LU factorization, which the
// derivative's equation (same A, another Q) reuses. For the loops here
// (n <= ~12) this is several times faster than a Schur-based solver called
// twice, and as accurate (partial pivoting on a well-scaled operator: the
// blocks are balanced realizations).
class SmallLyapunovSolver {
 public:
  explicit SmallLyapunovSolver(const Eigen::MatrixXd& A) : n_(static_cast<int>(A.rows())) {
    const int m = n_ * (n_ + 1) / 2;
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m);
    for (int k = 0; k < n_; ++k) {
      for (int l = k; l < n_; ++l) {
        const int row = Index(k, l);
        for (int j = 0; j < n_; ++j) {
          L(row, Index(j, l)) += A(k, j);  // (A X)_kl
          L(row, Index(k, j)) += A(l, j);  // (X A')_kl
        }
      }
    }
    lu_.compute(L);
  }
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& Q) const {
    const int m = n_ * (n_ + 1) / 2;
    Eigen::VectorXd rhs(m);
    for (int k = 0; k < n_; ++k)
      for (int l = k; l < n_; ++l) rhs(Index(k, l)) = -0.5 * (Q(k, l) + Q(l, k));
    const Eigen::VectorXd x = lu_.solve(rhs);
    Eigen::MatrixXd X(n_, n_);
    for (int k = 0; k < n_; ++k)
      for (int l = k; l < n_; ++l) X(k, l) = X(l, k) = x(Index(k, l));
    return X;
  }
  // Reciprocal condition estimate of the Kronecker operator.
  double rcond() const { return lu_.rcond(); }

 private:
  int Index(int i, int j) const {
    if (i > j) std::swap(i, j);
    return i * n_ - i * (i - 1) / 2 + (j - i);
  }
  int n_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

constexpr int kSmallLyapunovOrder = 12;

}  // namespace

QuasilinearLoop BuildQuasilinearLoop(const lti::TransferFunction& plant,
                                     const lti::TransferFunction& controller,
                                     const std::optional<RandomSignal>& reference,
                                     const std::optional<RandomSignal>& disturbance) {
  if (!reference && !disturbance) {
    throw NumericalError("quasilinear loop: neither a random reference nor a random disturbance is given",
                         "the quasilinear gain is defined by the variance of u; give a random input");
  }
  if (reference) CheckSignal(*reference, "reference");
  if (disturbance) CheckSignal(*disturbance, "disturbance");
  if (!lti::IsStrictlyProper(plant)) {
    throw NumericalError(fmt::format("quasilinear loop: the plant {} is not strictly proper", lti::ToString(plant)),
                         "the analysis needs a strictly proper plant (no direct feedthrough)");
  }
  if (!lti::IsProper(controller)) {
    throw NumericalError(
        fmt::format("quasilinear loop: the controller {} is improper", lti::ToString(controller)),
        "add a roll-off pole to the controller");
  }
  const lti::StateSpace P = lti::ToStateSpace(plant);
  const lti::StateSpace C = lti::ToStateSpace(controller);
  const int nr = reference ? 3 : 0, nd = disturbance ? 3 : 0;
  const int nc = C.order(), np = P.order();
  const int n = nr + nd + nc + np;
  const int ir = 0, id = nr, ic = nr + nd, ip = nr + nd + nc;

  QuasilinearLoop loop;
  loop.reference = reference;
  loop.disturbance = disturbance;
  loop.A0 = Eigen::MatrixXd::Zero(n, n);
  loop.b = Eigen::VectorXd::Zero(n);
  loop.c_u = Eigen::RowVectorXd::Zero(n);
  loop.c_e = Eigen::RowVectorXd::Zero(n);
  Eigen::MatrixXd Bw = Eigen::MatrixXd::Zero(n, (nr ? 1 : 0) + (nd ? 1 : 0));

  // e = sigma_r C_Fr x_Fr - C_P x_P
  loop.c_e.segment(ip, np) = -P.C.row(0);
  if (reference) {
    const lti::StateSpace F = ColoringFilterStateSpace(reference->bandwidth);
    loop.A0.block(ir, ir, 3, 3) = F.A;
    Bw.block(ir, 0, 3, 1) = F.B;
    loop.c_e.segment(ir, 3) = reference->sigma * F.C.row(0);
  }
  // u = C_C x_C + D_C e
  const double Dc = C.D(0, 0);
  loop.c_u = Dc * loop.c_e;
  if (nc) loop.c_u.segment(ic, nc) += C.C.row(0);
  // x_C' = A_C x_C + B_C e
  if (nc) {
    loop.A0.block(ic, 0, nc, n) = C.B.col(0) * loop.c_e;
    loop.A0.block(ic, ic, nc, nc) += C.A;
  }
  // x_P' = A_P x_P + B_P (g u + sigma_d C_Fd x_Fd)
  loop.A0.block(ip, ip, np, np) = P.A;
  loop.b.segment(ip, np) = P.B.col(0);
  if (disturbance) {
    const lti::StateSpace F = ColoringFilterStateSpace(disturbance->bandwidth);
    loop.A0.block(id, id, 3, 3) = F.A;
    Bw.block(id, nr ? 1 : 0, 3, 1) = F.B;
    loop.A0.block(ip, id, np, 3) = disturbance->sigma * P.B.col(0) * F.C.row(0);
  }
  loop.BBt = Bw * Bw.transpose();
  loop.char_den = lti::PolyMultiply(controller.den, plant.den);
  loop.char_num = lti::PolyMultiply(controller.num, plant.num);
  loop.plant_dc = lti::ComputeDcGain(plant);
  loop.controller_dc = lti::ComputeDcGain(controller);
  return loop;
}

LoopVariance EvaluateLoopVariance(const QuasilinearLoop& loop, double gain, bool with_derivative) {
  const Eigen::MatrixXd A = loop.A0 + gain * loop.b * loop.c_u;
  std::optional<SmallLyapunovSolver> small;
  if (loop.order() <= kSmallLyapunovOrder) {
    small.emplace(A);
    // A singular operator means a pole pair with lambda_i + lambda_j = 0.
    if (!(small->rcond() > 0.0)) {
      throw NumericalError(
          fmt::format("quasilinear loop: the Lyapunov equation at gain {} is singular (a closed-loop pole "
                      "on or mirrored across the imaginary axis)",
                      gain),
          "the loop is marginally stable at this gain");
    }
  }
  auto solve = [&](const Eigen::MatrixXd& Q) {
    return small ? small->Solve(Q) : lti::SolveContinuousLyapunov(A, Q);
  };
  const Eigen::MatrixXd P = solve(loop.BBt);
  LoopVariance v;
  const Eigen::VectorXd Pcu = P * loop.c_u.transpose();
  const double su2 = loop.c_u.dot(Pcu);
  const double se2 = loop.c_e * P * loop.c_e.transpose();
  if (!(su2 > 0.0) || !(se2 >= 0.0) || !std::isfinite(su2)) {
    throw NumericalError(
        fmt::format("quasilinear loop: the variance of u at gain {} is {} (not positive)", gain, su2),
        "the loop is (nearly) unstable or u does not depend on the random input");
  }
  v.sigma_u = std::sqrt(su2);
  v.sigma_e = std::sqrt(se2);
  if (with_derivative) {
    const Eigen::MatrixXd bPcu = loop.b * Pcu.transpose();  // b c_u P
    const Eigen::MatrixXd dP = solve(bPcu + bPcu.transpose());
    v.dsigma_u_dgain = (loop.c_u * dP * loop.c_u.transpose())(0, 0) / (2.0 * v.sigma_u);
  }
  return v;
}

}  // namespace qlcc::qlc
