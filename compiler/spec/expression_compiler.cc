#include "compiler/spec/expression_compiler.h"

#include <algorithm>
#include <map>
#include <string>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/spec/parse_expression.h"

namespace qlcc {
namespace {

using Op = CompiledExpression::Op;

struct Emitter {
  std::vector<CompiledExpression::Instruction> program_;
  int max_stack_ = 0;
  void Emit(const GiNaC::ex& e, const GiNaC::exmap& index_of, int depth);
};

void Emitter::Emit(const GiNaC::ex& e, const GiNaC::exmap& index_of, int depth) {
  max_stack_ = std::max(max_stack_, depth + 1);
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e)) {
    const GiNaC::ex value = e.evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(value) || !GiNaC::ex_to<GiNaC::numeric>(value).is_real())
      throw NumericalError(fmt::format("the number {} is not real", FormatExpression(e)),
                           "write the model in real arithmetic (the literal I is the imaginary unit)");
    program_.push_back({Op::kConstant, 0, GiNaC::ex_to<GiNaC::numeric>(value).to_double()});
    return;
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    auto it = index_of.find(e);
    if (it == index_of.end())
      throw NumericalError(fmt::format("the symbol {} has no value", FormatExpression(e)),
                           "declare it as a state, the input or a parameter");
    program_.push_back({Op::kVariable, GiNaC::ex_to<GiNaC::numeric>(it->second).to_int(), 0.0});
    return;
  }
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    // Operands in a canonical order (GiNaC's depends on the run): the
    // rounding of a sum of three or more terms must be the same every run.
    const int n = static_cast<int>(e.nops());
    std::vector<std::pair<std::string, GiNaC::ex>> operands;
    for (int k = 0; k < n; ++k) operands.emplace_back(FormatExpression(e.op(k)), e.op(k));
    std::stable_sort(operands.begin(), operands.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int k = 0; k < n; ++k) Emit(operands[k].second, index_of, depth + k);
    program_.push_back({GiNaC::is_a<GiNaC::add>(e) ? Op::kAdd : Op::kMul, n, 0.0});
    return;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const GiNaC::ex exponent = e.op(1);
    // Integer exponents (the common i^2, h^-3) by repeated multiplication:
    // exact sign for negative bases, and much cheaper than std::pow.
    if (GiNaC::is_a<GiNaC::numeric>(exponent) && GiNaC::ex_to<GiNaC::numeric>(exponent).is_integer() &&
        std::abs(GiNaC::ex_to<GiNaC::numeric>(exponent).to_double()) <= 64) {
      Emit(e.op(0), index_of, depth);
      program_.push_back({Op::kIntPower, GiNaC::ex_to<GiNaC::numeric>(exponent).to_int(), 0.0});
      return;
    }
    Emit(e.op(0), index_of, depth);
    Emit(exponent, index_of, depth + 1);
    program_.push_back({Op::kPower, 0, 0.0});
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    static const std::map<std::string, Op> kFunctions = {
        {"sin", Op::kSin},     {"cos", Op::kCos},     {"tan", Op::kTan},     {"asin", Op::kAsin},
        {"acos", Op::kAcos},   {"atan", Op::kAtan},   {"sinh", Op::kSinh},   {"cosh", Op::kCosh},
        {"tanh", Op::kTanh},   {"asinh", Op::kAsinh}, {"acosh", Op::kAcosh}, {"atanh", Op::kAtanh},
        {"exp", Op::kExp},     {"log", Op::kLog},     {"abs", Op::kAbs},
    };
    auto it = kFunctions.find(GiNaC::ex_to<GiNaC::function>(e).get_name());
    if (it != kFunctions.end()) {
      Emit(e.op(0), index_of, depth);
      program_.push_back({it->second, 0, 0.0});
      return;
    }
  }
  throw NumericalError(fmt::format("cannot evaluate {} in real arithmetic", FormatExpression(e)),
                       "use only + - * / ^ and the functions sin cos tan asin acos atan sinh "
                       "cosh tanh asinh acosh atanh exp log sqrt abs");
}

}  // namespace

CompiledExpression CompileExpression(const GiNaC::ex& e, const std::vector<GiNaC::ex>& variables) {
  GiNaC::exmap index_of;
  for (std::size_t k = 0; k < variables.size(); ++k) index_of[variables[k]] = static_cast<int>(k);
  Emitter emitter;
  emitter.Emit(e, index_of, 0);
  return CompiledExpression(std::move(emitter.program_), emitter.max_stack_);
}

}  // namespace qlcc
