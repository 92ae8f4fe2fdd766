#include "compiler/codegen/view_model.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "compiler/codegen/manifest.h"
#include "compiler/codegen/number_format.h"
#include "compiler/codegen/step_cost.h"
#include "runtime/qlcc_fixed.h"

namespace qlcc::codegen {
namespace {

using nlohmann::json;

std::string Upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

// Human-readable number for comments and the README (not for code).
std::string Readable(double v) { return fmt::format("{:.6g}", v); }

struct TypeNames {
  std::string signal, acc, suffix;  // suffix of the runtime functions
};

TypeNames FixedTypes(Numeric n) {
  if (n == Numeric::kQ15) return {"int16_t", "int32_t", "i16"};
  return {"int32_t", "int64_t", "i32"};
}

// With an operating point the float C's r and y operands are the locals
// r_dev and y_dev (the arguments minus Y0).
std::string OperandExpression(int operand, int order, const char* v_name, bool offsets) {
  if (operand < order) return fmt::format("s->x[{}]", operand);
  if (operand == order) return offsets ? "r_dev" : "r";
  if (operand == order + 1) return offsets ? "y_dev" : "y";
  return v_name;
}

std::string CoefficientExpression(const std::string& prefix, const std::string& matrix, int row,
                                  int col) {
  if (matrix == "ac") return fmt::format("{}_ac[{}][{}]", prefix, row, col);
  if (matrix == "cc") return fmt::format("{}_cc[{}]", prefix, col);
  if (matrix == "dr" || matrix == "dy") return fmt::format("{}_{}", prefix, matrix);
  if (matrix == "init") return fmt::format("{}_init_per_y[{}]", prefix, row);
  return fmt::format("{}_{}[{}]", prefix, matrix, row);
}

std::string FormatReal(double v, Numeric n) {
  return n == Numeric::kFloat32 ? FormatFloatLiteral(v) : FormatDoubleLiteral(v);
}

json FloatTable(const Eigen::MatrixXd& m, Numeric n) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back({{"value", FormatReal(m(i, j), n)}});
    rows.push_back({{"row", row}});
  }
  return rows;
}

json FloatVector(const Eigen::VectorXd& v, Numeric n) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back({{"value", FormatReal(v(i), n)}});
  return out;
}

void AddFloatModel(const ViewModelInput& in, json& m) {
  const auto& c = *in.controller;
  const int n = c.order();
  m["real_t"] = in.numeric == Numeric::kFloat32 ? "float" : "double";
  m["zero"] = in.numeric == Numeric::kFloat32 ? "0.0f" : "0.0";  // a real constant (MISRA C:2012 rule 10.3)
  m["ac"] = FloatTable(c.Ac, in.numeric);
  m["br"] = FloatVector(c.Br, in.numeric);
  m["by"] = FloatVector(c.By, in.numeric);
  m["bv"] = FloatVector(c.Bv, in.numeric);
  m["cc"] = FloatVector(c.Cc.transpose(), in.numeric);
  m["init"] = FloatVector(c.init_per_y, in.numeric);
  m["dr"] = FormatReal(c.Dr, in.numeric);
  m["dy"] = FormatReal(c.Dy, in.numeric);
  const bool offsets = c.offsets.any();
  m["u_min"] = FormatReal(offsets ? c.offsets.u_min : c.limits.min, in.numeric);
  m["u_max"] = FormatReal(offsets ? c.offsets.u_max : c.limits.max, in.numeric);
  m["u0"] = FormatReal(c.offsets.u0, in.numeric);
  m["y0"] = FormatReal(c.offsets.y0, in.numeric);
  // The order of the terms is the arithmetic order of ControllerUpdate.
  json u_terms = json::array();
  for (int j = 0; j < n; ++j) {
    u_terms.push_back(
        {{"coef", CoefficientExpression(in.prefix, "cc", 0, j)}, {"operand", OperandExpression(j, n, "v", offsets)}});
  }
  u_terms.push_back({{"coef", in.prefix + "_dr"}, {"operand", OperandExpression(n, n, "v", offsets)}});
  u_terms.push_back({{"coef", in.prefix + "_dy"}, {"operand", OperandExpression(n + 1, n, "v", offsets)}});
  m["u_terms"] = u_terms;
  json rows = json::array();
  for (int i = 0; i < n; ++i) {
    json terms = json::array();
    for (int j = 0; j < n; ++j) {
      terms.push_back(
          {{"coef", CoefficientExpression(in.prefix, "ac", i, j)}, {"operand", OperandExpression(j, n, "v", offsets)}});
    }
    terms.push_back(
        {{"coef", CoefficientExpression(in.prefix, "br", i, 0)}, {"operand", OperandExpression(n, n, "v", offsets)}});
    terms.push_back({{"coef", CoefficientExpression(in.prefix, "by", i, 0)},
                     {"operand", OperandExpression(n + 1, n, "v", offsets)}});
    terms.push_back({{"coef", CoefficientExpression(in.prefix, "bv", i, 0)}, {"operand", "v"}});
    rows.push_back({{"index", std::to_string(i)}, {"terms", terms}});
  }
  m["state_rows"] = rows;
}

std::string OperandName(int operand, int order) {
  if (operand < order) return fmt::format("x[{}]", operand);
  if (operand == order) return "r";
  if (operand == order + 1) return "y";
  return "v";
}

std::string CoefficientName(const FixedTerm& t) {
  if (t.matrix == "ac") return fmt::format("ac[{}][{}]", t.row, t.col);
  if (t.matrix == "cc") return fmt::format("cc[{}]", t.col);
  if (t.matrix == "dr" || t.matrix == "dy") return t.matrix;
  if (t.matrix == "init") return fmt::format("init_per_y[{}]", t.row);
  return fmt::format("{}[{}]", t.matrix, t.row);
}

// The smallest unsigned C type of stdint.h that holds max_value.
std::string IndexType(int64_t max_value) { return max_value <= 255 ? "uint8_t" : "uint16_t"; }

// The unrolled layout: every row's terms written out, each operand by its
// name in the step (s->x[j] the old state, r_k, y_k, v_k the deviations;
// y_k at init), in the order of the plan, so that the sums are those of the
// tables bit for bit. uses_r/uses_y/uses_v/init_uses_y: whether a term reads
// it (the C casts the others to void, for -Wunused).
void AddUnrolledRows(const FixedPointRealization& fx, int n, const TypeNames& types, json& m) {
  bool uses_r = false, uses_y = false, uses_v = false, init_uses_y = false;
  auto terms_of = [&](const FixedRow& row, bool at_init) {
    json list = json::array();
    for (const auto& t : row.terms) {
      std::string operand;
      if (t.operand < n) {
        operand = fmt::format("s->x[{}]", t.operand);
      } else if (t.operand == n) {
        operand = "r_k";
        uses_r = true;
      } else if (t.operand == n + 1) {
        operand = "y_k";
        (at_init ? init_uses_y : uses_y) = true;
      } else {
        operand = "v_k";
        uses_v = true;
      }
      list.push_back(
          {{"coef", fmt::format("({}){}", types.signal, FormatIntLiteral(t.raw, fx.word_bits))},
           {"operand", operand},
           {"shift_arg", fx.aligned ? std::string() : fmt::format(", {}", t.shift)},
           {"comment", fmt::format("{} = {} = raw * 2^-{}", CoefficientName(t), Readable(t.value), t.frac_bits)}});
    }
    return list;
  };
  auto rows_of = [&](const std::vector<FixedRow>& rows, bool at_init) {
    json list = json::array();
    for (size_t i = 0; i < rows.size(); ++i)
      list.push_back({{"index", std::to_string(i)},
                      {"store_shift", std::to_string(rows[i].store_shift)},
                      {"comment", fmt::format("x[{}]{}: accumulator {} fraction bits, stored at {}", i,
                                              at_init ? " at init" : " of the next sample", rows[i].acc_frac_bits,
                                              rows[i].out_frac_bits)},
                      {"terms", terms_of(rows[i], at_init)}});
    return list;
  };
  m["fixed_u_terms"] = terms_of(fx.u_row, false);
  m["fixed_state_rows"] = rows_of(fx.state_rows, false);
  m["fixed_init_rows"] = rows_of(fx.init_rows, true);
  m["u_row_comment"] =
      fmt::format("u: accumulator {} fraction bits, stored at {}", fx.u_row.acc_frac_bits, fx.u_row.out_frac_bits);
  m["uses_r"] = uses_r;
  m["uses_y"] = uses_y;
  m["uses_v"] = uses_v;
  m["init_uses_y"] = init_uses_y;
}

// Fixed point: one flat term table that the emitted C loops over, rows in
// the order of the plan (fixed_point_step.h): row 0 is u, rows 1..n are x+,
// rows n+1..2n the bumpless start from y0. Each term is (coefficient raw,
// operand index into w = (x[0..n-1], r, y, v), right shift of the product:
// 0 in q31, whose coefficients are aligned, and not emitted there);
// the C sums a row's terms in table order, which is the plan's order, so it
// is bit-identical to FixedPointStep. Coefficients the plan dropped (zero at
// their resolution, or shifted out of the accumulator) are listed in a comment.
void AddFixedModel(const ViewModelInput& in, json& m) {
  const auto& c = *in.controller;
  const auto& fx = *in.fixed;
  const int n = c.order();
  const TypeNames types = FixedTypes(in.numeric);
  m["signal_t"] = types.signal;
  m["acc_t"] = types.acc;
  // q31 rows are aligned dot products (no shift per term), q15 rows shift.
  m["aligned"] = fx.aligned;
  m["mac_fn"] = fx.aligned ? "qlcc_mac_exact_" + types.suffix : "qlcc_mac_" + types.suffix;
  m["runtime_version"] = std::to_string(QLCC_FIXED_VERSION);
  m["store_fn"] = "qlcc_store_" + types.suffix;
  m["clamp_fn"] = "qlcc_clamp_" + types.suffix;
  m["word_bits"] = std::to_string(fx.word_bits);
  m["acc_bits"] = std::to_string(fx.acc_bits);
  m["r_frac_bits"] = std::to_string(fx.r.frac_bits);
  m["y_frac_bits"] = std::to_string(fx.y.frac_bits);
  m["u_frac_bits"] = std::to_string(fx.u.frac_bits);
  m["u_min_raw"] = FormatIntLiteral(fx.u_min_raw, fx.word_bits);
  m["u_max_raw"] = FormatIntLiteral(fx.u_max_raw, fx.word_bits);
  m["sat_fn"] = "qlcc_sat_" + types.suffix;
  // The header's value <-> raw conversions (a NaN maps to the operating point).
  m["r_scale"] = FormatDoubleLiteral(std::ldexp(1.0, fx.r.frac_bits));
  m["y_scale"] = FormatDoubleLiteral(std::ldexp(1.0, fx.y.frac_bits));
  m["u_scale"] = FormatDoubleLiteral(std::ldexp(1.0, fx.u.frac_bits));
  const bool offsets = fx.has_offsets;
  const std::string width = std::to_string(fx.word_bits);
  json conversions = json::array();
  for (const char* signal : {"r", "y", "u"}) {
    const std::string upper = Upper(signal);
    conversions.push_back({{"signal", signal},
                           {"SIGNAL", upper},
                           {"nan_raw", offsets ? Upper(in.prefix) + "_" + upper + "0_RAW" : "0"},
                           {"word_max", fmt::format("{}", (int64_t{1} << (fx.word_bits - 1)) - 1)},
                           {"word_max_plus_one", fmt::format("{}", int64_t{1} << (fx.word_bits - 1))},
                           {"type_max", "(" + FixedTypes(in.numeric).signal + ")INT" + width + "_MAX"},
                           {"type_min", "(" + FixedTypes(in.numeric).signal + ")INT" + width + "_MIN"}});
  }
  m["conversions"] = conversions;
  m["r0_raw"] = FormatIntLiteral(fx.r0_raw, fx.word_bits);
  m["y0_raw"] = FormatIntLiteral(fx.y0_raw, fx.word_bits);
  m["u0_raw"] = FormatIntLiteral(fx.u0_raw, fx.word_bits);

  std::vector<const FixedRow*> rows{&fx.u_row};
  std::vector<std::string> row_names{"u"};
  for (int i = 0; i < n; ++i) {
    rows.push_back(&fx.state_rows[static_cast<size_t>(i)]);
    row_names.push_back(fmt::format("x[{}] of the next sample", i));
  }
  for (int i = 0; i < n; ++i) {
    rows.push_back(&fx.init_rows[static_cast<size_t>(i)]);
    row_names.push_back(fmt::format("x[{}] at init (from y0)", i));
  }
  json terms = json::array(), row_list = json::array(), begins = json::array();
  std::set<std::string> kept;
  int count = 0, max_shift = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    const FixedRow& row = *rows[r];
    begins.push_back({{"value", std::to_string(count)}});
    for (const auto& t : row.terms) {
      kept.insert(CoefficientName(t));
      max_shift = std::max(max_shift, t.shift);
      terms.push_back({{"value", FormatIntLiteral(t.raw, fx.word_bits)},
                       {"operand", std::to_string(t.operand)},
                       {"shift", std::to_string(t.shift)},
                       {"comment", fmt::format("row {}: {} {} = {} * 2^-{}, times {}", r, CoefficientName(t),
                                               Readable(t.value), t.raw, t.frac_bits,
                                               OperandName(t.operand, n))}});
      ++count;
    }
    row_list.push_back({{"index", std::to_string(r)},
                        {"store_shift", std::to_string(row.store_shift)},
                        {"comment", fmt::format("row {}: {}, accumulator {} fraction bits, stored at {}", r,
                                                row_names[r], row.acc_frac_bits, row.out_frac_bits)}});
  }
  begins.push_back({{"value", std::to_string(count)}});
  AddUnrolledRows(fx, n, types, m);
  // Internal invariants of the plan that the C table types rely on.
  bool shifts_fit = max_shift < fx.acc_bits && n + 3 <= 255;
  for (const auto* row : rows) shifts_fit = shifts_fit && row->store_shift >= -128 && row->store_shift <= 127;
  assert(shifts_fit);
  (void)shifts_fit;
  if (count == 0) {
    // Every coefficient is below its resolution: a one-entry table keeps the
    // C valid (C99 has no empty arrays); no row reads it.
    terms.push_back({{"value", "0"}, {"operand", "0"}, {"shift", "0"}, {"comment", "unused: no term"}});
  }
  m["terms"] = terms;
  m["term_table_size"] = std::to_string(terms.size());
  m["rows"] = row_list;
  m["row_count"] = std::to_string(rows.size());
  m["row_begin"] = begins;
  m["row_begin_size"] = std::to_string(begins.size());
  m["row_index_t"] = IndexType(count);
  m["u_store_shift"] = std::to_string(fx.u_row.store_shift);
  m["u_acc_frac_bits"] = std::to_string(fx.u_row.acc_frac_bits);

  // Coefficients of the matrices that no row multiplies by.
  json dropped = json::array();
  auto consider = [&](const std::string& name, double value) {
    if (!kept.count(name)) dropped.push_back({{"text", fmt::format("{} = {}", name, Readable(value))}});
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) consider(fmt::format("ac[{}][{}]", i, j), c.Ac(i, j));
    consider(fmt::format("br[{}]", i), c.Br(i));
    consider(fmt::format("by[{}]", i), c.By(i));
    consider(fmt::format("bv[{}]", i), c.Bv(i));
  }
  for (int j = 0; j < n; ++j) consider(fmt::format("cc[{}]", j), c.Cc(j));
  consider("dr", c.Dr);
  consider("dy", c.Dy);
  for (int i = 0; i < n; ++i) consider(fmt::format("init_per_y[{}]", i), c.init_per_y(i));
  m["dropped"] = dropped;
  m["has_dropped"] = !dropped.empty();
}

}  // namespace

std::string CommentSafe(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (out.size() >= 200) break;
    if (ch >= 0x20 && ch < 0x7f) {
      if (ch == '/' && !out.empty() && out.back() == '*') out += ' ';
      out += ch;
    } else {
      out += '?';
    }
  }
  return out;
}

int StateBytes(Numeric numeric, int order) {
  const int width = numeric == Numeric::kFloat32 ? 4 : numeric == Numeric::kFloat64 ? 8
                    : numeric == Numeric::kQ15     ? 2 : 4;
  // sizeof(<prefix>_state_t) where a type's alignment is its width (the
  // usual ABIs, the Cortex-M4's AAPCS among them). Fixed point: x[order],
  // or one char for a static gain. Floating point: x[order] and the uint8_t
  // fault flag, padded to the alignment of x.
  if (IsFixedPoint(numeric)) return order == 0 ? 1 : width * order;
  return order == 0 ? 1 : (width * order + 1 + width - 1) / width * width;
}

nlohmann::json BuildStateSpaceViewModel(const ViewModelInput& in) {
  const auto& c = *in.controller;
  const int n = c.order();
  const bool fixed = IsFixedPoint(in.numeric);
  json m;
  m["tool_version"] = QLCC_VERSION;
  m["spec_hash"] = in.spec_hash;
  m["spec_name"] = CommentSafe(in.spec_name);
  m["forced"] = in.forced;
  m["prefix"] = in.prefix;
  m["PREFIX"] = Upper(in.prefix);
  m["numeric"] = NumericName(in.numeric);
  m["architecture"] = ArchitectureKeyword(c.architecture);
  m["realization"] = "state space (u = Cc x + Dr r + Dy y; v = sat(u); x+ = Ac x + Br r + By y + Bv v)";
  m["is_fixed"] = fixed;
  m["is_float"] = !fixed;
  const ImplementationSpec::Layout layout = EmittedLayout(in.numeric, in.layout);
  m["unrolled"] = layout == ImplementationSpec::Layout::kUnrolled;
  m["layout"] = LayoutName(layout);
  // File-scope coefficient tables: floating point (its matrices) and the
  // fixed-point tables layout; the unrolled fixed-point step has none.
  m["has_tables"] = !fixed || !m["unrolled"].get<bool>();
  m["sample_time"] = FormatDoubleLiteral(c.sample_time);
  m["sample_time_text"] = Readable(c.sample_time);
  m["order"] = std::to_string(n);
  m["has_states"] = n > 0;
  m["state_bytes"] = std::to_string(StateBytes(in.numeric, n));
  // With an operating point the C's signals are absolute (controller.offsets).
  const SignalOffsets& o = c.offsets;
  const bool offsets = o.any();
  m["has_offsets"] = offsets;
  m["computation_delay"] = in.computation_delay == 1;
  m["u0_text"] = Readable(o.u0);
  m["y0_text"] = Readable(o.y0);
  m["operating_point_source"] = CommentSafe(in.operating_point_source);
  m["u_min_text"] = Readable(offsets ? o.u_min : c.limits.min);
  m["u_max_text"] = Readable(offsets ? o.u_max : c.limits.max);
  m["nan_raw_text"] = offsets ? "the operating point's raw value (R0, Y0 or U0)" : "0";  // fixed point
  m["nan_command_text"] = offsets ? fmt::format("u0 = {}, the operating point's input", Readable(o.u0)) : "0";
  // The README's count; step_cost.h holds the one definition (and the bound).
  m["macs"] = std::to_string(StepMultiplyAccumulates(in.numeric, n, fixed ? in.fixed : nullptr));
  const std::string c_type = fixed ? FixedTypes(in.numeric).signal
                                   : (in.numeric == Numeric::kFloat32 ? "float" : "double");
  m["c_type"] = c_type;

  // Signals and states, with their scaling, for the header comment and README.
  auto scaling = [&](int frac_bits) {
    return fixed ? fmt::format("value = raw * 2^-{} (resolution {}, full scale +-{})", frac_bits,
                               Readable(std::ldexp(1.0, -frac_bits)),
                               Readable(std::ldexp(1.0, in.fixed->word_bits - 1 - frac_bits)))
                 : std::string("real units (no scaling)");
  };
  // Ranges as the C sees them: absolute, with the deviations beside, in the
  // signal's unit (plant.units, "" when not given; ASCII without "*/", so
  // safe in the header's comment too).
  auto range_text = [&](double lo, double hi, double dev_lo, double dev_hi, double offset, const std::string& unit) {
    const std::string u = unit.empty() ? "" : " " + unit;
    if (!offsets) return fmt::format("[{}, {}]{}", Readable(dev_lo), Readable(dev_hi), u);
    return fmt::format("[{}, {}]{}, absolute (deviation [{}, {}] from {}{})", Readable(lo), Readable(hi), u,
                       Readable(dev_lo), Readable(dev_hi), Readable(offset), u);
  };
  json signals = json::array();
  auto add_signal = [&](const char* name, const char* role, double lo, double hi, double dev_lo, double dev_hi,
                        double offset, const std::string& unit, const std::string& source, int frac_bits) {
    signals.push_back({{"name", name},
                       {"role", role},
                       {"c_type", c_type},
                       {"range", range_text(lo, hi, dev_lo, dev_hi, offset, unit)},
                       {"range_source", source},
                       {"scaling", scaling(frac_bits)}});
  };
  add_signal("r", "reference (input)", in.ranges.r.lo + o.y0, in.ranges.r.hi + o.y0, in.ranges.r.lo, in.ranges.r.hi,
             o.y0, in.output_unit, in.ranges.r_source, fixed ? in.fixed->r.frac_bits : 0);
  add_signal("y", "measurement (input)", in.ranges.y.lo + o.y0, in.ranges.y.hi + o.y0, in.ranges.y.lo, in.ranges.y.hi,
             o.y0, in.output_unit, in.ranges.y_source, fixed ? in.fixed->y.frac_bits : 0);
  add_signal("u", "saturated command (output)", o.u_min, o.u_max, c.limits.min, c.limits.max, o.u0, in.input_unit,
             "actuator limits", fixed ? in.fixed->u.frac_bits : 0);
  m["signals"] = signals;
  json states = json::array();
  for (int i = 0; i < n; ++i) {
    json s;
    s["index"] = std::to_string(i);
    s["name"] = i < static_cast<int>(c.state_names.size()) ? CommentSafe(c.state_names[static_cast<size_t>(i)])
                                                            : fmt::format("x{}", i);
    if (fixed) {
      const FixedSignal& fs = in.fixed->states[static_cast<size_t>(i)];
      s["bound"] = Readable(fs.bound);
      s["headroom"] = Readable(fs.headroom);
      s["bound_source"] = CommentSafe(fs.bound_source);
      s["scaling"] = scaling(fs.frac_bits);
    } else {
      s["bound"] = "-";
      s["headroom"] = "-";
      s["bound_source"] = "not needed in floating point";
      s["scaling"] = scaling(0);
    }
    states.push_back(s);
  }
  m["states"] = states;

  // Re-verification figures (README).
  json loop_lines = json::array();
  if (in.loop) {
    const auto& l = *in.loop;
    loop_lines.push_back({{"text", fmt::format("worst |u - u_float64| over the verification runs: {} "
                                               "(limit {}), in '{}' at sample {}",
                                               Readable(l.worst_u_deviation), Readable(l.u_deviation_limit),
                                               l.worst_run, l.worst_step)}});
    for (size_t i = 0; i < l.run_names.size(); ++i) {
      loop_lines.push_back({{"text", fmt::format("run '{}': worst |u - u_float64| = {}", l.run_names[i],
                                                 Readable(l.run_u_deviation[i]))}});
    }
    if (l.poles_checked) {
      loop_lines.push_back({{"text", fmt::format("closed-loop spectral radius: {} with these coefficients, "
                                                 "{} with float64 coefficients",
                                                 fmt::format("{:.9g}", l.spectral_radius_quantized),
                                                 fmt::format("{:.9g}", l.spectral_radius_reference))}});
    }
    if (fixed) {
      loop_lines.push_back({{"text", fmt::format("state stores that saturated: {}", l.state_saturations)}});
    }
  }
  m["loop_lines"] = loop_lines;
  m["has_loop"] = !loop_lines.empty();

  if (fixed) {
    AddFixedModel(in, m);
  } else {
    AddFloatModel(in, m);
  }
  return m;
}

}  // namespace qlcc::codegen
