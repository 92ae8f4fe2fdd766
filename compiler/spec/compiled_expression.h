#pragma once
// An expression of a nonlinear plant compiled once into a small postfix
// program over doubles (expression_compiler.h builds it from the parsed
// expression). Used wherever an expression is evaluated many times (Newton
// iterations, the Runge-Kutta right-hand side): the symbolic library's own
// substitution and evaluation allocate and go through arbitrary precision on
// every call, which is orders of magnitude too slow inside an ODE solver.
#include <utility>
#include <vector>

namespace qlcc {

class CompiledExpression {
 public:
  enum class Op : unsigned char {
    kConstant, kVariable, kAdd, kMul, kIntPower, kPower, kSin, kCos, kTan,
    kAsin, kAcos, kAtan, kSinh, kCosh, kTanh, kAsinh, kAcosh, kAtanh, kExp, kLog, kAbs,
  };
  struct Instruction {
    Op op;
    int arg = 0;         // kVariable: index; kAdd/kMul: operand count; kIntPower: exponent
    double value = 0.0;  // kConstant
  };

  CompiledExpression() = default;  // evaluates to 0
  // A program in postfix order that needs at most `max_stack` values.
  CompiledExpression(std::vector<Instruction> program, int max_stack)
      : program_(std::move(program)), max_stack_(max_stack) {}

  // IEEE arithmetic: a division by zero gives inf or nan, never a throw, so
  // callers check std::isfinite on the result.
  double Evaluate(const double* values) const;

  // Number of instructions (for tests of the compiler).
  int size() const { return static_cast<int>(program_.size()); }

 private:
  std::vector<Instruction> program_;
  int max_stack_ = 0;
};

}  // namespace qlcc
