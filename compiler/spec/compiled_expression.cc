#include "compiler/spec/compiled_expression.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include <fmt/format.h>


namespace qlcc {
double CompiledExpression::Evaluate(const double* values) const {
  if (program_.empty()) return 0.0;
  // The stack is tiny for any model a user writes; spill to the heap only
  // for pathological nesting.
  std::array<double, 64> small;
  std::vector<double> large;
  double* stack = small.data();
  if (max_stack_ > static_cast<int>(small.size())) {
    large.resize(max_stack_);
    stack = large.data();
  }
  int top = 0;  // number of values on the stack
  for (const Instruction& in : program_) {
    switch (in.op) {
      case Op::kConstant: stack[top++] = in.value; break;
      case Op::kVariable: stack[top++] = values[in.arg]; break;
      case Op::kAdd: {
        double sum = 0.0;
        for (int k = top - in.arg; k < top; ++k) sum += stack[k];
        top -= in.arg;
        stack[top++] = sum;
        break;
      }
      case Op::kMul: {
        double product = 1.0;
        for (int k = top - in.arg; k < top; ++k) product *= stack[k];
        top -= in.arg;
        stack[top++] = product;
        break;
      }
      case Op::kIntPower: {
        const double base = stack[top - 1];
        int n = std::abs(in.arg);
        double result = 1.0, square = base;
        while (n > 0) {
          if (n & 1) result *= square;
          square *= square;
          n >>= 1;
        }
        stack[top - 1] = in.arg < 0 ? 1.0 / result : result;
        break;
      }
      case Op::kPower: {
        const double exponent = stack[--top];
        stack[top - 1] = std::pow(stack[top - 1], exponent);
        break;
      }
      case Op::kSin: stack[top - 1] = std::sin(stack[top - 1]); break;
      case Op::kCos: stack[top - 1] = std::cos(stack[top - 1]); break;
      case Op::kTan: stack[top - 1] = std::tan(stack[top - 1]); break;
      case Op::kAsin: stack[top - 1] = std::asin(stack[top - 1]); break;
      case Op::kAcos: stack[top - 1] = std::acos(stack[top - 1]); break;
      case Op::kAtan: stack[top - 1] = std::atan(stack[top - 1]); break;
      case Op::kSinh: stack[top - 1] = std::sinh(stack[top - 1]); break;
      case Op::kCosh: stack[top - 1] = std::cosh(stack[top - 1]); break;
      case Op::kTanh: stack[top - 1] = std::tanh(stack[top - 1]); break;
      case Op::kAsinh: stack[top - 1] = std::asinh(stack[top - 1]); break;
      case Op::kAcosh: stack[top - 1] = std::acosh(stack[top - 1]); break;
      case Op::kAtanh: stack[top - 1] = std::atanh(stack[top - 1]); break;
      case Op::kExp: stack[top - 1] = std::exp(stack[top - 1]); break;
      case Op::kLog: stack[top - 1] = std::log(stack[top - 1]); break;
      case Op::kAbs: stack[top - 1] = std::abs(stack[top - 1]); break;
    }
  }
  return stack[0];
}

}  // namespace qlcc
