#include "compiler/spec/nonlinear_plant.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/spec/compiled_expression.h"

namespace qlcc {
namespace {

// Functions an equation may call: GiNaC's reader knows them and
// CompiledExpression evaluates them and their derivatives (sqrt and pow
// become powers).
const std::set<std::string>& AllowedFunctions() {
  static const std::set<std::string> kFunctions = {
      "sin",  "cos",  "tan",   "asin",  "acos",  "atan", "sinh", "cosh", "tanh",
      "asinh", "acosh", "atanh", "exp", "log", "sqrt", "abs", "pow"};
  return kFunctions;
}
std::string AllowedFunctionList() {
  std::string list;
  for (const std::string& f : AllowedFunctions()) list += (list.empty() ? "" : " ") + f;
  return list;
}
// Literals of GiNaC's reader: they win over the symbol table, so no declared
// name may take them.
const std::set<std::string> kReservedNames = {"I", "Pi", "Euler", "Catalan"};

std::string Print(const GiNaC::ex& e) {
  std::ostringstream out;
  out << e;
  return out.str();
}

// RFC 6901 escaping of one reference token.
std::string PointerToken(const std::string& name) {
  std::string token;
  for (char c : name) {
    if (c == '~') token += "~0";
    else if (c == '/') token += "~1";
    else token += c;
  }
  return token;
}

void AddError(Diagnostics* diagnostics, std::string pointer, std::string code, std::string message,
              std::string hint = "") {
  diagnostics->Add(Diagnostic{Severity::kError, std::move(code), std::move(pointer), std::move(message),
                              std::move(hint)});
}

bool HasErrors(const Diagnostics& diagnostics) {
  return std::any_of(diagnostics.items().begin(), diagnostics.items().end(),
                     [](const Diagnostic& d) { return d.severity == Severity::kError; });
}

// A name GiNaC's lexer reads as one identifier: a letter, then letters,
// digits or underscores.
bool IsIdentifier(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Tokens as GiNaC's lexer splits the text (identifiers, numbers, one-character
// operators), with their positions, so that errors can name a column: GiNaC's
// parse_error always reports column 0.
struct Token {
  enum class Kind { kIdentifier, kNumber, kOperator };
  Kind kind;
  std::string text;
  std::size_t begin = 0;  // 0-based offset
  std::size_t end = 0;    // one past the last character
};

struct LexicalError {
  std::size_t column = 0;  // 1-based
  std::string code;
  std::string message;
  std::string hint;
};

std::optional<LexicalError> Tokenize(const std::string& text, std::vector<Token>* tokens) {
  std::size_t k = 0;
  const auto at = [&](std::size_t j) { return j < text.size() ? text[j] : '\0'; };
  while (k < text.size()) {
    const unsigned char c = text[k];
    if (std::isspace(c)) {
      ++k;
      continue;
    }
    const std::size_t begin = k;
    if (std::isalpha(c)) {
      while (std::isalnum(static_cast<unsigned char>(at(k))) || at(k) == '_') ++k;
      tokens->push_back({Token::Kind::kIdentifier, text.substr(begin, k - begin), begin, k});
      continue;
    }
    if (std::isdigit(c) || c == '.') {
      int dots = 0, digits = 0;
      while (std::isdigit(static_cast<unsigned char>(at(k))) || at(k) == '.') {
        (at(k) == '.' ? dots : digits) += 1;
        ++k;
      }
      bool ok = dots <= 1 && digits > 0;
      if (ok && (at(k) == 'e' || at(k) == 'E')) {
        ++k;
        if (at(k) == '+' || at(k) == '-') ++k;
        if (!std::isdigit(static_cast<unsigned char>(at(k)))) ok = false;
        while (std::isdigit(static_cast<unsigned char>(at(k)))) ++k;
      }
      if (!ok)
        return LexicalError{begin + 1, "nonlinear-syntax",
                            fmt::format("malformed number \"{}\"", text.substr(begin, k - begin)),
                            "write numbers as 12, 0.5, 1.5e-3"};
      tokens->push_back({Token::Kind::kNumber, text.substr(begin, k - begin), begin, k});
      continue;
    }
    if (std::string("+-*/^(),").find(static_cast<char>(c)) != std::string::npos) {
      tokens->push_back({Token::Kind::kOperator, std::string(1, static_cast<char>(c)), begin, k + 1});
      ++k;
      continue;
    }
    std::string shown = c >= 0x20 && c < 0x7f ? fmt::format("'{}'", static_cast<char>(c))
                                             : fmt::format("byte 0x{:02x}", static_cast<unsigned>(c));
    return LexicalError{begin + 1, "nonlinear-syntax", fmt::format("unexpected character {}", shown),
                        "expressions use names, numbers, + - * / ^ ( ) and function calls such as exp(x); "
                        "a derivative is written as the equation of its state, not with '"};
  }
  return std::nullopt;
}

// The names an expression may use, with the GiNaC object each stands for.
struct SymbolTable {
  GiNaC::symtab table;
  std::string what;  // "a state, the input or a parameter", for the hint
};

// Parses one expression. Errors carry the column: lexical ones from our
// scan, grammatical ones from the stream position where GiNaC's parser
// stopped (its lexer has read the offending token plus one character).
std::optional<GiNaC::ex> ParseExpression(const std::string& text, const SymbolTable& symbols,
                                         const std::string& pointer, Diagnostics* diagnostics) {
  const auto fail = [&](std::size_t column, std::string code, const std::string& message, std::string hint) {
    AddError(diagnostics, pointer, std::move(code),
             fmt::format("{} at column {} of \"{}\"", message, column, text), std::move(hint));
    return std::nullopt;
  };
  std::vector<Token> tokens;
  if (auto error = Tokenize(text, &tokens)) return fail(error->column, error->code, error->message, error->hint);
  if (tokens.empty()) {
    AddError(diagnostics, pointer, "nonlinear-syntax", "the expression is empty");
    return std::nullopt;
  }
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const Token& t = tokens[k];
    if (t.kind != Token::Kind::kIdentifier) continue;
    const bool is_call = k + 1 < tokens.size() && tokens[k + 1].text == "(";
    if (is_call) {
      if (!AllowedFunctions().count(t.text))
        return fail(t.begin + 1, "unknown-function", fmt::format("unknown function \"{}\"", t.text),
                    "available functions: " + AllowedFunctionList());
    } else if (!symbols.table.count(t.text) && t.text != "Pi" && t.text != "Euler") {
      return fail(t.begin + 1, "unknown-symbol", fmt::format("unknown symbol \"{}\"", t.text),
                  fmt::format("an expression here may use {}", symbols.what));
    }
  }
  GiNaC::parser reader(symbols.table, /*strict=*/true);
  std::istringstream in(text);
  try {
    return reader(in);
  } catch (const GiNaC::parse_error& e) {
    in.clear();
    const std::streamoff position = static_cast<std::streamoff>(in.tellg());
    const std::streamoff stopped = position < 0 ? static_cast<std::streamoff>(text.size()) : position;
    std::string what = e.what();
    // "GiNaC: parse error at line 0, column 0: expected ')', got: EOF\n[...]"
    if (auto colon = what.find("column 0: "); colon != std::string::npos) what = what.substr(colon + 10);
    if (auto newline = what.find('\n'); newline != std::string::npos) what = what.substr(0, newline);
    std::size_t column = text.size() + 1;  // "got: EOF": just past the end
    if (what.find("got: EOF") != std::string::npos) {
      what = what.substr(0, what.find(", got: EOF")) + " but the expression ends";
    } else {
      for (const Token& t : tokens)
        if (std::min<std::streamoff>(t.end + 1, static_cast<std::streamoff>(text.size())) <= stopped) column = t.begin + 1;
    }
    return fail(column, "nonlinear-syntax", "syntax error: " + what, "");
  } catch (const GiNaC::pole_error&) {
    AddError(diagnostics, pointer, "not-finite", fmt::format("division by zero in \"{}\"", text));
    return std::nullopt;
  } catch (const std::exception& e) {
    AddError(diagnostics, pointer, "nonlinear-syntax", fmt::format("cannot read \"{}\": {}", text, e.what()));
    return std::nullopt;
  }
}

// Substitutes the parameter values; a division by zero that appears only
// then (1/(a - b) with a = b) is an error.
std::optional<GiNaC::ex> Substitute(const GiNaC::ex& e, const GiNaC::exmap& values, const std::string& pointer,
                                    const std::string& text, Diagnostics* diagnostics) {
  try {
    return e.subs(values);
  } catch (const GiNaC::pole_error&) {
    AddError(diagnostics, pointer, "not-finite",
             fmt::format("division by zero in \"{}\" with the parameter values", text),
             "check the parameters it divides by");
    return std::nullopt;
  }
}

// The innermost subexpression of `e` that is not finite at `values` while
// all its operands are: "h^(-2)" for (i/h)^2 at h = 0.
GiNaC::ex FirstNonFinite(const GiNaC::ex& e, const std::vector<GiNaC::ex>& variables, const double* values) {
  for (std::size_t k = 0; k < e.nops(); ++k) {
    const GiNaC::ex operand = e.op(k);
    double v = 0.0;
    try {
      v = CompiledExpression::Compile(operand, variables).Evaluate(values);
    } catch (const NumericalError&) {
      continue;
    }
    if (!std::isfinite(v)) return FirstNonFinite(operand, variables, values);
  }
  return e;
}

std::string DescribePoint(const NonlinearPlant& plant, const double* values) {
  std::string text;
  for (int k = 0; k < plant.order(); ++k)
    text += fmt::format("{}{} = {:.6g}", text.empty() ? "" : ", ", plant.state_names[k], values[k]);
  return text + fmt::format(", {} = {:.6g}", plant.input_name, values[plant.order()]);
}

std::string EquationPointer(const NonlinearPlant& plant, int i, const NonlinearPlantOptions& options) {
  return options.pointer + "/equations/" +
         (plant.equations_keyed_by_state ? PointerToken(plant.state_names[i]) : std::to_string(i));
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

// The residual scale of f_i: the sum of the magnitudes of its terms (a sum
// that cancels at the equilibrium is measured against what cancels).
struct Equation {
  CompiledExpression value;
  std::vector<CompiledExpression> terms;
  double Scale(const double* values) const {
    double scale = 0.0;
    for (const CompiledExpression& t : terms) scale += std::abs(t.Evaluate(values));
    return scale;
  }
};

}  // namespace

std::vector<GiNaC::ex> NonlinearPlant::variables() const {
  std::vector<GiNaC::ex> all = states;
  all.push_back(input);
  return all;
}

std::optional<NonlinearPlant> ParseNonlinearPlant(const NonlinearPlantSpec& spec, Diagnostics* diagnostics,
                                                  const NonlinearPlantOptions& options) {
  const std::size_t errors_before = diagnostics->items().size();
  const std::string& base = options.pointer;
  NonlinearPlant plant;
  plant.state_names = spec.states;
  plant.input_name = spec.input;
  plant.parameters = spec.parameters;
  plant.output_scale = spec.output_scale;
  plant.equations_keyed_by_state = spec.equations_keyed_by_state;

  // Names: identifiers, not reserved, unique across states, input, parameters.
  std::set<std::string> seen;
  const auto check_name = [&](const std::string& name, const std::string& pointer, const char* role) {
    if (!IsIdentifier(name)) {
      AddError(diagnostics, pointer, "bad-name", fmt::format("\"{}\" is not a valid {} name", name, role),
               "a name is a letter followed by letters, digits or underscores");
    } else if (kReservedNames.count(name) || AllowedFunctions().count(name)) {
      AddError(diagnostics, pointer, "bad-name",
               fmt::format("\"{}\" cannot name a {}: it is a constant or function of the expression language",
                           name, role),
               "choose another name");
    } else if (!seen.insert(name).second) {
      AddError(diagnostics, pointer, "duplicate-name", fmt::format("the name \"{}\" is declared twice", name),
               "states, the input and parameters need distinct names");
    }
  };
  if (spec.states.empty()) AddError(diagnostics, base + "/states", "missing", "the plant has no states");
  for (std::size_t k = 0; k < spec.states.size(); ++k)
    check_name(spec.states[k], fmt::format("{}/states/{}", base, k), "state");
  check_name(spec.input, base + "/input", "input");
  for (const auto& [name, value] : spec.parameters) {
    const std::string pointer = base + "/parameters/" + PointerToken(name);
    check_name(name, pointer, "parameter");
    if (!std::isfinite(value)) AddError(diagnostics, pointer, "not-finite", "the parameter value is not finite");
  }
  if (!std::isfinite(spec.output_scale) || spec.output_scale == 0.0)
    AddError(diagnostics, base + "/output_scale", "range", "output_scale must be finite and non-zero",
             "e.g. 1000 to measure metres in millimetres");
  if (spec.equations.size() != spec.states.size()) {
    AddError(diagnostics, base + "/equations", "equation-count",
             fmt::format("{} equations for {} states", spec.equations.size(), spec.states.size()),
             "give one derivative equation per state");
  }
  if (diagnostics->items().size() != errors_before) return std::nullopt;

  // Symbols: real, so that GiNaC simplifies abs() and conjugates.
  SymbolTable dynamics{{}, "a state, the input or a parameter"};
  SymbolTable output_symbols{{}, "a state, the input or a parameter"};
  GiNaC::exmap parameter_values;
  for (const std::string& name : spec.states) {
    plant.states.push_back(GiNaC::realsymbol(name));
    dynamics.table[name] = plant.states.back();
  }
  plant.input = GiNaC::realsymbol(spec.input);
  dynamics.table[spec.input] = plant.input;
  for (const auto& [name, value] : spec.parameters) {
    GiNaC::realsymbol p(name);
    dynamics.table[name] = p;
    parameter_values[p] = GiNaC::numeric(value);
  }
  output_symbols.table = dynamics.table;

  const int n = plant.order();
  plant.derivatives.resize(n);
  plant.derivatives_symbolic.resize(n);
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    const std::string pointer = EquationPointer(plant, i, options);
    const std::string& text = spec.equations[i];
    if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); })) {
      AddError(diagnostics, pointer, "missing-equation", fmt::format("the state \"{}\" has no equation", spec.states[i]),
               fmt::format("give its derivative, e.g. \"{}\": \"...\"", spec.states[i]));
      ok = false;
      continue;
    }
    auto parsed = ParseExpression(text, dynamics, pointer, diagnostics);
    if (!parsed) {
      ok = false;
      continue;
    }
    plant.derivatives_symbolic[i] = *parsed;
    auto numeric = Substitute(*parsed, parameter_values, pointer, text, diagnostics);
    if (!numeric) {
      ok = false;
      continue;
    }
    plant.derivatives[i] = *numeric;
  }
  if (auto parsed = ParseExpression(spec.output, output_symbols, base + "/output", diagnostics)) {
    plant.output_symbolic = *parsed;
    if (auto numeric = Substitute(*parsed, parameter_values, base + "/output", spec.output, diagnostics)) {
      plant.output = *numeric;
      const bool depends_on_state = std::any_of(plant.states.begin(), plant.states.end(),
                                                [&](const GiNaC::ex& x) { return plant.output.has(x); });
      if (!depends_on_state) {
        AddError(diagnostics, base + "/output", "output-constant",
                 fmt::format("the output \"{}\" depends on no state", spec.output),
                 "the output is the measured quantity, e.g. the name of a state");
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (!ok) return std::nullopt;
  return plant;
}

std::optional<OperatingPoint> SolveOperatingPoint(const NonlinearPlant& plant,
                                                  const std::vector<std::pair<std::string, double>>& given,
                                                  Diagnostics* diagnostics, const NonlinearPlantOptions& options) {
  const int n = plant.order();
  const std::string pointer = options.pointer + "/operating_point";
  std::vector<std::string> names = plant.state_names;
  names.push_back(plant.input_name);

  // Which of the n + 1 variables are given.
  std::vector<double> point(n + 1, 0.0);
  std::vector<bool> is_given(n + 1, false);
  bool ok = true;
  for (const auto& [name, value] : given) {
    const auto it = std::find(names.begin(), names.end(), name);
    const std::string entry = pointer + "/" + PointerToken(name);
    if (it == names.end()) {
      AddError(diagnostics, entry, "operating-point-name",
               fmt::format("\"{}\" is neither a state nor the input", name),
               fmt::format("the operating point may give {}", JoinNames(names)));
      ok = false;
    } else if (!std::isfinite(value)) {
      AddError(diagnostics, entry, "not-finite", "the value is not finite");
      ok = false;
    } else {
      point[it - names.begin()] = value;
      is_given[it - names.begin()] = true;
    }
  }
  if (!ok) return std::nullopt;
  std::vector<int> unknown;
  std::vector<std::string> given_names, unknown_names;
  for (int k = 0; k <= n; ++k) {
    (is_given[k] ? given_names : unknown_names).push_back(names[k]);
    if (!is_given[k]) unknown.push_back(k);
  }
  if (static_cast<int>(unknown.size()) != n) {
    AddError(diagnostics, pointer, "operating-point-count",
             fmt::format("the operating point gives {} value{} ({}) where exactly one of {} is needed: "
                         "the {} equations then fix the other {}",
                         given_names.size(), given_names.size() == 1 ? "" : "s",
                         given_names.empty() ? "none" : JoinNames(given_names), JoinNames(names), n, n),
             "give one state or the input, e.g. the output state at its set point");
    return std::nullopt;
  }

  // Compiled equations, their term scales, and the Jacobian w.r.t. the unknowns.
  const std::vector<GiNaC::ex> variables = plant.variables();
  std::vector<Equation> equations(n);
  std::vector<std::vector<CompiledExpression>> jacobian(n, std::vector<CompiledExpression>(n));
  try {
    for (int i = 0; i < n; ++i) {
      const GiNaC::ex& f = plant.derivatives[i];
      equations[i].value = CompiledExpression::Compile(f, variables);
      if (GiNaC::is_a<GiNaC::add>(f)) {
        for (std::size_t k = 0; k < f.nops(); ++k)
          equations[i].terms.push_back(CompiledExpression::Compile(f.op(k), variables));
      } else {
        equations[i].terms.push_back(equations[i].value);
      }
      for (int j = 0; j < n; ++j)
        jacobian[i][j] = CompiledExpression::Compile(f.diff(GiNaC::ex_to<GiNaC::symbol>(variables[unknown[j]])),
                                                     variables);
    }
  } catch (const NumericalError& e) {
    AddError(diagnostics, options.pointer + "/equations", "not-evaluable", e.what(), e.hint());
    return std::nullopt;
  }

  const auto residuals = [&](const std::vector<double>& values, Eigen::VectorXd* f) {
    for (int i = 0; i < n; ++i) (*f)(i) = equations[i].value.Evaluate(values.data());
    return f->allFinite();
  };
  const auto converged = [&](const std::vector<double>& values, const Eigen::VectorXd& f) {
    for (int i = 0; i < n; ++i)
      if (std::abs(f(i)) > options.newton_tolerance * equations[i].Scale(values.data())) return false;
    return true;
  };

  enum class Failure { kNone, kNotFinite, kSingular, kNoConvergence };
  Failure last_failure = Failure::kNone;
  int non_finite_starts = 0, singular_starts = 0;
  double best_residual = std::numeric_limits<double>::infinity();
  int best_equation = 0;
  std::vector<double> non_finite_point;
  const std::vector<double> starts = {1.0, 0.1, 10.0, -1.0, 0.01, 100.0, -0.1};
  Eigen::VectorXd f(n), f_trial(n);
  Eigen::MatrixXd J(n, n);
  for (double start : starts) {
    std::vector<double> values = point;
    for (int k : unknown) values[k] = start;
    if (!residuals(values, &f)) {
      ++non_finite_starts;
      if (non_finite_point.empty()) non_finite_point = values;
      continue;
    }
    Failure failure = Failure::kNoConvergence;
    int iteration = 0;
    for (; iteration <= options.newton_max_iterations; ++iteration) {
      const bool done = converged(values, f);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) J(i, j) = jacobian[i][j].Evaluate(values.data());
      if (!J.allFinite()) {
        failure = Failure::kNotFinite;
        break;
      }
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const Eigen::VectorXd sigma = svd.singularValues();
      const bool singular = sigma(0) == 0.0 || sigma(n - 1) < options.singular_tolerance * sigma(0);
      if (done) {
        if (singular) {
          failure = Failure::kSingular;
          break;
        }
        OperatingPoint op;
        op.x = Eigen::Map<const Eigen::VectorXd>(values.data(), n);
        op.u = values[n];
        op.residual = f.cwiseAbs().maxCoeff();
        op.newton_iterations = iteration;
        op.solved = unknown_names;
        try {
          op.y = CompiledExpression::Compile(plant.output, variables).Evaluate(values.data());
        } catch (const NumericalError& e) {
          AddError(diagnostics, options.pointer + "/output", "not-evaluable", e.what(), e.hint());
          return std::nullopt;
        }
        if (!std::isfinite(op.y)) {
          AddError(diagnostics, options.pointer + "/output", "not-finite",
                   fmt::format("the output is not finite at the operating point ({}): {} is not finite",
                               DescribePoint(plant, values.data()),
                               Print(FirstNonFinite(plant.output, variables, values.data()))));
          return std::nullopt;
        }
        return op;
      }
      if (singular) {
        failure = Failure::kSingular;
        break;
      }
      const Eigen::VectorXd step = svd.solve(-f);
      // Backtracking on |f|: full Newton steps near the solution, damped far
      // from it (the maglev's i^2 term overshoots from a poor start).
      double lambda = 1.0;
      bool accepted = false;
      std::vector<double> trial = values;
      for (; lambda >= 1e-10; lambda *= 0.5) {
        for (int j = 0; j < n; ++j) trial[unknown[j]] = values[unknown[j]] + lambda * step(j);
        if (residuals(trial, &f_trial) && f_trial.norm() < (1.0 - 1e-4 * lambda) * f.norm()) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        // At machine precision the residual cannot decrease any more; that
        // is convergence when the Newton step is negligible.
        Eigen::VectorXd z(n);
        for (int j = 0; j < n; ++j) z(j) = values[unknown[j]];
        if (step.lpNorm<Eigen::Infinity>() <= 16 * std::numeric_limits<double>::epsilon() * z.lpNorm<Eigen::Infinity>()) {
          OperatingPoint op;
          op.x = Eigen::Map<const Eigen::VectorXd>(values.data(), n);
          op.u = values[n];
          op.residual = f.cwiseAbs().maxCoeff();
          op.newton_iterations = iteration;
          op.solved = unknown_names;
          op.y = CompiledExpression::Compile(plant.output, variables).Evaluate(values.data());
          if (std::isfinite(op.y)) return op;
        }
        break;
      }
      values = trial;
      f = f_trial;
    }
    last_failure = failure;
    if (failure == Failure::kSingular) ++singular_starts;
    Eigen::Index worst = 0;
    const double residual = f.cwiseAbs().maxCoeff(&worst);
    if (residual < best_residual) {
      best_residual = residual;
      best_equation = static_cast<int>(worst);
    }
  }

  const int starts_count = static_cast<int>(starts.size());
  if (non_finite_starts == starts_count) {
    // Not finite whatever the unknowns: the given values make an equation
    // divide by zero.
    Eigen::VectorXd f0(n);
    residuals(non_finite_point, &f0);
    int i = 0;
    while (i < n && std::isfinite(f0(i))) ++i;
    AddError(diagnostics, EquationPointer(plant, std::min(i, n - 1), options), "not-finite",
             fmt::format("the equation of \"{}\" is not finite at the operating point ({}): {} is not finite",
                         plant.state_names[std::min(i, n - 1)], DescribePoint(plant, non_finite_point.data()),
                         Print(FirstNonFinite(plant.derivatives[std::min(i, n - 1)], variables,
                                              non_finite_point.data()))),
             "a division by zero: choose another operating point or reformulate the equation");
    return std::nullopt;
  }
  if (singular_starts > 0 && (last_failure == Failure::kSingular || best_residual == 0.0)) {
    AddError(diagnostics, pointer, "singular-jacobian",
             fmt::format("the Jacobian of the equations with respect to the unknowns ({}) is singular: "
                         "the equilibrium is not isolated",
                         JoinNames(unknown_names)),
             "fix a different state in operating_point, or remove a state that no equation determines");
    return std::nullopt;
  }
  AddError(diagnostics, pointer, "no-equilibrium",
           fmt::format("no equilibrium found for {}: Newton's method did not converge from {} starting points "
                       "(smallest residual {:.3g}, in the equation of \"{}\")",
                       JoinNames(unknown_names), starts_count, best_residual, plant.state_names[best_equation]),
           "check the equations and the given values: all derivatives must vanish at the operating point");
  return std::nullopt;
}

LinearizationResult LinearizeNonlinearPlant(const NonlinearPlantSpec& spec, const NonlinearPlantOptions& options) {
  LinearizationResult result;
  Diagnostics* diagnostics = &result.diagnostics;
  auto plant = ParseNonlinearPlant(spec, diagnostics, options);
  if (!plant) return result;
  auto op = SolveOperatingPoint(*plant, spec.operating_point, diagnostics, options);
  if (!op) return result;

  const int n = plant->order();
  const std::vector<GiNaC::ex> variables = plant->variables();
  std::vector<double> values(op->x.data(), op->x.data() + n);
  values.push_back(op->u);

  Linearization lin;
  lin.dfdx.resize(n, n);
  lin.dfdu.resize(n);
  lin.dhdx.resize(n);
  lin.dfdx_symbolic.assign(n, std::vector<std::string>(n));
  lin.dfdu_symbolic.resize(n);
  lin.dhdx_symbolic.resize(n);
  // One partial derivative: symbolic (parameters by name) for the report,
  // evaluated from the substituted form.
  const auto partial = [&](const GiNaC::ex& numeric, const GiNaC::ex& symbolic, const GiNaC::ex& by,
                           const std::string& pointer, const std::string& of, std::string* text) -> double {
    *text = Print(symbolic.diff(GiNaC::ex_to<GiNaC::symbol>(by)));
    const GiNaC::ex derivative = numeric.diff(GiNaC::ex_to<GiNaC::symbol>(by));
    double value = 0.0;
    try {
      value = CompiledExpression::Compile(derivative, variables).Evaluate(values.data());
    } catch (const NumericalError& e) {
      AddError(diagnostics, pointer, "not-evaluable", e.what(), e.hint());
      return 0.0;
    }
    if (!std::isfinite(value))
      AddError(diagnostics, pointer, "not-finite",
               fmt::format("d({})/d{} = {} is not finite at the operating point ({}): {} is not finite", of,
                           GiNaC::ex_to<GiNaC::symbol>(by).get_name(), *text, DescribePoint(*plant, values.data()),
                           Print(FirstNonFinite(derivative, variables, values.data()))),
               "the model is not differentiable there: choose another operating point");
    return value;
  };
  for (int i = 0; i < n; ++i) {
    const std::string pointer = EquationPointer(*plant, i, options);
    const std::string of = plant->state_names[i] + "'";
    for (int j = 0; j < n; ++j)
      lin.dfdx(i, j) = partial(plant->derivatives[i], plant->derivatives_symbolic[i], plant->states[j], pointer, of,
                               &lin.dfdx_symbolic[i][j]);
    lin.dfdu(i) = partial(plant->derivatives[i], plant->derivatives_symbolic[i], plant->input, pointer, of,
                          &lin.dfdu_symbolic[i]);
  }
  for (int j = 0; j < n; ++j)
    lin.dhdx(j) = partial(plant->output, plant->output_symbolic, plant->states[j], options.pointer + "/output",
                          "output", &lin.dhdx_symbolic[j]);
  lin.dhdu = partial(plant->output, plant->output_symbolic, plant->input, options.pointer + "/output", "output",
                     &lin.dhdu_symbolic);
  if (HasErrors(result.diagnostics)) return result;

  lin.model.A = lin.dfdx;
  lin.model.B = lin.dfdu;
  lin.model.C = plant->output_scale * lin.dhdx;
  lin.model.D = Eigen::MatrixXd::Constant(1, 1, plant->output_scale * lin.dhdu);
  lin.plant = std::move(*plant);
  lin.operating_point = std::move(*op);
  result.linearization = std::move(lin);
  return result;
}

}  // namespace qlcc
