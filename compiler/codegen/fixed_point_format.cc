#include "compiler/codegen/fixed_point_format.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/codegen/float32_rounding.h"
#include "compiler/codegen/peak_gain.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::codegen {
namespace {

double WordMax(int word_bits) { return std::ldexp(1.0, word_bits - 1) - 1.0; }

// Largest f with |c| 2^f <= 2^(W-1) - 1, capped at 2W - 2 so that a tiny
// coefficient does not ask for absurd shifts (it then rounds to 0 and drops).
int FracBitsForCoefficient(double c, int word_bits) {
  if (c == 0.0) return 0;
  int f = static_cast<int>(std::floor(std::log2(WordMax(word_bits) / std::abs(c))));
  while (std::abs(c) * std::ldexp(1.0, f) > WordMax(word_bits)) --f;  // log2 rounding
  while (std::abs(c) * std::ldexp(1.0, f + 1) <= WordMax(word_bits)) ++f;
  return std::min(f, 2 * word_bits - 2);
}

FixedTerm MakeTerm(int operand, std::string matrix, int row, int col, double value, int word_bits) {
  FixedTerm t;
  t.operand = operand;
  t.matrix = std::move(matrix);
  t.row = row;
  t.col = col;
  t.value = value;
  t.frac_bits = FracBitsForCoefficient(value, word_bits);
  t.raw = static_cast<int64_t>(std::llround(std::ldexp(value, t.frac_bits)));
  return t;
}

// The q31 rule of the header: coefficients re-quantized at f_acc - f_s so
// that no product is shifted, f_acc lowered until the worst sum fits.
FixedRow PlanAlignedRow(FixedRow row, int acc, double acc_limit, double operand_max, const FixedPointRealization& fx) {
  auto align = [&](int f_acc) {
    double worst = 0.0;
    for (auto& t : row.terms) {
      t.frac_bits = f_acc - fx.operand_frac_bits(t.operand);
      t.raw = static_cast<int64_t>(std::llround(std::ldexp(t.value, t.frac_bits)));
      t.shift = 0;
      worst += std::abs(static_cast<double>(t.raw)) * operand_max;
    }
    return worst;
  };
  while (align(acc) > acc_limit) --acc;
  row.acc_frac_bits = acc;
  std::vector<FixedTerm> kept;
  for (auto& t : row.terms) (t.raw != 0 ? kept : row.dropped).push_back(std::move(t));
  row.terms = std::move(kept);
  row.store_shift = std::min(acc - row.out_frac_bits, fx.acc_bits - 1);
  return row;
}

// Accumulator format and shifts of a row (see the header for the rule).
FixedRow PlanRow(std::vector<FixedTerm> candidates, int out_frac, const FixedPointRealization& fx) {
  FixedRow row;
  row.out_frac_bits = out_frac;
  for (auto& t : candidates) {
    if (t.raw != 0) {
      row.terms.push_back(std::move(t));
    } else if (t.value != 0.0) {
      row.dropped.push_back(std::move(t));
    }
  }
  if (row.terms.empty()) {
    row.acc_frac_bits = out_frac;
    row.store_shift = 0;
    return row;
  }
  int acc = std::numeric_limits<int>::max();
  for (const auto& t : row.terms) acc = std::min(acc, t.frac_bits + fx.operand_frac_bits(t.operand));
  const double acc_limit = 0.99 * (std::ldexp(1.0, fx.acc_bits - 1) - 1.0);
  const double operand_max = std::ldexp(1.0, fx.word_bits - 1);  // |INT_MIN| of the word
  if (fx.aligned) return PlanAlignedRow(std::move(row), acc, acc_limit, operand_max, fx);
  auto worst_sum = [&](int f_acc) {
    double sum = static_cast<double>(row.terms.size());  // rounding of each term
    for (const auto& t : row.terms) {
      const int sh = t.frac_bits + fx.operand_frac_bits(t.operand) - f_acc;
      sum += std::abs(static_cast<double>(t.raw)) * operand_max * std::ldexp(1.0, -sh);
    }
    return sum;
  };
  while (worst_sum(acc) > acc_limit) --acc;
  row.acc_frac_bits = acc;
  // Terms shifted by acc_bits - 1 or more contribute at most the rounding of
  // a product below 2^(2W-2): nothing. Drop them (the C does the same).
  std::vector<FixedTerm> kept;
  for (auto& t : row.terms) {
    t.shift = t.frac_bits + fx.operand_frac_bits(t.operand) - acc;
    assert(t.shift >= 0);
    if (t.shift < fx.acc_bits - 1) {
      kept.push_back(std::move(t));
    } else {
      row.dropped.push_back(std::move(t));
    }
  }
  row.terms = std::move(kept);
  row.store_shift = acc - out_frac;
  // A right shift past the accumulator leaves 0 or -1; keep it representable.
  row.store_shift = std::min(row.store_shift, fx.acc_bits - 1);
  return row;
}

// Equilibrium map x = M (r, y, v) of x = Ac x + Br r + By y + Bv v with
// Cc x + Dr r + Dy y = v (least squares: the closed loop at rest, u = v).
Eigen::MatrixXd EquilibriumMap(const DiscreteController& c) {
  const int n = c.order();
  Eigen::MatrixXd lhs(n + 1, n);
  lhs.topRows(n) = Eigen::MatrixXd::Identity(n, n) - c.Ac;
  lhs.row(n) = c.Cc;
  Eigen::MatrixXd rhs(n + 1, 3);
  rhs.topRows(n).col(0) = c.Br;
  rhs.topRows(n).col(1) = c.By;
  rhs.topRows(n).col(2) = c.Bv;
  rhs.row(n) << -c.Dr, -c.Dy, 1.0;
  return lhs.completeOrthogonalDecomposition().solve(rhs);
}

}  // namespace

double FixedRow::ErrorBound(int word_bits, const std::vector<int>& operand_frac_bits) const {
  const double operand_max = std::ldexp(1.0, word_bits - 1);
  double bound = 0.0;
  for (const auto& t : terms) {
    const int f_s = operand_frac_bits[static_cast<size_t>(t.operand)];
    // |c - raw 2^-f_c| |s| with |s| <= 2^(W-1-f_s), plus the product's
    // rounding into the accumulator (half a step of it) when shifted.
    const double coefficient_error = std::abs(t.value - std::ldexp(static_cast<double>(t.raw), -t.frac_bits));
    bound += coefficient_error * std::ldexp(operand_max, -f_s);
    if (t.shift > 0) bound += std::ldexp(0.5, -acc_frac_bits);
  }
  // A dropped coefficient is missing from the sum as a whole.
  for (const auto& t : dropped)
    bound += std::abs(t.value) * std::ldexp(operand_max, -operand_frac_bits[static_cast<size_t>(t.operand)]);
  return bound;
}

int FixedPointRealization::operand_frac_bits(int operand) const {
  if (operand < order) return states[static_cast<size_t>(operand)].frac_bits;
  if (operand == order) return r.frac_bits;
  if (operand == order + 1) return y.frac_bits;
  return u.frac_bits;  // v is stored in the format of u
}

int FracBitsForBound(double bound, double headroom, int word_bits) {
  const double scaled = bound * headroom;
  if (!(scaled > 0.0)) return word_bits - 1;
  int f = static_cast<int>(std::floor(std::log2(WordMax(word_bits) / scaled)));
  while (scaled * std::ldexp(1.0, f) > WordMax(word_bits)) --f;
  while (scaled * std::ldexp(1.0, f + 1) <= WordMax(word_bits)) ++f;
  return f;
}

int64_t QuantizeSignal(double value, int frac_bits, int word_bits) {
  const double scaled = std::round(std::ldexp(value, frac_bits));
  const double hi = WordMax(word_bits);
  const double lo = -hi - 1.0;
  if (!(scaled <= hi)) return static_cast<int64_t>(hi);
  if (!(scaled >= lo)) return static_cast<int64_t>(lo);
  return static_cast<int64_t>(scaled);
}

double DequantizeSignal(int64_t raw, int frac_bits) {
  return std::ldexp(static_cast<double>(raw), -frac_bits);
}

FixedPointRealization DesignFixedPoint(const DiscreteController& c,
                                       const SignalRanges& ranges, Numeric numeric,
                                       const std::optional<Eigen::VectorXd>& observed_state_peaks,
                                       const FixedPointOptions& options) {
  assert(numeric == Numeric::kQ15 || numeric == Numeric::kQ31);
  FixedPointRealization fx;
  fx.numeric = numeric;
  fx.word_bits = numeric == Numeric::kQ15 ? 16 : 32;
  fx.acc_bits = 2 * fx.word_bits;
  fx.aligned = numeric == Numeric::kQ31;
  const int n = c.order();
  fx.order = n;
  const int W = fx.word_bits;

  // With an operating point a format holds the deviation and the absolute
  // value (y0 + the range; the absolute limits).
  const SignalOffsets& o = c.offsets;
  fx.offsets = o;
  fx.has_offsets = o.any();
  const std::string offset_note = fx.has_offsets ? ", and y0 + that range (absolute)" : "";
  const double r_bound = FormatBound(ranges.r, o.y0), y_bound = FormatBound(ranges.y, o.y0);
  const double u_bound = FormatBound(ranges.u, o.u0);
  fx.r = {"r", r_bound, 1.0, FracBitsForBound(r_bound, 1.0, W), ranges.r_source + offset_note};
  fx.y = {"y", y_bound, 1.0, FracBitsForBound(y_bound, 1.0, W), ranges.y_source + offset_note};
  fx.u = {"u", u_bound, 1.0, FracBitsForBound(u_bound, 1.0, W),
          fx.has_offsets ? "actuator limits, absolute and as deviations" : "actuator limits"};
  fx.u_min_raw = QuantizeSignal(fx.has_offsets ? o.u_min : ranges.u.lo, fx.u.frac_bits, W);
  fx.u_max_raw = QuantizeSignal(fx.has_offsets ? o.u_max : ranges.u.hi, fx.u.frac_bits, W);
  // The C computes v = a - U0 in the word for a in [U_MIN, U_MAX]: with the
  // bound |u0| + max |deviation|, |u0| 2^f + max |deviation| 2^f <= 2^(W-1) - 1,
  // and rounding moves u0 and each limit by at most half a step, so every
  // difference stays in [-2^(W-1), 2^(W-1) - 1] (the cast in the C is exact).
  assert(!fx.has_offsets || (fx.u_max_raw - QuantizeSignal(o.u0, fx.u.frac_bits, W) <= (int64_t{1} << (W - 1)) - 1 &&
                             fx.u_min_raw - QuantizeSignal(o.u0, fx.u.frac_bits, W) >= -(int64_t{1} << (W - 1))));
  fx.r_box_lo_raw = QuantizeSignal(o.y0 - ranges.r.max_abs(), fx.r.frac_bits, W);
  fx.r_box_hi_raw = QuantizeSignal(o.y0 + ranges.r.max_abs(), fx.r.frac_bits, W);
  fx.y_box_lo_raw = QuantizeSignal(o.y0 - ranges.y.max_abs(), fx.y.frac_bits, W);
  fx.y_box_hi_raw = QuantizeSignal(o.y0 + ranges.y.max_abs(), fx.y.frac_bits, W);
  if (fx.has_offsets) {
    fx.r0_raw = QuantizeSignal(o.y0, fx.r.frac_bits, W);
    fx.y0_raw = QuantizeSignal(o.y0, fx.y.frac_bits, W);
    fx.u0_raw = QuantizeSignal(o.u0, fx.u.frac_bits, W);
  }

  // State bounds: peak-to-peak gains from (r, y, v) plus the bumpless start.
  if (n > 0) {
    Eigen::MatrixXd B(n, 3);
    B << c.Br, c.By, c.Bv;
    const Eigen::Vector3d w(ranges.r.max_abs(), ranges.y.max_abs(), ranges.u.max_abs());
    const PeakGainResult gains = ComputePeakToPeakGains(c.Ac, B);
    const Eigen::VectorXd free_peak =
        PeakFreeResponse(c.Ac, c.init_per_y * ranges.y.max_abs());
    Eigen::MatrixXd equilibrium;
    for (int i = 0; i < n; ++i) {
      FixedSignal s;
      s.name = i < static_cast<int>(c.state_names.size()) ? c.state_names[static_cast<size_t>(i)]
                                                           : fmt::format("x{}", i);
      s.headroom = options.state_headroom;
      if (gains.row_converged(i)) {
        s.bound = gains.gains.row(i).dot(w) + free_peak(i);
        s.bound_source = fmt::format(
            "peak-to-peak gain from (r, y, v): {:.6g} |r| + {:.6g} |y| + {:.6g} |v| + "
            "bumpless start {:.6g}",
            gains.gains(i, 0), gains.gains(i, 1), gains.gains(i, 2), free_peak(i));
      } else {
        if (!observed_state_peaks) {
          throw NumericalError(
              fmt::format("state {} ('{}') is reached by a marginally stable mode of Ac "
                          "(spectral radius {:.17g}): its peak-to-peak gain is infinite",
                          i, s.name, gains.spectral_radius),
              "fixed point needs the closed-loop verification runs to bound it; "
              "or use a floating-point numeric type");
        }
        if (equilibrium.size() == 0) equilibrium = EquilibriumMap(c);
        const double eq = equilibrium.row(i).cwiseAbs().dot(w);
        const double seen = (*observed_state_peaks)(i);
        s.bound = std::max(eq, seen);
        s.bound_source = fmt::format(
            "marginal mode (integrator): max(equilibrium u = v over the input box {:.6g}, "
            "peak in the float64 verification runs {:.6g}); the state store saturates",
            eq, seen);
      }
      if (!std::isfinite(s.bound)) {
        throw NumericalError(fmt::format("state {} has no finite bound", i),
                             "check the controller for unstable modes");
      }
      s.frac_bits = FracBitsForBound(s.bound, s.headroom, W);
      fx.states.push_back(s);
    }
  }

  const int r_op = n, y_op = n + 1, v_op = n + 2;
  {
    std::vector<FixedTerm> terms;
    for (int j = 0; j < n; ++j) terms.push_back(MakeTerm(j, "cc", 0, j, c.Cc(j), W));
    terms.push_back(MakeTerm(r_op, "dr", 0, 0, c.Dr, W));
    terms.push_back(MakeTerm(y_op, "dy", 0, 0, c.Dy, W));
    fx.u_row = PlanRow(std::move(terms), fx.u.frac_bits, fx);
  }
  for (int i = 0; i < n; ++i) {
    std::vector<FixedTerm> terms;
    for (int j = 0; j < n; ++j) terms.push_back(MakeTerm(j, "ac", i, j, c.Ac(i, j), W));
    terms.push_back(MakeTerm(r_op, "br", i, 0, c.Br(i), W));
    terms.push_back(MakeTerm(y_op, "by", i, 0, c.By(i), W));
    terms.push_back(MakeTerm(v_op, "bv", i, 0, c.Bv(i), W));
    const int out = fx.states[static_cast<size_t>(i)].frac_bits;
    fx.state_rows.push_back(PlanRow(std::move(terms), out, fx));
    std::vector<FixedTerm> init;
    init.push_back(MakeTerm(y_op, "init", i, 0, c.init_per_y(i), W));
    fx.init_rows.push_back(PlanRow(std::move(init), out, fx));
  }

  auto note_error = [&](const FixedRow& row) {
    for (const auto& t : row.terms) {
      const double q = std::ldexp(static_cast<double>(t.raw), -t.frac_bits);
      fx.max_coefficient_error = std::max(fx.max_coefficient_error, std::abs(q - t.value) / std::abs(t.value));
    }
  };
  note_error(fx.u_row);
  for (const auto& row : fx.state_rows) note_error(row);
  for (const auto& row : fx.init_rows) note_error(row);
  return fx;
}

}  // namespace qlcc::codegen

namespace qlcc::codegen {

DiscreteController QuantizedCoefficients(const FixedPointRealization& fx,
                                                 const DiscreteController& original) {
  DiscreteController q = original;
  q.Ac.setZero();
  q.Br.setZero();
  q.By.setZero();
  q.Bv.setZero();
  q.Cc.setZero();
  q.Dr = 0.0;
  q.Dy = 0.0;
  q.init_per_y.setZero();
  auto apply = [&q](const FixedRow& row) {
    for (const auto& t : row.terms) {
      const double value = std::ldexp(static_cast<double>(t.raw), -t.frac_bits);
      if (t.matrix == "ac") q.Ac(t.row, t.col) = value;
      if (t.matrix == "br") q.Br(t.row) = value;
      if (t.matrix == "by") q.By(t.row) = value;
      if (t.matrix == "bv") q.Bv(t.row) = value;
      if (t.matrix == "cc") q.Cc(t.col) = value;
      if (t.matrix == "dr") q.Dr = value;
      if (t.matrix == "dy") q.Dy = value;
      if (t.matrix == "init") q.init_per_y(t.row) = value;
    }
  };
  apply(fx.u_row);
  for (const auto& row : fx.state_rows) apply(row);
  for (const auto& row : fx.init_rows) apply(row);
  return q;
}

DiscreteController Float32Coefficients(const DiscreteController& original) {
  DiscreteController f = original;
  auto round = [](double v) { return RoundToFloat32(v); };
  f.Ac = f.Ac.unaryExpr(round);
  f.Br = f.Br.unaryExpr(round);
  f.By = f.By.unaryExpr(round);
  f.Bv = f.Bv.unaryExpr(round);
  f.Cc = f.Cc.unaryExpr(round);
  f.init_per_y = f.init_per_y.unaryExpr(round);
  f.Dr = round(f.Dr);
  f.Dy = round(f.Dy);
  return f;
}

}  // namespace qlcc::codegen
