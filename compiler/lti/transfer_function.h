#pragma once
// SISO rational transfer functions num(s)/den(s), descending powers of s.
#include <complex>
#include <string>

#include "compiler/lti/polynomial.h"

namespace qlcc::lti {

struct TransferFunction {
  Polynomial num;  // trimmed
  Polynomial den;  // trimmed, leading coefficient non-zero
};

// Trims both polynomials. Throws NumericalError when den is zero.
// The result is not normalized to a monic denominator (so user coefficients
// survive); use Normalized() for that.
TransferFunction MakeTransferFunction(const Polynomial& num, const Polynomial& den);
// Same transfer function with a monic denominator.
TransferFunction Normalized(const TransferFunction& g);

Eigen::VectorXcd Poles(const TransferFunction& g);
Eigen::VectorXcd Zeros(const TransferFunction& g);

// G(0). A free integrator (a pole at s = 0 not cancelled by a zero) gives
// infinite = true and `integrators` = the number of such poles; value is then
// the sign of the limit of s^k G(s) at 0 (+1 or -1). A zero at the origin
// gives value 0.
struct DcGain {
  bool infinite = false;
  double value = 0.0;
  int integrators = 0;
};
DcGain ComputeDcGain(const TransferFunction& g);

// deg(den) - deg(num); negative for an improper transfer function.
int RelativeDegree(const TransferFunction& g);
// Leading numerator coefficient over leading denominator coefficient.
double HighFrequencyGain(const TransferFunction& g);
bool IsProper(const TransferFunction& g);
bool IsStrictlyProper(const TransferFunction& g);

std::complex<double> Evaluate(const TransferFunction& g, std::complex<double> s);

TransferFunction Series(const TransferFunction& a, const TransferFunction& b);    // a*b
TransferFunction Parallel(const TransferFunction& a, const TransferFunction& b);  // a+b
// Negative feedback: g / (1 + g h).
TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h);
TransferFunction Scale(const TransferFunction& g, double k);
TransferFunction Constant(double k);

// "-3473.12 / (s^3 + 212.615 s^2 - 980 s - 208362.7)", for reports: each
// coefficient in its shortest round-trip form, or rounded to
// significant_digits when that is > 0 (prose: 0.8000000000000002 reads 0.8).
std::string ToString(const TransferFunction& g, int significant_digits = 0);

}  // namespace qlcc::lti
