#pragma once
// One expression of a nonlinear plant ("g - kL*(i/h)^2/m") read by GiNaC's
// parser in strict mode over a table of declared names. GiNaC reports no
// usable position (its parse_error says column 0), so a lexical scan that
// splits the text as GiNaC's lexer does locates unknown names, unknown
// functions, bad characters and malformed numbers by column, and a grammar
// error is located from where GiNaC's lexer stopped reading.
#include <optional>
#include <set>
#include <string>

#include <ginac/ginac.h>

namespace qlcc {

struct ExpressionError {
  std::size_t column = 0;  // 1-based; 0 when no position applies
  std::string code;        // "nonlinear-syntax", "unknown-symbol", "unknown-function", "not-finite"
  std::string message;     // without the position, e.g. "unknown symbol \"G\""
  std::string hint;
};

struct ParsedExpression {
  std::optional<GiNaC::ex> expression;  // set when error is not
  std::optional<ExpressionError> error;
};

// `names` maps each declared name to its GiNaC symbol; the constants Pi and
// Euler are known too. A division by zero GiNaC finds while reading ("1/0")
// is a "not-finite" error.
ParsedExpression ParseExpression(const std::string& text, const GiNaC::symtab& names);

// The expression as text in a canonical, run-independent form: GiNaC orders
// the terms of a sum or product by hash values that change from run to run,
// so its own printing is not deterministic. Here terms and factors are
// sorted by their text; negative powers become denominators, x^(1/2)
// becomes sqrt(x): "g - kL*i^2/(h^2*m)".
std::string FormatExpression(const GiNaC::ex& e);

// True for a name GiNaC's reader would not treat as a declared symbol: the
// literals I, Pi, Euler, Catalan and the function names.
bool IsReservedExpressionName(const std::string& name);
// A name GiNaC's lexer reads as one identifier: [A-Za-z][A-Za-z0-9_]*.
bool IsExpressionIdentifier(const std::string& name);

}  // namespace qlcc
