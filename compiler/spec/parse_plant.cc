#include "compiler/spec/parse_plant.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include <cctype>
#include <cstring>
#include <string_view>

namespace qlcc {

namespace {

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

bool AllZero(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
}

// Checks one polynomial of a transfer function; true when it is usable.
bool CheckPolynomial(SpecFieldReader& reader, const std::vector<double>& c,
                     const std::string& pointer, const std::string& role,
                     const std::string& what) {
  if (AllZero(c)) {
    reader.Error(pointer, "zero-polynomial",
                 role == "den" ? fmt::format("zero denominator: the {} is undefined", what)
                               : fmt::format("zero numerator: the {} transfer function is 0", what));
    return false;
  }
  if (c.size() > 1 && c[0] == 0.0) {
    reader.Error(JsonPointerAppend(pointer, std::size_t{0}), "leading-zero",
                 fmt::format("leading coefficient of {} is zero", role),
                 "coefficients are in descending powers of s: drop the leading zeros");
    return false;
  }
  return true;
}

// The order limit (parse_plant.h).
bool CheckOrder(SpecFieldReader& reader, std::size_t order, const std::string& pointer,
                const std::string& what) {
  if (order <= kMaxOrder) return true;
  reader.Error(pointer, "too-large",
               fmt::format("the {} has order {}, qlcc handles orders up to {}", what, order, kMaxOrder),
               "reduce the model (e.g. balanced truncation) to its dominant dynamics");
  return false;
}

// Bounds of a nonlinear expression (parse_plant.h), before GiNaC reads it.
bool CheckExpressionSize(SpecFieldReader& reader, const std::string& text, const std::string& pointer) {
  if (text.size() > kMaxExpressionBytes) {
    reader.Error(pointer, "too-large",
                 fmt::format("the expression is {} bytes long, at most {} are allowed", text.size(),
                             kMaxExpressionBytes),
                 "name repeated subexpressions as parameters or states");
    return false;
  }
  int depth = 0, deepest = 0;
  for (char c : text) {
    if (c == '(') deepest = std::max(deepest, ++depth);
    if (c == ')') --depth;
  }
  if (deepest > kMaxExpressionNesting) {
    reader.Error(pointer, "too-deep",
                 fmt::format("the expression nests parentheses {} deep, at most {} are allowed", deepest,
                             kMaxExpressionNesting),
                 "remove redundant parentheses");
    return false;
  }
  return true;
}

// A real or complex value: a number, or [re, im].
std::optional<std::complex<double>> ParseComplex(SpecFieldReader& reader, const SpecJson& j,
                                                 const std::string& pointer) {
  if (j.is_number()) {
    auto re = reader.Number(j, pointer);
    if (!re) return std::nullopt;
    return std::complex<double>(*re, 0.0);
  }
  if (j.is_array()) {
    auto parts = reader.NumberArray(j, pointer, false);
    if (!parts) return std::nullopt;
    if (parts->size() != 2) {
      reader.Error(pointer, "shape",
                   fmt::format("a complex value is [re, im], got {} numbers", parts->size()));
      return std::nullopt;
    }
    return std::complex<double>((*parts)[0], (*parts)[1]);
  }
  reader.Error(pointer, "type",
               fmt::format("expected a number or [re, im], got {}", JsonTypeName(j)));
  return std::nullopt;
}

// A list of roots whose complex members come in conjugate pairs (so that the
// polynomial has real coefficients).
std::optional<std::vector<std::complex<double>>> ParseRoots(SpecFieldReader& reader,
                                                            const SpecJson& j,
                                                            const std::string& pointer) {
  if (!j.is_array()) {
    reader.Error(pointer, "type",
                 fmt::format("expected an array of roots, got {}", JsonTypeName(j)));
    return std::nullopt;
  }
  std::vector<std::complex<double>> roots;
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto r = ParseComplex(reader, j[i], JsonPointerAppend(pointer, i));
    if (r) {
      roots.push_back(*r);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  std::vector<bool> paired(roots.size(), false);
  for (std::size_t i = 0; i < roots.size(); ++i) {
    if (roots[i].imag() == 0.0 || paired[i]) continue;
    const std::complex<double> wanted = std::conj(roots[i]);
    const double tol = 1e-12 * std::abs(roots[i]);
    bool found = false;
    for (std::size_t k = i + 1; k < roots.size(); ++k) {
      if (!paired[k] && std::abs(roots[k] - wanted) <= tol) {
        paired[k] = paired[i] = true;
        found = true;
        break;
      }
    }
    if (!found) {
      reader.Error(JsonPointerAppend(pointer, i), "conjugate",
                   fmt::format("complex root [{}, {}] has no conjugate [{}, {}] in the list",
                               FormatNumber(roots[i].real()), FormatNumber(roots[i].imag()),
                               FormatNumber(wanted.real()), FormatNumber(wanted.imag())),
                   "a real plant has complex zeros and poles in conjugate pairs: add the conjugate");
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return roots;
}

std::optional<ZpkSpec> ParseZpk(SpecFieldReader& reader, const SpecJson& j,
                                const std::string& pointer) {
  if (!reader.Object(j, pointer, {"zeros", "poles", "gain"}, "plant.zpk")) return std::nullopt;
  ZpkSpec zpk;
  bool ok = true;
  if (const SpecJson* zeros = reader.Optional(j, "zeros")) {
    auto z = ParseRoots(reader, *zeros, JsonPointerAppend(pointer, "zeros"));
    ok = ok && z.has_value();
    if (z) zpk.zeros = *z;
  }
  const SpecJson* poles = reader.Required(j, pointer, "poles");
  std::optional<std::vector<std::complex<double>>> p;
  if (poles != nullptr) p = ParseRoots(reader, *poles, JsonPointerAppend(pointer, "poles"));
  ok = ok && p.has_value();
  if (p) zpk.poles = *p;
  if (p && !CheckOrder(reader, p->size(), JsonPointerAppend(pointer, "poles"), "plant")) ok = false;
  auto gain = reader.RequiredNumber(j, pointer, "gain");
  if (gain && !reader.CheckNonZero(*gain, JsonPointerAppend(pointer, "gain"), "gain")) {
    gain.reset();
  }
  ok = ok && gain.has_value();
  if (gain) zpk.gain = *gain;
  if (ok && zpk.zeros.size() > zpk.poles.size()) {
    reader.Error(JsonPointerAppend(pointer, "zeros"), "improper",
                 fmt::format("improper transfer function: {} zeros but only {} poles",
                             zpk.zeros.size(), zpk.poles.size()),
                 "a physical plant has at least as many poles as zeros");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return zpk;
}

std::optional<lti::StateSpace> ParseSs(SpecFieldReader& reader, const SpecJson& j,
                                       const std::string& pointer) {
  if (!reader.Object(j, pointer, {"A", "B", "C", "D"}, "plant.ss")) return std::nullopt;
  std::optional<std::vector<std::vector<double>>> m[4];
  const char* names[4] = {"A", "B", "C", "D"};
  bool ok = true;
  for (int k = 0; k < 4; ++k) {
    const SpecJson* member = k == 3 ? reader.Optional(j, names[k])
                                    : reader.Required(j, pointer, names[k]);
    if (member == nullptr) {
      ok = ok && k == 3;  // D defaults to [[0]]
      continue;
    }
    m[k] = reader.Matrix(*member, JsonPointerAppend(pointer, names[k]));
    ok = ok && m[k].has_value();
  }
  if (!ok) return std::nullopt;
  auto rows = [](const std::vector<std::vector<double>>& x) { return x.size(); };
  auto cols = [](const std::vector<std::vector<double>>& x) { return x.front().size(); };
  const std::size_t n = rows(*m[0]);
  if (!CheckOrder(reader, n, JsonPointerAppend(pointer, "A"), "plant")) return std::nullopt;
  struct Shape {
    int index;
    std::size_t r, c;
    const char* why;
  };
  const Shape wanted[4] = {{0, n, n, "A is square"},
                           {1, n, 1, "B is a column, one input"},
                           {2, 1, n, "C is a row, one output"},
                           {3, 1, 1, "D is a scalar"}};
  for (const Shape& s : wanted) {
    if (!m[s.index]) continue;
    const auto& x = *m[s.index];
    if (rows(x) != s.r || cols(x) != s.c) {
      reader.Error(JsonPointerAppend(pointer, names[s.index]), "shape",
                   fmt::format("{} is {} x {}, expected {} x {}: {}, for a SISO plant of order {}",
                               names[s.index], rows(x), cols(x), s.r, s.c, s.why, n));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  auto to_eigen = [](const std::vector<std::vector<double>>& x) {
    Eigen::MatrixXd out(x.size(), x.front().size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t k = 0; k < x[i].size(); ++k) out(i, k) = x[i][k];
    }
    return out;
  };
  lti::StateSpace ss;
  ss.A = to_eigen(*m[0]);
  ss.B = to_eigen(*m[1]);
  ss.C = to_eigen(*m[2]);
  ss.D = m[3] ? to_eigen(*m[3]) : Eigen::MatrixXd::Zero(1, 1);
  return ss;
}

// An array of identifier strings (states).
std::optional<std::vector<std::string>> ParseNames(SpecFieldReader& reader, const SpecJson& j,
                                                   const std::string& pointer) {
  if (!j.is_array() || j.empty()) {
    reader.Error(pointer, "type",
                 j.is_array() ? std::string("expected at least one state name")
                              : fmt::format("expected an array of names, got {}", JsonTypeName(j)));
    return std::nullopt;
  }
  std::vector<std::string> names;
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = JsonPointerAppend(pointer, i);
    auto s = reader.String(j[i], p);
    if (!s) {
      ok = false;
      continue;
    }
    if (std::find(names.begin(), names.end(), *s) != names.end()) {
      reader.Error(p, "duplicate-name", fmt::format("state \"{}\" is listed twice", *s));
      ok = false;
    }
    names.push_back(*s);
  }
  if (!ok) return std::nullopt;
  return names;
}

bool IsSymbol(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// An object of name -> finite number, in spec order.
std::optional<std::vector<std::pair<std::string, double>>> ParseNamedValues(
    SpecFieldReader& reader, const SpecJson& j, const std::string& pointer, const char* what) {
  if (!j.is_object()) {
    reader.Error(pointer, "type",
                 fmt::format("{} must be an object of name: number, got {}", what,
                             JsonTypeName(j)));
    return std::nullopt;
  }
  std::vector<std::pair<std::string, double>> out;
  bool ok = true;
  for (const auto& [name, value] : j.items()) {
    const std::string p = JsonPointerAppend(pointer, name);
    if (!IsSymbol(name)) {
      reader.Error(p, "name", fmt::format("\"{}\" is not a symbol name ([A-Za-z][A-Za-z0-9_]*)", name));
      ok = false;
    }
    auto v = reader.Number(value, p);
    if (!v) {
      ok = false;
      continue;
    }
    out.emplace_back(name, *v);
  }
  if (!ok) return std::nullopt;
  return out;
}

// The right-hand sides x_i' = f_i, either an object keyed by state name
// ({"h": "v", ...}, any order) or an array in state order; returned in state
// order. `states` is empty when the states were invalid (no count checks then).
std::optional<std::vector<std::string>> ParseEquations(SpecFieldReader& reader, const SpecJson& j,
                                                       const std::string& pointer,
                                                       const std::vector<std::string>& states) {
  auto read_one = [&](const SpecJson& e, const std::string& p) -> std::optional<std::string> {
    auto s = reader.String(e, p);
    if (s && s->find_first_not_of(" \t") == std::string::npos) {
      reader.Error(p, "empty", "the equation is empty");
      s.reset();
    }
    if (s && !CheckExpressionSize(reader, *s, p)) s.reset();
    return s;
  };
  bool ok = true;
  if (j.is_object()) {
    std::vector<std::optional<std::string>> by_state(states.size());
    for (const auto& [name, e] : j.items()) {
      const std::string p = JsonPointerAppend(pointer, name);
      auto s = read_one(e, p);
      ok = ok && s.has_value();
      auto it = std::find(states.begin(), states.end(), name);
      if (it == states.end()) {
        if (states.empty()) continue;
        const std::string close = ClosestMatch(name, states);
        reader.Error(p, "unknown-name", fmt::format("\"{}\" is not a state", name),
                     close.empty() ? fmt::format("the states are {}", QuotedList(states))
                                   : fmt::format("did you mean \"{}\"?", close));
        ok = false;
        continue;
      }
      by_state[static_cast<std::size_t>(it - states.begin())] = s;
    }
    std::vector<std::string> out;
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (!j.contains(states[i])) {
        reader.Error(pointer, "missing-field",
                     fmt::format("no equation for state \"{}\"", states[i]),
                     "write one equation per state: \"state\": \"its derivative\"");
        ok = false;
      } else if (by_state[i]) {
        out.push_back(*by_state[i]);
      }
    }
    if (!ok || states.empty()) return std::nullopt;
    return out;
  }
  if (!j.is_array()) {
    reader.Error(pointer, "type",
                 fmt::format("expected the equations as an object {{state: derivative}} or an "
                             "array in state order, got {}",
                             JsonTypeName(j)));
    return std::nullopt;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto s = read_one(j[i], JsonPointerAppend(pointer, i));
    ok = ok && s.has_value();
    if (s) out.push_back(*s);
  }
  if (ok && !states.empty() && out.size() != states.size()) {
    reader.Error(pointer, "shape",
                 fmt::format("{} equations for {} states: write one equation per state",
                             out.size(), states.size()));
    ok = false;
  }
  if (!ok || states.empty()) return std::nullopt;
  return out;
}

std::optional<NonlinearPlantSpec> ParseNonlinear(SpecFieldReader& reader, const SpecJson& j,
                                                 const std::string& pointer) {
  if (!reader.Object(j, pointer,
                     {"states", "input", "output", "parameters", "equations", "operating_point",
                      "output_scale"},
                     "plant.nonlinear")) {
    return std::nullopt;
  }
  NonlinearPlantSpec nl;
  bool ok = true;
  auto ptr = [&](const char* key) { return JsonPointerAppend(pointer, key); };
  if (const SpecJson* states = reader.Required(j, pointer, "states")) {
    auto names = ParseNames(reader, *states, ptr("states"));
    if (names) {
      for (std::size_t i = 0; i < names->size(); ++i) {
        if (!IsSymbol((*names)[i])) {
          reader.Error(JsonPointerAppend(ptr("states"), i), "name",
                       fmt::format("\"{}\" is not a symbol name ([A-Za-z][A-Za-z0-9_]*)",
                                   (*names)[i]));
          ok = false;
        }
      }
      nl.states = *names;
      ok = ok && CheckOrder(reader, names->size(), ptr("states"), "nonlinear plant");
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (const SpecJson* input = reader.Required(j, pointer, "input")) {
    auto s = reader.String(*input, ptr("input"));
    if (s && !IsSymbol(*s)) {
      reader.Error(ptr("input"), "name",
                   fmt::format("\"{}\" is not a symbol name ([A-Za-z][A-Za-z0-9_]*)", *s));
      s.reset();
    } else if (s && std::find(nl.states.begin(), nl.states.end(), *s) != nl.states.end()) {
      reader.Error(ptr("input"), "duplicate-name",
                   fmt::format("the input \"{}\" is also a state", *s));
      s.reset();
    }
    ok = ok && s.has_value();
    if (s) nl.input = *s;
  } else {
    ok = false;
  }
  if (const SpecJson* output = reader.Required(j, pointer, "output")) {
    auto s = reader.String(*output, ptr("output"));
    if (s && s->find_first_not_of(" \t") == std::string::npos) {
      reader.Error(ptr("output"), "empty", "the output expression is empty");
      s.reset();
    }
    if (s && !CheckExpressionSize(reader, *s, ptr("output"))) s.reset();
    ok = ok && s.has_value();
    if (s) nl.output = *s;
  } else {
    ok = false;
  }
  if (const SpecJson* equations = reader.Required(j, pointer, "equations")) {
    auto eqs = ParseEquations(reader, *equations, ptr("equations"), nl.states);
    if (eqs) {
      nl.equations = *eqs;
      nl.equations_keyed_by_state = equations->is_object();
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (const SpecJson* parameters = reader.Optional(j, "parameters")) {
    auto values = ParseNamedValues(reader, *parameters, ptr("parameters"), "parameters");
    if (values) {
      for (const auto& [name, value] : *values) {
        if (std::find(nl.states.begin(), nl.states.end(), name) != nl.states.end() ||
            name == nl.input) {
          reader.Error(JsonPointerAppend(ptr("parameters"), name), "duplicate-name",
                       fmt::format("parameter \"{}\" has the name of a state or the input", name));
          ok = false;
        }
      }
      nl.parameters = *values;
    } else {
      ok = false;
    }
  }
  if (const SpecJson* op = reader.Optional(j, "operating_point")) {
    auto values = ParseNamedValues(reader, *op, ptr("operating_point"), "operating_point");
    if (values) {
      std::vector<std::string> known = nl.states;
      if (!nl.input.empty()) known.push_back(nl.input);
      for (const auto& [name, value] : *values) {
        if (std::find(known.begin(), known.end(), name) == known.end()) {
          const std::string close = ClosestMatch(name, known);
          reader.Error(JsonPointerAppend(ptr("operating_point"), name), "unknown-name",
                       fmt::format("\"{}\" is neither a state nor the input", name),
                       close.empty() ? fmt::format("the operating point gives values of {}",
                                                   QuotedList(known))
                                     : fmt::format("did you mean \"{}\"?", close));
          ok = false;
        }
      }
      nl.operating_point = *values;
    } else {
      ok = false;
    }
  }
  if (auto scale = reader.OptionalNumber(j, pointer, "output_scale")) {
    if (reader.CheckNonZero(*scale, ptr("output_scale"), "output_scale")) {
      nl.output_scale = *scale;
    } else {
      ok = false;
    }
  } else if (reader.Optional(j, "output_scale") != nullptr) {
    ok = false;
  }
  if (!ok) return std::nullopt;
  return nl;
}

}  // namespace

std::optional<lti::TransferFunction> ParseTransferFunctionSpec(SpecFieldReader& reader,
                                                                const SpecJson& j,
                                                                const std::string& pointer,
                                                                const std::string& what) {
  if (!reader.Object(j, pointer, {"num", "den"}, what + ".tf")) return std::nullopt;
  std::optional<std::vector<double>> num, den;
  if (const SpecJson* n = reader.Required(j, pointer, "num", "numerator coefficients")) {
    num = reader.NumberArray(*n, JsonPointerAppend(pointer, "num"), false);
  }
  if (const SpecJson* d = reader.Required(j, pointer, "den", "denominator coefficients")) {
    den = reader.NumberArray(*d, JsonPointerAppend(pointer, "den"), false);
  }
  const bool num_ok = num && CheckPolynomial(reader, *num, JsonPointerAppend(pointer, "num"), "num", what);
  const bool den_ok = den && CheckPolynomial(reader, *den, JsonPointerAppend(pointer, "den"), "den", what);
  if (!num_ok || !den_ok) return std::nullopt;
  if (!CheckOrder(reader, den->size() - 1, JsonPointerAppend(pointer, "den"), what)) return std::nullopt;
  if (num->size() > den->size()) {
    reader.Error(JsonPointerAppend(pointer, "num"), "improper",
                 fmt::format("improper transfer function: numerator degree {} exceeds "
                             "denominator degree {}",
                             num->size() - 1, den->size() - 1),
                 what == "plant" ? "a physical plant has deg num <= deg den"
                                 : "an improper controller cannot be realized: add a fast pole");
    return std::nullopt;
  }
  lti::TransferFunction tf;
  tf.num = ToVector(*num);
  tf.den = ToVector(*den);
  return tf;
}

namespace {

// A unit's name as written in a table heading, an axis label, the emitted
// README and the emitted header's comments (which are ASCII): ASCII letters,
// digits, spaces and the signs of unit names; nothing that Markdown ('_',
// '*', '|'), SVG, PLplot's text escapes ('#') or a C comment would read, and
// no control character (a NUL would cut a label short).
bool IsUnitName(const std::string& text) {
  if (text.empty() || text.size() > kMaxUnitNameBytes || text.front() == ' ' || text.back() == ' ') return false;
  for (unsigned char c : text) {
    if (c < 0x80 &&
        (std::isalnum(c) || std::string_view(" /^.%()-+").find(static_cast<char>(c)) != std::string_view::npos))
      continue;
    return false;
  }
  return true;  // no '*': no comment delimiter
}

std::optional<PlantSpec::Units> ParseUnits(SpecFieldReader& reader, const SpecJson& j, const std::string& pointer) {
  if (!reader.Object(j, pointer, {"input", "output", "time"}, "plant.units")) return std::nullopt;
  PlantSpec::Units units;
  bool ok = true;
  for (const char* key : {"input", "output", "time"}) {
    const SpecJson* v = reader.Optional(j, key);
    if (!v) continue;
    const std::string p = JsonPointerAppend(pointer, key);
    auto text = reader.String(*v, p);
    if (!text) {
      ok = false;
      continue;
    }
    if (std::string_view(key) == "time") {
      if (*text != "s") {
        reader.Error(p, "unit",
                     fmt::format("the time unit is \"{}\", but qlcc's times are in seconds (sample_time_s, "
                                 "settling_time_s, the model's s)",
                                 *text),
                     "give the model with time in seconds and \"time\": \"s\", or leave \"time\" out");
        ok = false;
      }
      continue;
    }
    if (!IsUnitName(*text)) {
      reader.Error(p, "unit",
                   fmt::format("\"{}\" is not a unit name: up to {} ASCII letters, digits, spaces and "
                               "/ ^ . % ( ) - +, not starting or ending with a space",
                               *text, kMaxUnitNameBytes),
                   "e.g. \"mm\", \"V\", \"rad/s\", \"m/s^2\", \"um\" for micrometres");
      ok = false;
      continue;
    }
    (std::string_view(key) == "input" ? units.input : units.output) = *text;
  }
  if (!ok) return std::nullopt;
  return units;
}

}  // namespace

std::optional<PlantSpec> ParsePlantSpec(SpecFieldReader& reader, const SpecJson& j,
                                        const std::string& pointer) {
  const std::vector<std::string> forms = {"tf", "zpk", "ss", "nonlinear"};
  if (!reader.Object(j, pointer, {"tf", "zpk", "ss", "nonlinear", "operating_point", "uncertainty", "units"}, "plant"))
    return std::nullopt;
  std::vector<std::string> given;
  for (const std::string& f : forms) {
    if (j.contains(f)) given.push_back(f);
  }
  if (given.empty()) {
    // Unknown keys were reported already; say what is missing only when the
    // object gives nothing at all, or only unknown keys.
    reader.Error(pointer, "missing-field", "the plant needs one of \"tf\", \"zpk\", \"ss\" or \"nonlinear\"",
                 "e.g. \"plant\": {\"tf\": {\"num\": [1], \"den\": [1, 2, 1]}}");
    return std::nullopt;
  }
  if (given.size() > 1) {
    reader.Error(JsonPointerAppend(pointer, given[1]), "exclusive",
                 fmt::format("the plant is given more than once, as {}: give exactly one form",
                             QuotedList(given, "and")));
    return std::nullopt;
  }
  PlantSpec plant;
  const std::string p = JsonPointerAppend(pointer, given[0]);
  const SpecJson& body = j.at(given[0]);
  if (given[0] == "tf") {
    auto tf = ParseTransferFunctionSpec(reader, body, p, "plant");
    if (!tf) return std::nullopt;
    plant.kind = PlantSpec::Kind::kTf;
    plant.tf = *tf;
  } else if (given[0] == "zpk") {
    auto zpk = ParseZpk(reader, body, p);
    if (!zpk) return std::nullopt;
    plant.kind = PlantSpec::Kind::kZpk;
    plant.zpk = *zpk;
  } else if (given[0] == "ss") {
    auto ss = ParseSs(reader, body, p);
    if (!ss) return std::nullopt;
    plant.kind = PlantSpec::Kind::kSs;
    plant.ss = *ss;
  } else {
    auto nl = ParseNonlinear(reader, body, p);
    if (!nl) return std::nullopt;
    plant.kind = PlantSpec::Kind::kNonlinear;
    plant.nonlinear = *nl;
  }
  if (const SpecJson* u = reader.Optional(j, "units")) {
    auto units = ParseUnits(reader, *u, JsonPointerAppend(pointer, "units"));
    if (!units) return std::nullopt;
    plant.units = *units;
  }
  if (const SpecJson* op = reader.Optional(j, "operating_point")) {
    const std::string po = JsonPointerAppend(pointer, "operating_point");
    if (plant.kind == PlantSpec::Kind::kNonlinear) {
      reader.Error(po, "operating-point-of-nonlinear-plant",
                   "a nonlinear plant's operating point is its equilibrium, which qlcc solves: u0 and y0 "
                   "cannot be given",
                   "give the states you know in /plant/nonlinear/operating_point (e.g. {\"h\": 0.02})");
      return std::nullopt;
    }
    if (!reader.Object(*op, po, {"u0", "y0"}, "plant.operating_point")) return std::nullopt;
    auto u0 = reader.RequiredNumber(*op, po, "u0");
    auto y0 = reader.RequiredNumber(*op, po, "y0");
    if (!u0 || !y0) return std::nullopt;
    plant.operating_point = OperatingPointSpec{*u0, *y0};
  }
  if (const SpecJson* u = reader.Optional(j, "uncertainty")) {
    const std::string pu = JsonPointerAppend(pointer, "uncertainty");
    if (plant.kind == PlantSpec::Kind::kNonlinear) {
      if (!reader.Object(*u, pu, {"gain", "operating_point"}, "plant.uncertainty")) return std::nullopt;
      if (!u->contains("gain") && !u->contains("operating_point")) {
        reader.Error(pu, "missing-field", "plant.uncertainty of a nonlinear plant needs \"operating_point\"",
                     "give \"operating_point\": {\"<name>\": [lo, hi]} for a value the operating point gives");
        return std::nullopt;
      }
      if (u->contains("gain")) {
        reader.Error(JsonPointerAppend(pu, "gain"), "not-applicable",
                     "a nonlinear plant's uncertainty is a range of its operating point; a gain factor is for "
                     "linear plants, and ranges on parameters are not supported",
                     "give \"operating_point\": {\"<name>\": [lo, hi]} for a value the operating point gives");
        return std::nullopt;
      }
      const std::string po = JsonPointerAppend(pu, "operating_point");
      const SpecJson& op = u->at("operating_point");
      if (!op.is_object() || op.size() != 1) {
        reader.Error(po, "type", "plant.uncertainty.operating_point is an object with one name and its range",
                     "e.g. {\"h\": [0.015, 0.025]}");
        return std::nullopt;
      }
      const std::string name = op.begin().key();
      const std::string pn = JsonPointerAppend(po, name);
      const auto& given = plant.nonlinear->operating_point;
      const auto nominal = std::find_if(given.begin(), given.end(), [&](const auto& kv) { return kv.first == name; });
      if (nominal == given.end()) {
        reader.Error(pn, "unknown-name", fmt::format("\"{}\" is not a value the operating point gives", name),
                     "range a name of plant.nonlinear.operating_point, whose value is the nominal one");
        return std::nullopt;
      }
      auto range = reader.Range(op.begin().value(), pn);
      if (!range) return std::nullopt;
      if (!(range->first < range->second) || !(range->first <= nominal->second && nominal->second <= range->second)) {
        reader.Error(
            pn, "range",
            fmt::format("the range [{}, {}] of {} must hold its nominal value {} and be wider than a point",
                        FormatNumber(range->first), FormatNumber(range->second), name, FormatNumber(nominal->second)),
            "the operating point as given is the nominal one");
        return std::nullopt;
      }
      plant.operating_range = PlantSpec::OperatingRange{name, range->first, range->second, pn};
      return plant;
    }
    if (u->is_object() && u->contains("operating_point")) {
      reader.Error(JsonPointerAppend(pu, "operating_point"), "not-applicable",
                   "a range of operating points is for a plant given by its equations (plant.nonlinear): a linear "
                   "model is the same at every operating point",
                   "give the plant as equations, or the range of its gain as \"gain\": [lo, hi]");
      return std::nullopt;
    }
    if (!reader.Object(*u, pu, {"gain"}, "plant.uncertainty")) return std::nullopt;
    const SpecJson* g = reader.Required(*u, pu, "gain", "the range [lo, hi] of a factor on the plant");
    if (!g) return std::nullopt;
    const std::string pg = JsonPointerAppend(pu, "gain");
    auto range = reader.Range(*g, pg);
    if (!range) return std::nullopt;
    if (!(range->first > 0.0) || !(range->first <= 1.0 && 1.0 <= range->second)) {
      reader.Error(pg, "range",
                   fmt::format("the gain range [{}, {}] must hold the nominal plant's 1 and be positive",
                               FormatNumber(range->first), FormatNumber(range->second)),
                   "the plant as given is the nominal one: e.g. [0.7, 1.3] for +-30 %");
      return std::nullopt;
    }
    plant.gain_range = *range;
  }
  return plant;
}

}  // namespace qlcc
