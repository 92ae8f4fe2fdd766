#include "compiler/spec/parse_expression.h"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "compiler/spec/spec_field_reader.h"

namespace qlcc {
namespace {

// Functions an equation may call: GiNaC's reader knows them and
// CompiledExpression evaluates them and their derivatives (sqrt and pow
// become powers).
const std::set<std::string>& Functions() {
  static const std::set<std::string> kFunctions = {
      "sin",  "cos",  "tan",   "asin",  "acos",  "atan", "sinh", "cosh", "tanh",
      "asinh", "acosh", "atanh", "exp", "log", "sqrt", "abs", "pow"};
  return kFunctions;
}
std::string FunctionList() {
  std::string list;
  for (const std::string& f : Functions()) list += (list.empty() ? "" : " ") + f;
  return list;
}
// Literals of GiNaC's reader: they win over the symbol table, so no declared
// name may take them.
const std::set<std::string> kReservedNames = {"I", "Pi", "Euler", "Catalan"};

// A name GiNaC's lexer reads as one identifier: a letter, then letters,
// digits or underscores.
bool Identifier(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Tokens as GiNaC's lexer splits the text (identifiers, numbers, one-character
// operators), with their positions, so that errors can name a column: GiNaC's
// parse_error always reports column 0.
struct Token {
  enum class Kind { kIdentifier, kNumber, kOperator };
  Kind kind;
  std::string text;
  std::size_t begin = 0;  // 0-based offset
  std::size_t end = 0;    // one past the last character
};

struct LexicalError {
  std::size_t column = 0;  // 1-based
  std::string code;
  std::string message;
  std::string hint;
};

std::optional<LexicalError> Tokenize(const std::string& text, std::vector<Token>* tokens) {
  std::size_t k = 0;
  const auto at = [&](std::size_t j) { return j < text.size() ? text[j] : '\0'; };
  while (k < text.size()) {
    const unsigned char c = text[k];
    if (std::isspace(c)) {
      ++k;
      continue;
    }
    const std::size_t begin = k;
    if (std::isalpha(c)) {
      while (std::isalnum(static_cast<unsigned char>(at(k))) || at(k) == '_') ++k;
      tokens->push_back({Token::Kind::kIdentifier, text.substr(begin, k - begin), begin, k});
      continue;
    }
    if (std::isdigit(c) || c == '.') {
      int dots = 0, digits = 0;
      while (std::isdigit(static_cast<unsigned char>(at(k))) || at(k) == '.') {
        (at(k) == '.' ? dots : digits) += 1;
        ++k;
      }
      bool ok = dots <= 1 && digits > 0;
      if (ok && (at(k) == 'e' || at(k) == 'E')) {
        ++k;
        if (at(k) == '+' || at(k) == '-') ++k;
        if (!std::isdigit(static_cast<unsigned char>(at(k)))) ok = false;
        while (std::isdigit(static_cast<unsigned char>(at(k)))) ++k;
      }
      if (!ok)
        return LexicalError{begin + 1, "nonlinear-syntax",
                            fmt::format("malformed number \"{}\"", text.substr(begin, k - begin)),
                            "write numbers as 12, 0.5, 1.5e-3"};
      tokens->push_back({Token::Kind::kNumber, text.substr(begin, k - begin), begin, k});
      continue;
    }
    if (std::string("+-*/^(),").find(static_cast<char>(c)) != std::string::npos) {
      tokens->push_back({Token::Kind::kOperator, std::string(1, static_cast<char>(c)), begin, k + 1});
      ++k;
      continue;
    }
    std::string shown = c >= 0x20 && c < 0x7f ? fmt::format("'{}'", static_cast<char>(c))
                                             : fmt::format("byte 0x{:02x}", static_cast<unsigned>(c));
    return LexicalError{begin + 1, "nonlinear-syntax", fmt::format("unexpected character {}", shown),
                        "expressions use names, numbers, + - * / ^ ( ) and function calls such as exp(x); "
                        "a derivative is written as the equation of its state, not with '"};
  }
  return std::nullopt;
}

}  // namespace

bool IsReservedExpressionName(const std::string& name) {
  return kReservedNames.count(name) > 0 || Functions().count(name) > 0;
}

bool IsExpressionIdentifier(const std::string& name) { return Identifier(name); }

// Errors carry the column: lexical ones from our scan, grammatical ones from
// the stream position where GiNaC's parser stopped (its lexer has read the
// offending token plus one character of look-ahead).
ParsedExpression ParseExpression(const std::string& text, const GiNaC::symtab& names) {
  ParsedExpression result;
  const auto fail = [&](std::size_t column, std::string code, std::string message, std::string hint) {
    result.error = ExpressionError{column, std::move(code), std::move(message), std::move(hint)};
    return result;
  };
  std::vector<Token> tokens;
  if (auto error = Tokenize(text, &tokens)) return fail(error->column, error->code, error->message, error->hint);
  if (tokens.empty()) return fail(0, "nonlinear-syntax", "the expression is empty", "");
  std::vector<std::string> declared;
  for (const auto& [name, symbol] : names) declared.push_back(name);
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const Token& t = tokens[k];
    if (t.kind != Token::Kind::kIdentifier) continue;
    const bool is_call = k + 1 < tokens.size() && tokens[k + 1].text == "(";
    if (is_call) {
      if (!Functions().count(t.text)) {
        const std::string close = ClosestMatch(t.text, std::vector<std::string>(Functions().begin(), Functions().end()));
        return fail(t.begin + 1, "unknown-function", fmt::format("unknown function \"{}\"", t.text),
                    close.empty() ? "available functions: " + FunctionList()
                                  : fmt::format("did you mean \"{}\"? available functions: {}", close, FunctionList()));
      }
    } else if (!names.count(t.text) && t.text != "Pi" && t.text != "Euler") {
      // A one-letter name is a typo only of its other case (G for g).
      std::string close = ClosestMatch(t.text, declared);
      if (t.text.size() == 1 && close.size() == 1 &&
          std::tolower(static_cast<unsigned char>(close[0])) != std::tolower(static_cast<unsigned char>(t.text[0])))
        close.clear();
      std::string list;
      for (const std::string& n : declared) list += (list.empty() ? "" : ", ") + n;
      return fail(t.begin + 1, "unknown-symbol", fmt::format("unknown symbol \"{}\"", t.text),
                  close.empty() ? fmt::format("declare it as a parameter; the declared names are {}", list)
                                : fmt::format("did you mean \"{}\"?", close));
    }
  }
  GiNaC::parser reader(names, /*strict=*/true);
  std::istringstream in(text);
  try {
    result.expression = reader(in);
    return result;
  } catch (const GiNaC::parse_error& e) {
    in.clear();
    const std::streamoff position = static_cast<std::streamoff>(in.tellg());
    const std::streamoff length = static_cast<std::streamoff>(text.size());
    const std::streamoff stopped = position < 0 ? length : position;
    std::string what = e.what();
    // "GiNaC: parse error at line 0, column 0: expected ')', got: EOF\n[...]"
    if (auto colon = what.find("column 0: "); colon != std::string::npos) what = what.substr(colon + 10);
    if (auto newline = what.find('\n'); newline != std::string::npos) what = what.substr(0, newline);
    std::size_t column = text.size() + 1;  // "got: EOF": just past the end
    if (what.find("got: EOF") != std::string::npos) {
      what = what.substr(0, what.find(", got: EOF")) + " but the expression ends";
    } else {
      // GiNaC's wording, in the user's terms.
      for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
               {"expected EOF, got: ", "expected the end of the expression, got "},
               {"unexpected token, got: ", "unexpected "}})
        if (what.rfind(from, 0) == 0) what = to + what.substr(from.size());
      // The offending token is the last one the lexer finished before it stopped.
      for (const Token& t : tokens)
        if (std::min<std::streamoff>(static_cast<std::streamoff>(t.end) + 1, length) <= stopped) column = t.begin + 1;
    }
    return fail(column, "nonlinear-syntax", "syntax error: " + what, "");
  } catch (const GiNaC::pole_error&) {
    return fail(0, "not-finite", "division by zero", "");
  } catch (const std::exception& e) {
    return fail(0, "nonlinear-syntax", fmt::format("cannot read the expression: {}", e.what()), "");
  }
}

namespace {

std::string GinacText(const GiNaC::ex& e) {
  std::ostringstream out;
  out << e;
  return out.str();
}

bool IsNegativeNumber(const GiNaC::ex& e) {
  return GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_real() &&
         GiNaC::ex_to<GiNaC::numeric>(e).is_negative();
}

// Text of an operand that binds tighter than * and /.
std::string Atom(const GiNaC::ex& e) {
  const std::string text = FormatExpression(e);
  const bool simple = GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::constant>(e) ||
                      GiNaC::is_a<GiNaC::function>(e) ||
                      (GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_integer() &&
                       !IsNegativeNumber(e));
  return simple ? text : "(" + text + ")";
}

// b^p with p > 0 (the denominator side passes -p).
std::string PowerText(const GiNaC::ex& base, const GiNaC::ex& exponent) {
  if (exponent == 1) return Atom(base);
  if (exponent == GiNaC::numeric(1, 2)) return "sqrt(" + FormatExpression(base) + ")";
  return Atom(base) + "^" + Atom(exponent);
}

std::string JoinSorted(std::vector<std::string> parts, const char* separator) {
  std::sort(parts.begin(), parts.end());
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : separator) + p;
  return text;
}

}  // namespace

std::string FormatExpression(const GiNaC::ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e)) {
    std::vector<std::string> terms;
    for (std::size_t k = 0; k < e.nops(); ++k) terms.push_back(FormatExpression(e.op(k)));
    // Positive terms first, then the subtracted ones, each group sorted.
    std::vector<std::string> plus, minus;
    for (const std::string& t : terms) (t.rfind("-", 0) == 0 ? minus : plus).push_back(t);
    std::sort(plus.begin(), plus.end());
    std::sort(minus.begin(), minus.end());
    std::string text;
    for (const std::string& t : plus) text += (text.empty() ? "" : " + ") + t;
    for (const std::string& t : minus) text += (text.empty() ? "-" : " - ") + t.substr(1);
    return text;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    GiNaC::numeric coefficient = 1;
    std::vector<std::string> numerator, denominator;
    for (std::size_t k = 0; k < e.nops(); ++k) {
      const GiNaC::ex f = e.op(k);
      if (GiNaC::is_a<GiNaC::numeric>(f) && GiNaC::ex_to<GiNaC::numeric>(f).is_real()) {
        coefficient *= GiNaC::ex_to<GiNaC::numeric>(f);
      } else if (GiNaC::is_a<GiNaC::power>(f) && IsNegativeNumber(f.op(1))) {
        denominator.push_back(PowerText(f.op(0), -f.op(1)));
      } else if (GiNaC::is_a<GiNaC::power>(f)) {
        numerator.push_back(PowerText(f.op(0), f.op(1)));  // ^ binds tighter than *
      } else {
        numerator.push_back(Atom(f));
      }
    }
    const std::string sign = coefficient.is_negative() ? "-" : "";
    const GiNaC::numeric magnitude = GiNaC::abs(coefficient);
    std::string head;  // the number in front of the sorted factors
    if (magnitude != 1 || numerator.empty()) {
      if (magnitude.is_integer() || !magnitude.is_rational()) {
        head = GinacText(magnitude);
      } else {  // p/q: p leads the numerator, q joins the denominator
        if (magnitude.numer() != 1 || numerator.empty()) head = GinacText(magnitude.numer());
        denominator.push_back(GinacText(magnitude.denom()));
      }
    }
    std::string top = JoinSorted(numerator, "*");
    if (!head.empty()) top = top.empty() ? head : head + "*" + top;
    if (denominator.empty()) return sign + top;
    const std::string bottom = JoinSorted(denominator, "*");
    return sign + top + "/" + (denominator.size() > 1 ? "(" + bottom + ")" : bottom);
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    if (IsNegativeNumber(e.op(1))) return "1/" + PowerText(e.op(0), -e.op(1));
    return PowerText(e.op(0), e.op(1));
  }
  if (GiNaC::is_a<GiNaC::function>(e)) {
    std::string args;
    for (std::size_t k = 0; k < e.nops(); ++k) args += (k ? ", " : "") + FormatExpression(e.op(k));
    return GiNaC::ex_to<GiNaC::function>(e).get_name() + "(" + args + ")";
  }
  return GinacText(e);  // numbers, symbols, constants
}

}  // namespace qlcc
