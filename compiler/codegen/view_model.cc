#include "compiler/codegen/view_model.h"

#include <cmath>

#include <fmt/format.h>

#include "compiler/codegen/manifest.h"
#include "compiler/codegen/number_format.h"

namespace qlcc::codegen {
namespace {

using nlohmann::json;

std::string Upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

// Human-readable number for comments and the README (not for code).
std::string Readable(double v) { return fmt::format("{:.6g}", v); }

bool IsFixed(Numeric n) { return n == Numeric::kQ15 || n == Numeric::kQ31; }

struct TypeNames {
  std::string signal, acc, suffix;  // suffix of the runtime functions
};

TypeNames FixedTypes(Numeric n) {
  if (n == Numeric::kQ15) return {"int16_t", "int32_t", "i16"};
  return {"int32_t", "int64_t", "i32"};
}

std::string OperandExpression(int operand, int order, const char* v_name) {
  if (operand < order) return fmt::format("s->x[{}]", operand);
  if (operand == order) return "r";
  if (operand == order + 1) return "y";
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
  m["ac"] = FloatTable(c.Ac, in.numeric);
  m["br"] = FloatVector(c.Br, in.numeric);
  m["by"] = FloatVector(c.By, in.numeric);
  m["bv"] = FloatVector(c.Bv, in.numeric);
  m["cc"] = FloatVector(c.Cc.transpose(), in.numeric);
  m["init"] = FloatVector(c.init_per_y, in.numeric);
  m["dr"] = FormatReal(c.Dr, in.numeric);
  m["dy"] = FormatReal(c.Dy, in.numeric);
  m["u_min"] = FormatReal(c.limits.min, in.numeric);
  m["u_max"] = FormatReal(c.limits.max, in.numeric);
  // The order of the terms is the arithmetic order of design::ControllerUpdate.
  json u_terms = json::array();
  for (int j = 0; j < n; ++j) {
    u_terms.push_back({{"coef", CoefficientExpression(in.prefix, "cc", 0, j)},
                       {"operand", OperandExpression(j, n, "v")}});
  }
  u_terms.push_back({{"coef", in.prefix + "_dr"}, {"operand", "r"}});
  u_terms.push_back({{"coef", in.prefix + "_dy"}, {"operand", "y"}});
  m["u_terms"] = u_terms;
  json rows = json::array();
  for (int i = 0; i < n; ++i) {
    json terms = json::array();
    for (int j = 0; j < n; ++j) {
      terms.push_back({{"coef", CoefficientExpression(in.prefix, "ac", i, j)},
                       {"operand", OperandExpression(j, n, "v")}});
    }
    terms.push_back({{"coef", CoefficientExpression(in.prefix, "br", i, 0)}, {"operand", "r"}});
    terms.push_back({{"coef", CoefficientExpression(in.prefix, "by", i, 0)}, {"operand", "y"}});
    terms.push_back({{"coef", CoefficientExpression(in.prefix, "bv", i, 0)}, {"operand", "v"}});
    rows.push_back({{"index", std::to_string(i)}, {"terms", terms}});
  }
  m["state_rows"] = rows;
}

// Fixed-point tables are one-dimensional (row-major), one per matrix that
// has a coefficient in use, so no table or entry is left unused.
std::string FlatCoefficientExpression(const std::string& prefix, const std::string& matrix, int row,
                                      int col, int order) {
  const std::string name = matrix == "init" ? "init_per_y" : matrix;
  const int index = matrix == "ac" ? row * order + col : matrix == "cc" ? col : matrix == "dr" || matrix == "dy" ? 0 : row;
  return fmt::format("{}_{}[{}]", prefix, name, index);
}

json FixedTerms(const FixedRow& row, const ViewModelInput& in, int order, const char* v_name) {
  json terms = json::array();
  for (const auto& t : row.terms) {
    std::string operand = OperandExpression(t.operand, order, v_name);
    if (std::string(v_name) == "y0" && t.operand == order + 1) operand = "y0";
    terms.push_back({{"coef", FlatCoefficientExpression(in.prefix, t.matrix, t.row, t.col, order)},
                     {"operand", operand},
                     {"shift", std::to_string(t.shift)}});
  }
  return terms;
}

// Raw coefficient tables: every entry of every matrix, with its format in a
// comment (entries dropped from the step are kept in the table as 0).
void AddFixedModel(const ViewModelInput& in, json& m) {
  const auto& c = *in.controller;
  const auto& fx = *in.fixed;
  const int n = c.order();
  const TypeNames types = FixedTypes(in.numeric);
  m["signal_t"] = types.signal;
  m["acc_t"] = types.acc;
  m["mul_fn"] = "qlcc_mul_rshift_" + types.suffix;
  m["store_fn"] = "qlcc_store_" + types.suffix;
  m["clamp_fn"] = "qlcc_clamp_" + types.suffix;
  m["word_bits"] = std::to_string(fx.word_bits);
  m["acc_bits"] = std::to_string(fx.acc_bits);
  m["r_frac_bits"] = std::to_string(fx.r.frac_bits);
  m["y_frac_bits"] = std::to_string(fx.y.frac_bits);
  m["u_frac_bits"] = std::to_string(fx.u.frac_bits);
  m["u_min_raw"] = FormatIntLiteral(fx.u_min_raw, fx.word_bits);
  m["u_max_raw"] = FormatIntLiteral(fx.u_max_raw, fx.word_bits);

  // Collect the quantized value and format of each coefficient from the rows.
  struct Entry { int64_t raw = 0; int frac = 0; double value = 0.0; bool kept = false; };
  std::map<std::string, std::vector<Entry>> tables;
  auto size_of = [n](const std::string& matrix) {
    if (matrix == "ac") return n * n;
    if (matrix == "dr" || matrix == "dy") return 1;
    return n;
  };
  for (const char* name : {"ac", "br", "by", "bv", "cc", "init", "dr", "dy"}) {
    tables[name].resize(static_cast<size_t>(size_of(name)));
  }
  auto original = [&c](const std::string& matrix, int row, int col) {
    if (matrix == "ac") return c.Ac(row, col);
    if (matrix == "br") return c.Br(row);
    if (matrix == "by") return c.By(row);
    if (matrix == "bv") return c.Bv(row);
    if (matrix == "cc") return c.Cc(col);
    if (matrix == "init") return c.init_per_y(row);
    if (matrix == "dr") return c.Dr;
    return c.Dy;
  };
  for (const char* name : {"ac", "br", "by", "bv", "cc", "init", "dr", "dy"}) {
    const int count = size_of(name);
    for (int k = 0; k < count; ++k) {
      int row = 0, col = 0;
      if (std::string(name) == "ac") { row = k / n; col = k % n; }
      else if (std::string(name) == "cc") { col = k; }
      else if (std::string(name) != "dr" && std::string(name) != "dy") { row = k; }
      tables[name][static_cast<size_t>(k)].value = original(name, row, col);
    }
  }
  auto record = [&](const FixedRow& row) {
    for (const auto& t : row.terms) {
      const size_t k = t.matrix == "ac" ? static_cast<size_t>(t.row * n + t.col)
                       : t.matrix == "cc" ? static_cast<size_t>(t.col)
                       : (t.matrix == "dr" || t.matrix == "dy") ? 0
                                                                : static_cast<size_t>(t.row);
      tables[t.matrix][k] = {t.raw, t.frac_bits, t.value, true};
    }
  };
  record(fx.u_row);
  for (const auto& r : fx.state_rows) record(r);
  for (const auto& r : fx.init_rows) record(r);
  auto entry_json = [&](const Entry& e) {
    const std::string comment =
        e.kept ? fmt::format("{} = {} * 2^-{}", Readable(e.value), e.raw, e.frac)
               : fmt::format("{}: below the resolution, not used", Readable(e.value));
    return json{{"value", FormatIntLiteral(e.raw, fx.word_bits)}, {"comment", comment}};
  };
  json coefficient_tables = json::array();
  for (const char* name : {"ac", "br", "by", "bv", "cc", "dr", "dy", "init"}) {
    const auto& entries = tables[name];
    bool used = false;
    json list = json::array();
    for (const auto& e : entries) {
      used = used || e.kept;
      list.push_back(entry_json(e));
    }
    if (!used) continue;
    const std::string c_name = std::string(name) == "init" ? "init_per_y" : name;
    coefficient_tables.push_back({{"name", in.prefix + "_" + c_name},
                                  {"size", std::to_string(entries.size())},
                                  {"entries", list}});
  }
  m["coefficient_tables"] = coefficient_tables;
  m["u_terms"] = FixedTerms(fx.u_row, in, n, "v");
  m["u_store_shift"] = std::to_string(fx.u_row.store_shift);
  m["u_acc_frac_bits"] = std::to_string(fx.u_row.acc_frac_bits);
  json rows = json::array(), init_rows = json::array();
  for (int i = 0; i < n; ++i) {
    const FixedRow& r = fx.state_rows[static_cast<size_t>(i)];
    rows.push_back({{"index", std::to_string(i)},
                    {"terms", FixedTerms(r, in, n, "v")},
                    {"store_shift", std::to_string(r.store_shift)},
                    {"acc_frac_bits", std::to_string(r.acc_frac_bits)}});
    const FixedRow& ir = fx.init_rows[static_cast<size_t>(i)];
    init_rows.push_back({{"index", std::to_string(i)},
                         {"terms", FixedTerms(ir, in, n, "y0")},
                         {"store_shift", std::to_string(ir.store_shift)}});
  }
  m["state_rows"] = rows;
  m["init_rows"] = init_rows;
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
  return order == 0 ? 1 : width * order;
}

nlohmann::json BuildStateSpaceViewModel(const ViewModelInput& in) {
  const auto& c = *in.controller;
  const int n = c.order();
  const bool fixed = IsFixed(in.numeric);
  json m;
  m["tool_version"] = QLCC_VERSION;
  m["spec_hash"] = in.spec_hash;
  m["spec_name"] = CommentSafe(in.spec_name);
  m["forced"] = in.forced;
  m["prefix"] = in.prefix;
  m["PREFIX"] = Upper(in.prefix);
  m["numeric"] = NumericName(in.numeric);
  m["architecture"] = ArchitectureName(c.architecture);
  m["realization"] = "state space (u = Cc x + Dr r + Dy y; v = sat(u); x+ = Ac x + Br r + By y + Bv v)";
  m["is_fixed"] = fixed;
  m["sample_time"] = FormatDoubleLiteral(c.sample_time);
  m["sample_time_text"] = Readable(c.sample_time);
  m["order"] = std::to_string(n);
  m["has_states"] = n > 0;
  m["state_bytes"] = std::to_string(StateBytes(in.numeric, n));
  m["u_min_text"] = Readable(c.limits.min);
  m["u_max_text"] = Readable(c.limits.max);
  m["macs"] = std::to_string((n + 2) + n * (n + 3));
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
  json signals = json::array();
  signals.push_back({{"name", "r"}, {"role", "reference (input)"}, {"c_type", c_type},
                     {"range", fmt::format("[{}, {}]", Readable(in.ranges.r.lo), Readable(in.ranges.r.hi))},
                     {"range_source", in.ranges.r_source},
                     {"scaling", scaling(fixed ? in.fixed->r.frac_bits : 0)}});
  signals.push_back({{"name", "y"}, {"role", "measurement (input)"}, {"c_type", c_type},
                     {"range", fmt::format("[{}, {}]", Readable(in.ranges.y.lo), Readable(in.ranges.y.hi))},
                     {"range_source", in.ranges.y_source},
                     {"scaling", scaling(fixed ? in.fixed->y.frac_bits : 0)}});
  signals.push_back({{"name", "u"}, {"role", "saturated command (output)"}, {"c_type", c_type},
                     {"range", fmt::format("[{}, {}]", Readable(c.limits.min), Readable(c.limits.max))},
                     {"range_source", "actuator limits"},
                     {"scaling", scaling(fixed ? in.fixed->u.frac_bits : 0)}});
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
