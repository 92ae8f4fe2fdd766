#pragma once
// A GiNaC expression compiled once into a small postfix program over doubles.
// Used wherever an expression of a nonlinear plant is evaluated many times
// (Newton iterations, the Runge-Kutta right-hand side): GiNaC's own
// subs()/evalf() allocate and go through arbitrary precision on every call,
// which is orders of magnitude too slow inside an ODE solver.
#include <vector>

#include <ginac/ginac.h>

namespace qlcc {

class CompiledExpression {
 public:
  CompiledExpression() = default;  // evaluates to 0

  // Compiles `e`, whose only symbols must be `variables`; Evaluate() then
  // takes their values in that order. Supported: numbers, the constants Pi
  // and Euler, +, *, ^ and the real functions sin cos tan asin acos atan
  // sinh cosh tanh asinh acosh atanh exp log abs. Throws NumericalError for
  // anything else (a complex number, a symbol not in `variables`, a function
  // without a real evaluation such as a formal derivative D[0](step)).
  static CompiledExpression Compile(const GiNaC::ex& e, const std::vector<GiNaC::ex>& variables);

  // IEEE arithmetic: a division by zero gives inf or nan, never a throw, so
  // callers check std::isfinite on the result.
  double Evaluate(const double* values) const;

  // Number of instructions (for tests of the compiler).
  int size() const { return static_cast<int>(program_.size()); }

 private:
  enum class Op : unsigned char {
    kConstant, kVariable, kAdd, kMul, kIntPower, kPower, kSin, kCos, kTan,
    kAsin, kAcos, kAtan, kSinh, kCosh, kTanh, kAsinh, kAcosh, kAtanh, kExp, kLog, kAbs,
  };
  struct Instruction {
    Op op;
    int arg = 0;         // kVariable: index; kAdd/kMul: operand count; kIntPower: exponent
    double value = 0.0;  // kConstant
  };
  void Emit(const GiNaC::ex& e, const GiNaC::exmap& index_of, int depth);

  std::vector<Instruction> program_;
  int max_stack_ = 0;
};

}  // namespace qlcc
