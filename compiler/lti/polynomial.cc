#include "compiler/lti/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {

Polynomial PolyTrim(const Polynomial& p) {
  Eigen::Index first = 0;
  while (first < p.size() && p(first) == 0.0) ++first;
  if (first == p.size()) return Polynomial::Zero(1);
  return p.tail(p.size() - first);
}

int PolyDegree(const Polynomial& p) { return static_cast<int>(PolyTrim(p).size()) - 1; }

bool PolyIsZero(const Polynomial& p) { return (p.array() == 0.0).all(); }

Polynomial PolyAdd(const Polynomial& a, const Polynomial& b) {
  // Descending powers: align the constant terms (the right ends).
  const Eigen::Index n = std::max(a.size(), b.size());
  Polynomial sum = Polynomial::Zero(n);
  sum.tail(a.size()) += a;
  sum.tail(b.size()) += b;
  return PolyTrim(sum);
}

Polynomial PolyMultiply(const Polynomial& a, const Polynomial& b) {
  if (a.size() == 0 || b.size() == 0) return Polynomial::Zero(1);
  Polynomial product = Polynomial::Zero(a.size() + b.size() - 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    for (Eigen::Index j = 0; j < b.size(); ++j) product(i + j) += a(i) * b(j);
  }
  return PolyTrim(product);
}

Polynomial PolyScale(const Polynomial& p, double k) { return PolyTrim(p * k); }

std::complex<double> PolyEvaluate(const Polynomial& p, std::complex<double> s) {
  std::complex<double> value = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) value = value * s + p(i);  // Horner
  return value;
}

Eigen::VectorXcd PolyRoots(const Polynomial& p) {
  const Polynomial q = PolyTrim(p);
  if (q.size() <= 1) return Eigen::VectorXcd(0);  // constants (and zero) have no roots
  // Exact zero constant terms are exact roots at the origin: take them out so
  // the companion matrix below is not singular for no reason.
  Eigen::Index last = q.size() - 1;
  while (last > 0 && q(last) == 0.0) --last;
  const int origin_roots = static_cast<int>(q.size() - 1 - last);
  const int n = static_cast<int>(last);  // degree of the deflated polynomial
  Eigen::VectorXcd roots(n + origin_roots);
  if (n > 0) {
    // Companion matrix of the monic polynomial; DGEEV balances it, which is
    // what makes this accurate for coefficients spread over many decades.
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) companion(0, j) = -q(j + 1) / q(0);
    for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
    roots.head(n) = Eigenvalues(companion);
  }
  roots.tail(origin_roots).setZero();
  return roots;
}

Polynomial PolyFromRoots(const Eigen::VectorXcd& roots) {
  Eigen::VectorXcd product = Eigen::VectorXcd::Ones(1);
  for (Eigen::Index k = 0; k < roots.size(); ++k) {
    Eigen::VectorXcd next = Eigen::VectorXcd::Zero(product.size() + 1);
    next.head(product.size()) = product;
    next.tail(product.size()) -= roots(k) * product;
    product = next;
  }
  // The roots come in conjugate pairs, so the product is real up to rounding;
  // a large imaginary part means an unpaired complex root (a caller's bug or
  // a pairing lost upstream).
  double scale = 0.0;
  for (Eigen::Index k = 0; k < roots.size(); ++k) scale = std::max(scale, std::abs(roots(k)));
  const double magnitude = std::pow(1.0 + scale, static_cast<double>(roots.size()));
  const double tolerance = 1e3 * std::numeric_limits<double>::epsilon() *
                           static_cast<double>(roots.size() + 1) * magnitude;
  if (product.imag().cwiseAbs().maxCoeff() > tolerance) {
    throw NumericalError(
        fmt::format("the roots do not form complex conjugate pairs (imaginary part {:.3g} in the "
                    "polynomial coefficients)",
                    product.imag().cwiseAbs().maxCoeff()),
        "give every complex root together with its conjugate");
  }
  return product.real();
}

}  // namespace qlcc::lti
