#pragma once
// Nonlinear plants written as equations (spec `plant.nonlinear`, issue 7):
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
#include <ginac/ginac.h>
#include <nlohmann/json.hpp>

#include "compiler/lti/state_space.h"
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

// The parsed plant. `derivatives` and `output` have the parameter values
// substituted (only states and input remain); the `_symbolic` forms keep the
// parameter names, for the report.
struct NonlinearPlant {
  std::vector<std::string> state_names;
  std::string input_name;
  // Real symbols (GiNaC::realsymbol), held as GiNaC::ex: a realsymbol copied
  // into a GiNaC::symbol compares unequal to itself.
  std::vector<GiNaC::ex> states;  // in spec order
  GiNaC::ex input;
  std::vector<std::pair<std::string, double>> parameters;
  std::vector<GiNaC::ex> derivatives;  // f_i(x, u), one per state
  GiNaC::ex output;                    // h(x, u), unscaled
  std::vector<GiNaC::ex> derivatives_symbolic;
  GiNaC::ex output_symbolic;
  double output_scale = 1.0;
  bool equations_keyed_by_state = false;  // as written in the spec (for pointers)
  int order() const { return static_cast<int>(states.size()); }
  // States then the input: the argument order of every compiled expression.
  std::vector<GiNaC::ex> variables() const;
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

struct Linearization {
  NonlinearPlant plant;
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

// Step 1. Returns nullopt (and adds errors) on: an invalid or repeated name,
// a name reserved by the expression language (I, Pi, Euler, Catalan, a
// function name), a missing equation (an empty string), a count mismatch, a
// syntax error, an unknown symbol or function, a non-finite parameter or
// output scale, an output that depends on no state.
std::optional<NonlinearPlant> ParseNonlinearPlant(const NonlinearPlantSpec& spec, Diagnostics* diagnostics,
                                                  const NonlinearPlantOptions& options = {});

// Step 2. `given` fixes some of the states and the input (spec order of
// operating_point); there must be exactly n unknowns. Returns nullopt (and
// adds errors) on: a name that is not a state or the input, a wrong count,
// equations not finite where evaluated (division by zero), no convergence
// from any starting point (with the smallest residual), a singular Jacobian
// (equilibrium not isolated). Deterministic: starting values of the unknowns
// are tried in a fixed order (1, 0.1, 10, -1, 0.01, 100, -0.1).
std::optional<OperatingPoint> SolveOperatingPoint(const NonlinearPlant& plant,
                                                  const std::vector<std::pair<std::string, double>>& given,
                                                  Diagnostics* diagnostics,
                                                  const NonlinearPlantOptions& options = {});

struct LinearizationResult {
  std::optional<Linearization> linearization;  // set only when there are no errors
  Diagnostics diagnostics;
};
// Steps 1-3. Also reports a Jacobian entry that is not finite at the
// operating point (e.g. d sqrt(h)/dh at h = 0).
LinearizationResult LinearizeNonlinearPlant(const NonlinearPlantSpec& spec,
                                            const NonlinearPlantOptions& options = {});

// For the report (every number traceable): the equations as parsed, the
// operating point by name with what was solved and the Newton residual, the
// Jacobians symbolic and numeric, and the linear model (A, B, C, D).
nlohmann::json ToJson(const Linearization& linearization);

}  // namespace qlcc
