#include "compiler/spec/nonlinear_plant_symbolic.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/spec/expression_compiler.h"
#include "compiler/spec/parse_expression.h"

namespace qlcc {
namespace {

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

// An expression of the plant, with an error rendered as
// "<message> at column <c> of "<text>"".
std::optional<GiNaC::ex> ParsePlantExpression(const std::string& text, const GiNaC::symtab& names,
                                              const std::string& pointer, Diagnostics* diagnostics) {
  ParsedExpression parsed = ParseExpression(text, names);
  if (parsed.expression) return parsed.expression;
  const ExpressionError& e = *parsed.error;
  AddError(diagnostics, pointer, e.code,
           e.column > 0 ? fmt::format("{} at column {} of \"{}\"", e.message, e.column, text)
                        : fmt::format("{} in \"{}\"", e.message, text),
           e.hint);
  return std::nullopt;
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
      v = CompileExpression(operand, variables).Evaluate(values);
    } catch (const NumericalError&) {
      continue;
    }
    if (!std::isfinite(v)) return FirstNonFinite(operand, variables, values);
  }
  return e;
}

// Why `sub` (as FirstNonFinite returns it: its operands finite) is not
// finite at `values`, in words: a power with a negative exponent of zero is
// a division by zero, a fractional power of a negative number (sqrt) has no
// real value, a logarithm needs a positive argument.
std::string NonFiniteReason(const GiNaC::ex& sub, const std::vector<GiNaC::ex>& variables, const double* values) {
  auto value = [&](const GiNaC::ex& x) -> std::optional<double> {
    try {
      return CompileExpression(x, variables).Evaluate(values);
    } catch (const NumericalError&) {
      return std::nullopt;
    }
  };
  if (GiNaC::is_a<GiNaC::power>(sub)) {
    const std::optional<double> base = value(sub.op(0)), exponent = value(sub.op(1));
    if (base && exponent) {
      if (*base == 0.0 && *exponent < 0.0) return "a division by zero";
      if (*base < 0.0 && std::floor(*exponent) != *exponent) {
        return *exponent == 0.5 ? "the square root of a negative number" : "a fractional power of a negative number";
      }
    }
  }
  if (GiNaC::is_the_function<GiNaC::log_SERIAL>(sub)) {
    const std::optional<double> arg = value(sub.op(0));
    if (arg && *arg <= 0.0) return "the logarithm of a number that is not positive";
  }
  return "a value that is not finite (a division by zero, the root or logarithm of a negative number, or an "
         "overflow)";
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
    if (!IsExpressionIdentifier(name)) {
      AddError(diagnostics, pointer, "bad-name", fmt::format("\"{}\" is not a valid {} name", name, role),
               "a name is a letter followed by letters, digits or underscores");
    } else if (IsReservedExpressionName(name)) {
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
  GiNaC::symtab names;
  GiNaC::exmap parameter_values;
  for (const std::string& name : spec.states) {
    plant.states.push_back(GiNaC::realsymbol(name));
    names[name] = plant.states.back();
  }
  plant.input = GiNaC::realsymbol(spec.input);
  names[spec.input] = plant.input;
  for (const auto& [name, value] : spec.parameters) {
    GiNaC::realsymbol p(name);
    names[name] = p;
    parameter_values[p] = GiNaC::numeric(value);
  }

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
    auto parsed = ParsePlantExpression(text, names, pointer, diagnostics);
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
  if (auto parsed = ParsePlantExpression(spec.output, names, base + "/output", diagnostics)) {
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
             fmt::format("the operating point gives {} where exactly one of {} is needed: "
                         "the {} equations then fix the other {}",
                         given_names.empty() ? std::string("no value")
                                             : fmt::format("{} values ({})", given_names.size(), JoinNames(given_names)),
                         JoinNames(names), n, n),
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
      equations[i].value = CompileExpression(f, variables);
      if (GiNaC::is_a<GiNaC::add>(f)) {
        for (std::size_t k = 0; k < f.nops(); ++k)
          equations[i].terms.push_back(CompileExpression(f.op(k), variables));
      } else {
        equations[i].terms.push_back(equations[i].value);
      }
      for (int j = 0; j < n; ++j)
        jacobian[i][j] = CompileExpression(f.diff(GiNaC::ex_to<GiNaC::symbol>(variables[unknown[j]])),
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

  CompiledExpression output;
  try {
    output = CompileExpression(plant.output, variables);
  } catch (const NumericalError& e) {
    AddError(diagnostics, options.pointer + "/output", "not-evaluable", e.what(), e.hint());
    return std::nullopt;
  }
  // The converged point, or nullopt (with an error) when the output is not
  // finite there.
  const auto finish = [&](const std::vector<double>& values, const Eigen::VectorXd& f,
                          int iterations) -> std::optional<OperatingPoint> {
    OperatingPoint op;
    op.x = Eigen::Map<const Eigen::VectorXd>(values.data(), n);
    op.u = values[n];
    op.y = output.Evaluate(values.data());
    op.residual = f.cwiseAbs().maxCoeff();
    op.newton_iterations = iterations;
    op.solved = unknown_names;
    if (!std::isfinite(op.y)) {
      AddError(diagnostics, options.pointer + "/output", "not-finite",
               fmt::format("the output is not finite at the operating point ({}): {} is not finite",
                           DescribePoint(plant, values.data()),
                           FormatExpression(FirstNonFinite(plant.output, variables, values.data()))));
      return std::nullopt;
    }
    return op;
  };

  enum class Failure { kNotFinite, kSingular, kNoConvergence };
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
      const lti::SvdSolution svd = lti::SvdSolve(J, -f);
      const Eigen::VectorXd& sigma = svd.singular_values;
      const bool singular = sigma(0) == 0.0 || sigma(n - 1) < options.singular_tolerance * sigma(0);
      if (done) {
        if (singular) {
          failure = Failure::kSingular;
          break;
        }
        return finish(values, f, iteration);
      }
      if (singular) {
        failure = Failure::kSingular;
        break;
      }
      const Eigen::VectorXd& step = svd.x;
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
        if (step.lpNorm<Eigen::Infinity>() <= 16 * std::numeric_limits<double>::epsilon() * z.lpNorm<Eigen::Infinity>())
          return finish(values, f, iteration);
        break;
      }
      values = trial;
      f = f_trial;
    }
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
    std::string given_values;
    for (int k = 0; k <= n; ++k)
      if (is_given[k]) given_values += fmt::format("{}{} = {:.6g}", given_values.empty() ? "" : ", ", names[k], point[k]);
    const GiNaC::ex culprit = FirstNonFinite(plant.derivatives[std::min(i, n - 1)], variables, non_finite_point.data());
    AddError(diagnostics, EquationPointer(plant, std::min(i, n - 1), options), "not-finite",
             fmt::format("the equation of \"{}\" is not finite at the operating point {} whatever {}: {} is not "
                         "finite",
                         plant.state_names[std::min(i, n - 1)], given_values, JoinNames(unknown_names),
                         FormatExpression(culprit)),
             fmt::format("{}: choose another operating point or reformulate the equation",
                         NonFiniteReason(culprit, variables, non_finite_point.data())));
    return std::nullopt;
  }
  // Every start that could be evaluated ran into a singular Jacobian: the
  // unknowns are not all determined by the equations.
  if (singular_starts > 0 && singular_starts + non_finite_starts == starts_count) {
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
    *text = FormatExpression(symbolic.diff(GiNaC::ex_to<GiNaC::symbol>(by)));
    const GiNaC::ex derivative = numeric.diff(GiNaC::ex_to<GiNaC::symbol>(by));
    double value = 0.0;
    try {
      value = CompileExpression(derivative, variables).Evaluate(values.data());
    } catch (const NumericalError& e) {
      AddError(diagnostics, pointer, "not-evaluable", e.what(), e.hint());
      return 0.0;
    }
    if (!std::isfinite(value))
      AddError(diagnostics, pointer, "not-finite",
               fmt::format("d({})/d{} = {} is not finite at the operating point ({}): {} is not finite", of,
                           GiNaC::ex_to<GiNaC::symbol>(by).get_name(), *text, DescribePoint(*plant, values.data()),
                           FormatExpression(FirstNonFinite(derivative, variables, values.data()))),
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
  try {
    lin.plant = CompileEquations(*plant);
  } catch (const NumericalError& e) {
    AddError(diagnostics, options.pointer, "not-evaluable", e.what(), e.hint());
    return result;
  }
  lin.operating_point = std::move(*op);
  result.linearization = std::move(lin);
  return result;
}

namespace {

nlohmann::json MatrixToJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

NonlinearEquations CompileEquations(const NonlinearPlant& plant) {
  NonlinearEquations e;
  e.state_names = plant.state_names;
  e.input_name = plant.input_name;
  e.parameters = plant.parameters;
  e.output_scale = plant.output_scale;
  const std::vector<GiNaC::ex> variables = plant.variables();
  for (const GiNaC::ex& f : plant.derivatives) e.derivatives.push_back(CompileExpression(f, variables));
  e.output = CompileExpression(plant.output, variables);
  e.output_depends_on_input = plant.output.has(plant.input);
  for (const GiNaC::ex& f : plant.derivatives_symbolic) e.derivatives_text.push_back(FormatExpression(f));
  e.output_text = FormatExpression(plant.output_symbolic);
  return e;
}

nlohmann::json ToJson(const Linearization& lin) {
  const NonlinearEquations& plant = lin.plant;
  const OperatingPoint& op = lin.operating_point;
  nlohmann::json j;
  j["states"] = plant.state_names;
  j["input"] = plant.input_name;
  j["output"] = plant.output_text;
  j["output_scale"] = plant.output_scale;
  nlohmann::json equations = nlohmann::json::object();
  for (int i = 0; i < plant.order(); ++i) equations[plant.state_names[i]] = plant.derivatives_text[i];
  j["equations"] = equations;
  nlohmann::json point = nlohmann::json::object();
  for (int i = 0; i < plant.order(); ++i) point[plant.state_names[i]] = op.x(i);
  point[plant.input_name] = op.u;
  j["operating_point"] = {{"values", point},
                          {"output", op.y},
                          {"solved", op.solved},
                          {"residual", op.residual},
                          {"newton_iterations", op.newton_iterations}};
  j["jacobians"] = {{"df_dx", MatrixToJson(lin.dfdx)},
                    {"df_du", MatrixToJson(lin.dfdu)},
                    {"dh_dx", MatrixToJson(lin.dhdx)},
                    {"dh_du", lin.dhdu},
                    {"df_dx_symbolic", lin.dfdx_symbolic},
                    {"df_du_symbolic", lin.dfdu_symbolic},
                    {"dh_dx_symbolic", lin.dhdx_symbolic},
                    {"dh_du_symbolic", lin.dhdu_symbolic}};
  j["model"] = {{"A", MatrixToJson(lin.model.A)},
                {"B", MatrixToJson(lin.model.B)},
                {"C", MatrixToJson(lin.model.C)},
                {"D", MatrixToJson(lin.model.D)},
                {"deviation_variables", "u = input - input0, y = output_scale * (output - output0)"}};
  return j;
}

}  // namespace qlcc
