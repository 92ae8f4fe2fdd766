#include "compiler/lti/state_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "compiler/lti/balance_realization.h"
#include "compiler/lti/controllability.h"
#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {
namespace {

void RequireSiso(const StateSpace& sys, const char* what) {
  if (sys.B.cols() != 1 || sys.C.rows() != 1 || sys.D.rows() != 1 || sys.D.cols() != 1) {
    throw std::logic_error(fmt::format("{}: the model must be SISO", what));
  }
}

}  // namespace

StateSpace ToStateSpace(const TransferFunction& g) {
  if (!IsProper(g)) {
    throw NumericalError(
        fmt::format("the transfer function {} is improper (relative degree {}), it has no "
                    "state-space realization",
                    ToString(g), RelativeDegree(g)),
        "add fast poles to make it proper");
  }
  const TransferFunction monic = Normalized(g);
  const int n = PolyDegree(monic.den);
  Polynomial num = Polynomial::Zero(n + 1);
  num.tail(monic.num.size()) = monic.num;
  const Polynomial& a = monic.den;  // a(0) = 1
  StateSpace sys;
  sys.A = Eigen::MatrixXd::Zero(n, n);
  sys.B = Eigen::MatrixXd::Zero(n, 1);
  sys.C = Eigen::MatrixXd::Zero(1, n);
  sys.D = Eigen::MatrixXd::Constant(1, 1, num(0));
  // Observable canonical form: x1' = -a1 x1 + x2 + (b1 - b0 a1) u, ...,
  // y = x1 + b0 u.
  for (int i = 0; i < n; ++i) {
    sys.A(i, 0) = -a(i + 1);
    if (i + 1 < n) sys.A(i, i + 1) = 1.0;
    sys.B(i, 0) = num(i + 1) - num(0) * a(i + 1);
  }
  if (n > 0) sys.C(0, 0) = 1.0;
  // The companion column holds a_1 ... a_n, which for the maglev span 212 to
  // 2e5 and for a Butterworth filter at Omega span Omega to Omega^3: balance.
  return BalanceRealization(sys);
}

TransferFunction ToTransferFunction(const StateSpace& sys) {
  RequireSiso(sys, "ToTransferFunction");
  const StateSpace bal = BalanceRealization(sys);
  const int n = bal.order();
  const double d = bal.D(0, 0);
  const Polynomial den = PolyFromRoots(Eigenvalues(bal.A));
  // Adjugate recursion (Faddeev): adj(sI - A) = sum_{k=1..n} s^{n-k} R_k,
  // R_1 = I, R_{k+1} = A R_k + a_k I; we only need w_k = R_k B.
  Polynomial num = Polynomial::Zero(n + 1);
  num(0) = d;
  Eigen::VectorXd w = bal.B.col(0);
  const double norm_a = n > 0 ? bal.A.lpNorm<Eigen::Infinity>() : 0.0;
  const double norm_b = bal.B.lpNorm<Eigen::Infinity>();
  const double norm_c = bal.C.lpNorm<1>();
  // Bound on the rounding error of each coefficient: the size of the terms
  // that were summed, sum_j |a_j| ||A||^{k-1-j} ||B|| ||C||.
  Eigen::VectorXd error_bound = Eigen::VectorXd::Zero(n + 1);
  double term_size = 0.0;  // sum_j |a_j| ||A||^{k-1-j}
  for (int k = 1; k <= n; ++k) {
    term_size = term_size * norm_a + std::abs(den(k - 1));
    num(k) = bal.C.row(0).dot(w) + d * den(k);
    error_bound(k) = 64.0 * n * std::numeric_limits<double>::epsilon() *
                     (term_size * norm_b * norm_c + std::abs(d * den(k)));
    w = bal.A * w + den(k) * bal.B.col(0);
  }
  // Leading coefficients that are rounding noise would give a wrong relative
  // degree (and spurious huge zeros): zero them.
  for (int k = 0; k <= n && std::abs(num(k)) <= error_bound(k); ++k) num(k) = 0.0;
  return MakeTransferFunction(num, den);
}

Eigen::VectorXcd Poles(const StateSpace& sys) { return Eigenvalues(sys.A); }

bool IsHurwitz(const Eigen::Ref<const Eigen::MatrixXd>& A, double tolerance) {
  const Eigen::VectorXcd lambda = Eigenvalues(A);
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (!(lambda(i).real() < -tolerance)) return false;
  return true;
}

bool IsSchur(const Eigen::Ref<const Eigen::MatrixXd>& A, double tolerance) {
  const Eigen::VectorXcd lambda = Eigenvalues(A);
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (!(std::abs(lambda(i)) < 1.0 - tolerance)) return false;
  return true;
}

StateSpace Series(const StateSpace& a, const StateSpace& b) {
  if (a.C.rows() != b.B.cols()) throw std::logic_error("Series: outputs of a != inputs of b");
  const Eigen::Index na = a.order(), nb = b.order();
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(na + nb, na + nb);
  s.A.topLeftCorner(na, na) = a.A;
  s.A.bottomLeftCorner(nb, na) = b.B * a.C;
  s.A.bottomRightCorner(nb, nb) = b.A;
  s.B.resize(na + nb, a.B.cols());
  s.B.topRows(na) = a.B;
  s.B.bottomRows(nb) = b.B * a.D;
  s.C.resize(b.C.rows(), na + nb);
  s.C.leftCols(na) = b.D * a.C;
  s.C.rightCols(nb) = b.C;
  s.D = b.D * a.D;
  return s;
}

StateSpace Feedback(const StateSpace& g, const StateSpace& h) {
  if (g.C.rows() != h.B.cols() || h.C.rows() != g.B.cols())
    throw std::logic_error("Feedback: dimensions of g and h do not match");
  const Eigen::Index ng = g.order(), nh = h.order();
  const Eigen::Index p = g.C.rows();
  // y = F (Cg xg - Dg Ch xh + Dg u) with F = (I + Dg Dh)^-1.
  const Eigen::MatrixXd loop = Eigen::MatrixXd::Identity(p, p) + g.D * h.D;
  const Eigen::VectorXd sigma = SingularValues(loop);
  if (p > 0 && sigma(p - 1) <= 1e-12 * std::max(1.0, sigma(0))) {
    throw NumericalError("the feedback loop is ill-posed: I + D_g D_h is singular (an algebraic loop)",
                         "make the plant or the feedback path strictly proper");
  }
  const Eigen::MatrixXd F = LuInverse(loop);
  Eigen::MatrixXd y_x(p, ng + nh);
  y_x.leftCols(ng) = F * g.C;
  y_x.rightCols(nh) = -F * g.D * h.C;
  const Eigen::MatrixXd y_u = F * g.D;
  // e = u - Ch xh - Dh y
  Eigen::MatrixXd e_x = -h.D * y_x;
  e_x.rightCols(nh) -= h.C;
  const Eigen::MatrixXd e_u = Eigen::MatrixXd::Identity(g.B.cols(), g.B.cols()) - h.D * y_u;
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(ng + nh, ng + nh);
  s.A.topRows(ng) = g.B * e_x;
  s.A.topLeftCorner(ng, ng) += g.A;
  s.A.bottomRows(nh) = h.B * y_x;
  s.A.bottomRightCorner(nh, nh) += h.A;
  s.B.resize(ng + nh, g.B.cols());
  s.B.topRows(ng) = g.B * e_u;
  s.B.bottomRows(nh) = h.B * y_u;
  s.C = y_x;
  s.D = y_u;
  return s;
}

std::complex<double> Evaluate(const StateSpace& sys, std::complex<double> s) {
  const Eigen::Index n = sys.order();
  std::complex<double> value = sys.D(0, 0);
  if (n == 0) return value;
  Eigen::MatrixXcd resolvent = -sys.A.cast<std::complex<double>>();
  resolvent.diagonal().array() += s;
  const Eigen::VectorXcd x =
      FullPivLuSolve(resolvent, Eigen::VectorXcd(sys.B.col(0).cast<std::complex<double>>()));
  return value + (sys.C.row(0).cast<std::complex<double>>() * x)(0);
}

bool IsControllable(const StateSpace& sys) {
  return UncontrollableEigenvalues(sys.A, sys.B).size() == 0;
}

bool IsObservable(const StateSpace& sys) {
  return UncontrollableEigenvalues(sys.A.transpose(), sys.C.transpose()).size() == 0;
}

}  // namespace qlcc::lti
