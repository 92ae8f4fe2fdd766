#pragma once
// Internal to the spec stage (nonlinear_plant.cc and its tests): a parsed
// GiNaC expression compiled into a CompiledExpression (compiled_expression.h),
// so that no other stage sees GiNaC.
#include <vector>

#include <ginac/ginac.h>

#include "compiler/spec/compiled_expression.h"

namespace qlcc {

// Compiles `e`, whose only symbols must be `variables`; Evaluate() then
// takes their values in that order. Supported: numbers, the constants Pi
// and Euler, +, *, ^ and the real functions sin cos tan asin acos atan
// sinh cosh tanh asinh acosh atanh exp log abs. Throws NumericalError for
// anything else (a complex number, a symbol not in `variables`, a function
// without a real evaluation such as a formal derivative D[0](step)).
CompiledExpression CompileExpression(const GiNaC::ex& e, const std::vector<GiNaC::ex>& variables);

}  // namespace qlcc
