#include "compiler/lti/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {
namespace {

// Number of roots at s = 0: trailing coefficients that are zero relative to
// the largest coefficient. The relative tolerance (a few hundred ulps) lets a
// polynomial computed from a state-space model, whose integrator shows up as
// a constant term of 1e-17 instead of 0, count as having the root.
int RootsAtOrigin(const Polynomial& p) {
  const double scale = p.cwiseAbs().maxCoeff();
  const double tolerance = 256.0 * std::numeric_limits<double>::epsilon() * scale;
  int count = 0;
  for (Eigen::Index i = p.size() - 1; i > 0 && std::abs(p(i)) <= tolerance; --i) ++count;
  return count;
}

std::string FormatPolynomial(const Polynomial& p, int significant_digits) {
  const int degree = static_cast<int>(p.size()) - 1;
  std::string text;
  for (int i = 0; i <= degree; ++i) {
    const double c = p(i);
    if (c == 0.0 && !(degree == 0)) continue;
    const int power = degree - i;
    const double magnitude = std::abs(c);
    if (text.empty()) {
      if (c < 0) text += "-";
    } else {
      text += c < 0 ? " - " : " + ";
    }
    const bool unit = magnitude == 1.0 && power > 0;
    if (!unit)
      text += significant_digits > 0 ? fmt::format("{:.{}g}", magnitude, significant_digits)
                                     : fmt::format("{}", magnitude);
    if (power > 0) {
      if (!unit) text += " ";
      text += power == 1 ? std::string("s") : fmt::format("s^{}", power);
    }
  }
  return text.empty() ? std::string("0") : text;
}

int NonzeroTerms(const Polynomial& p) { return static_cast<int>((p.array() != 0.0).count()); }

}  // namespace

TransferFunction MakeTransferFunction(const Polynomial& num, const Polynomial& den) {
  if (den.size() == 0 || PolyIsZero(den)) {
    throw NumericalError("the transfer function has a zero denominator",
                         "give at least one non-zero denominator coefficient");
  }
  if (!num.allFinite() || !den.allFinite()) {
    throw NumericalError("the transfer function has a NaN or infinite coefficient",
                         "check the coefficients of the plant and controller");
  }
  TransferFunction g;
  g.num = num.size() == 0 ? Polynomial::Zero(1) : PolyTrim(num);
  g.den = PolyTrim(den);
  return g;
}

TransferFunction Normalized(const TransferFunction& g) {
  const double lead = g.den(0);
  return MakeTransferFunction(g.num / lead, g.den / lead);
}

Eigen::VectorXcd Poles(const TransferFunction& g) { return PolyRoots(g.den); }

Eigen::VectorXcd Zeros(const TransferFunction& g) { return PolyRoots(g.num); }

DcGain ComputeDcGain(const TransferFunction& g) {
  DcGain gain;
  if (PolyIsZero(g.num)) return gain;  // G = 0
  // Cancel common roots at the origin first: s/(s(s+1)) has G(0) = 1, not inf.
  const int num_origin = RootsAtOrigin(g.num);
  const int den_origin = RootsAtOrigin(g.den);
  const double num0 = g.num(g.num.size() - 1 - num_origin);
  const double den0 = g.den(g.den.size() - 1 - den_origin);
  if (den_origin > num_origin) {
    gain.infinite = true;
    gain.integrators = den_origin - num_origin;
    gain.value = (num0 / den0) > 0 ? 1.0 : -1.0;  // sign of lim s^k G(s)
  } else if (num_origin > den_origin) {
    gain.value = 0.0;
  } else {
    gain.value = num0 / den0;
  }
  return gain;
}

int RelativeDegree(const TransferFunction& g) { return PolyDegree(g.den) - PolyDegree(g.num); }

double HighFrequencyGain(const TransferFunction& g) {
  return PolyTrim(g.num)(0) / PolyTrim(g.den)(0);
}

bool IsProper(const TransferFunction& g) { return RelativeDegree(g) >= 0; }

bool IsStrictlyProper(const TransferFunction& g) {
  return PolyIsZero(g.num) || RelativeDegree(g) > 0;
}

std::complex<double> Evaluate(const TransferFunction& g, std::complex<double> s) {
  return PolyEvaluate(g.num, s) / PolyEvaluate(g.den, s);
}

TransferFunction Series(const TransferFunction& a, const TransferFunction& b) {
  return MakeTransferFunction(PolyMultiply(a.num, b.num), PolyMultiply(a.den, b.den));
}

TransferFunction Parallel(const TransferFunction& a, const TransferFunction& b) {
  return MakeTransferFunction(PolyAdd(PolyMultiply(a.num, b.den), PolyMultiply(b.num, a.den)),
                              PolyMultiply(a.den, b.den));
}

TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h) {
  // g / (1 + g h) = ng dh / (dg dh + ng nh); no cancellation is attempted.
  const Polynomial den = PolyAdd(PolyMultiply(g.den, h.den), PolyMultiply(g.num, h.num));
  if (PolyIsZero(den)) {
    throw NumericalError("the feedback loop is ill-posed: 1 + g h is identically zero",
                         "check the sign and gain of the feedback path");
  }
  return MakeTransferFunction(PolyMultiply(g.num, h.den), den);
}

TransferFunction Scale(const TransferFunction& g, double k) {
  return MakeTransferFunction(g.num * k, g.den);
}

TransferFunction Constant(double k) {
  return MakeTransferFunction(Polynomial::Constant(1, k), Polynomial::Ones(1));
}

std::string ToString(const TransferFunction& g, int significant_digits) {
  std::string num = FormatPolynomial(g.num, significant_digits);
  if (g.den.size() == 1 && g.den(0) == 1.0) return num;
  if (NonzeroTerms(g.num) > 1) num = "(" + num + ")";
  std::string den = FormatPolynomial(g.den, significant_digits);
  if (NonzeroTerms(g.den) > 1) den = "(" + den + ")";
  return num + " / " + den;
}

}  // namespace qlcc::lti
