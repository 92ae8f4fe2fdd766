#pragma once
// Stability of the quasilinear loop against the equivalent gain g: the loop
// is stable iff den(s) + g num(s) is Hurwitz (den = den_C den_P,
// num = num_C num_P; the coloring filters are always stable). For an
// open-loop unstable plant (the maglev) the loop is unstable for small g.
//
// Critical gains are where a root crosses the imaginary axis: s = j w with
// den(jw) + g num(jw) = 0 and g real, i.e. the real roots w >= 0 of
// Im(den(jw) conj(num(jw))) = 0, g = -Re(den(jw) conj(num(jw))) / |num(jw)|^2,
// each polished by Newton on (w, g). Between consecutive critical gains the
// stability is constant, so one Hurwitz test (roots of the polynomial) at the
// midpoint classifies each interval.
#include <vector>

#include "compiler/lti/polynomial.h"

namespace qlcc::qlc {

struct GainInterval {
  double lower = 0.0;  // excluded (a critical gain, or 0)
  double upper = 0.0;  // included iff it is the end of the searched range
  bool contains(double g) const { return g > lower && g <= upper; }
};

struct GainStability {
  std::vector<double> critical_gains;        // in (0, gain_max), increasing
  std::vector<GainInterval> stable_intervals;  // within (0, gain_max]
  bool stable_at(double g) const {
    for (const auto& i : stable_intervals)
      if (i.contains(g)) return true;
    return false;
  }
};

// gain_max > 0. No exceptions: an empty stable_intervals means the loop is
// unstable for every gain in (0, gain_max]; the caller says what to do.
GainStability AnalyzeGainStability(const lti::Polynomial& den, const lti::Polynomial& num,
                                   double gain_max);

// Largest real part of the roots of den + g num.
double MaxRealPart(const lti::Polynomial& den, const lti::Polynomial& num, double g);

}  // namespace qlcc::qlc
