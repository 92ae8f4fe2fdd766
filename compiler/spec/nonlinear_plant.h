#pragma once
// Nonlinear plants written as equations (spec `plant.nonlinear`):
//
//     x' = f(x, u; p),   y = output_scale * h(x, u; p)
//
// with states x (n names), one input u, parameters p (numbers). Three steps,
// each usable on its own:
//   1. ParseNonlinearPlant: the strings are parsed by GiNaC (strict symbol
//      table of the declared names), after a lexical scan that locates
//      unknown names and bad characters by column.
//   2. SolveOperatingPoint: the values the spec leaves open are solved by
//      damped Newton so that f(x0, u0) = 0.
//   3. LinearizeNonlinearPlant (does 1-3): A = df/dx, B = df/du,
//      C = output_scale dh/dx, D = output_scale dh/du at (x0, u0), symbolic
//      derivatives by GiNaC::diff. The linear model is in deviation variables
//      dx = x - x0, du = u - u0, dy = output_scale (h(x, u) - h(x0, u0)).
// Bad input becomes diagnostics with JSON pointers under options.pointer
// (/plant/nonlinear/equations/h, or /equations/1 when the spec wrote the
// equations as an array) and, inside an expression, the column
// (1-based) of the offending character.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "compiler/lti/state_space.h"
#include "compiler/spec/compiled_expression.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/spec.h"

namespace qlcc {

struct NonlinearPlantOptions {
  // Where plant.nonlinear sits in the document (diagnostic pointers).
  std::string pointer = "/plant/nonlinear";
  // Newton: iterations per starting point, and the residual test
  // |f_i| <= tolerance * (sum of |terms| of f_i), i.e. relative to the terms
  // that cancel at the equilibrium.
  int newton_max_iterations = 100;
  double newton_tolerance = 1e-10;
  // Reciprocal condition number of the Jacobian (w.r.t. the unknowns) below
  // which the equilibrium is reported as not isolated.
  double singular_tolerance = 1e-10;
};

// The equilibrium (x0, u0): f(x0, u0) = 0.
struct OperatingPoint {
  Eigen::VectorXd x;        // all states, spec order
  double u = 0.0;           // the input
  double y = 0.0;           // h(x0, u0), unscaled
  double residual = 0.0;    // max_i |f_i(x0, u0)|
  int newton_iterations = 0;
  std::vector<std::string> solved;  // names that were solved for (not given)
};

// The plant's equations as they are evaluated: f_i(x, u) and h(x, u) with the
// parameters substituted, compiled (states then the input, spec order), and
// as text for the report (parameters by name).
struct NonlinearEquations {
  std::vector<std::string> state_names;
  std::string input_name;
  std::vector<std::pair<std::string, double>> parameters;
  double output_scale = 1.0;
  std::vector<CompiledExpression> derivatives;  // f_i(x, u), one per state
  CompiledExpression output;                    // h(x, u), unscaled
  bool output_depends_on_input = false;
  std::vector<std::string> derivatives_text;    // f_i, parameters by name
  std::string output_text;
  int order() const { return static_cast<int>(state_names.size()); }
};

struct Linearization {
  NonlinearEquations plant;
  OperatingPoint operating_point;
  lti::StateSpace model;  // deviation variables, output scaled (see top)
  // Unscaled Jacobians at the operating point, and their symbolic forms
  // (parameter names kept) for the report: dfdx_symbolic[i][j] = d f_i / d x_j.
  Eigen::MatrixXd dfdx;
  Eigen::VectorXd dfdu;
  Eigen::RowVectorXd dhdx;
  double dhdu = 0.0;
  std::vector<std::vector<std::string>> dfdx_symbolic;
  std::vector<std::string> dfdu_symbolic;
  std::vector<std::string> dhdx_symbolic;
  std::string dhdu_symbolic;
};

struct LinearizationResult {
  std::optional<Linearization> linearization;  // set only when there are no errors
  Diagnostics diagnostics;
};
// Steps 1-3 (nonlinear_plant_symbolic.h has steps 1 and 2 on their own).
// Also reports a Jacobian entry that is not finite at the
// operating point (e.g. d sqrt(h)/dh at h = 0).
LinearizationResult LinearizeNonlinearPlant(const NonlinearPlantSpec& spec,
                                            const NonlinearPlantOptions& options = {});

// For the report (every number traceable): the equations as parsed, the
// operating point by name with what was solved and the Newton residual, the
// Jacobians symbolic and numeric, and the linear model (A, B, C, D).
nlohmann::json ToJson(const Linearization& linearization);

}  // namespace qlcc
