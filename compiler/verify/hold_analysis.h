#pragma once
// The hold after a run has settled: does the loop come to rest, or does it
// keep moving (a limit cycle of the quantized arithmetic, or a loop that is
// still converging)?
//
// The hold is the second half of the run's segment [t_begin, t_end]. Over it
// we measure the peak-to-peak of u (at the samples) and of y (on the fine
// grid). A limit cycle is declared when, over the last quarter,
//   p2p(u) > 2 resolution + 1e-9 (u_max - u_min)
// (a dither of one or two steps of the command's arithmetic is expected), and
// it does not decay: p2p(u) over the last quarter > 0.5 p2p(u) over the third
// quarter (a converging loop's residual shrinks by e^-5 or more over a
// quarter, the run being at least 20 of its time constants long).
// The period is the mean spacing of u's upward crossings of its mean over
// the hold (0 when it crosses fewer than twice).
// The hold fails when y moves over the last quarter by more than y_tolerance
// peak to peak (the caller's: a quarter of the steady-state error tolerance
// times the step, the resolution the spec needs), whatever u does, or when a
// limit cycle moves u by more than u_tolerance (1 % of the actuator range
// beyond the dither).
#include <vector>

#include "compiler/spec/spec.h"

namespace qlcc::verify {

struct HoldFigures {
  double start_s = 0.0, end_s = 0.0;
  double peak_to_peak_u = 0.0;
  double peak_to_peak_y = 0.0;
  double period_s = 0.0;
  double dither_u = 0.0;  // the p2p(u) a limit cycle must exceed
  bool limit_cycle = false;
  double y_tolerance = 0.0, u_tolerance = 0.0;
  bool met = true;  // no limit cycle, or one within both tolerances
};

// t, u at the samples; t_fine, y_fine the fine grid; the segment starts at
// t_begin and ends with the run.
HoldFigures AnalyzeHold(const std::vector<double>& t, const std::vector<double>& u, const std::vector<double>& t_fine,
                        const std::vector<double>& y_fine, double t_begin, double command_resolution,
                        const Saturation& limits, double y_tolerance);

}  // namespace qlcc::verify
