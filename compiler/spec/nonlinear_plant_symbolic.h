#pragma once
// Internal to the spec stage (nonlinear_plant.cc and its tests): the parsed,
// symbolic form of a nonlinear plant (GiNaC) and steps 1 and 2 of
// nonlinear_plant.h on their own.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ginac/ginac.h>

#include "compiler/spec/nonlinear_plant.h"

namespace qlcc {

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

// The equations as the rest of the pipeline evaluates them (compiled, and as
// text). Throws NumericalError for an expression without a real evaluation.
NonlinearEquations CompileEquations(const NonlinearPlant& plant);

}  // namespace qlcc
