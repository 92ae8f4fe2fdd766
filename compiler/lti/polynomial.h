#pragma once
// Real polynomials in descending powers of s: p(s) = c[0] s^n + ... + c[n].
#include <complex>

#include <Eigen/Dense>

namespace qlcc::lti {

using Polynomial = Eigen::VectorXd;

// Drops leading coefficients that are exactly zero; the zero polynomial
// becomes a single 0.
Polynomial PolyTrim(const Polynomial& p);
// Degree after trimming; the zero polynomial has degree 0.
int PolyDegree(const Polynomial& p);
bool PolyIsZero(const Polynomial& p);
Polynomial PolyAdd(const Polynomial& a, const Polynomial& b);
Polynomial PolyMultiply(const Polynomial& a, const Polynomial& b);
Polynomial PolyScale(const Polynomial& p, double k);
std::complex<double> PolyEvaluate(const Polynomial& p, std::complex<double> s);
// Roots by the eigenvalues of the balanced companion matrix.
Eigen::VectorXcd PolyRoots(const Polynomial& p);
// Monic polynomial with the given roots; complex roots must come in conjugate
// pairs (the imaginary part of the product is dropped after checking it is
// negligible).
Polynomial PolyFromRoots(const Eigen::VectorXcd& roots);

}  // namespace qlcc::lti
