#include "compiler/spec/c_identifier.h"

#include <cctype>
#include <string_view>

#include <fmt/format.h>

namespace qlcc {

namespace {

constexpr std::string_view kCKeywords[] = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "_Alignas", "_Alignof", "_Atomic",
    "_Bool", "_Complex", "_Generic", "_Imaginary", "_Noreturn", "_Static_assert",
    "_Thread_local", "alignas", "alignof", "bool", "constexpr", "false", "nullptr",
    "static_assert", "thread_local", "true", "typeof", "typeof_unqual", "_BitInt", "_Decimal32",
    "_Decimal64", "_Decimal128"};

// Target names CMake's generators reserve (policy CMP0037: all, clean, help,
// install, ...; test and package with CTest and CPack; the Visual Studio and
// Xcode generators' ALL_BUILD, ZERO_CHECK, RUN_TESTS; the Makefile
// generators' utility targets), compared without case (case-insensitive file
// systems and the IDE generators' upper-case names).
constexpr std::string_view kCMakeReservedTargets[] = {
    "all",          "all_build",  "clean",          "help",       "install",
    "preinstall",   "edit_cache", "rebuild_cache",  "zero_check", "run_tests",
    "test",         "package",    "package_source", "depend",     "list_install_components",
    "experimental", "nightly",    "continuous"};

bool IsLower(char c) { return c >= 'a' && c <= 'z'; }
bool IsUpper(char c) { return c >= 'A' && c <= 'Z'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsAlpha(char c) { return IsLower(c) || IsUpper(c); }

bool StartsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// `s` starts with `p` followed by a character for which `next` holds.
template <typename Pred>
bool StartsWithThen(std::string_view s, std::string_view p, Pred next) {
  return s.size() > p.size() && StartsWith(s, p) && next(s[p.size()]);
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// The reserved prefix that `id` (a symbol as emitted) starts with, or "".
std::string ReservedPrefixOf(std::string_view id) {
  for (std::string_view p : {"is", "to", "str", "mem", "wcs"}) {
    if (StartsWithThen(id, p, IsLower)) return std::string(p) + "[a-z]";
  }
  for (std::string_view p : {"FE_", "ATOMIC_", "atomic_", "memory_", "cnd_", "mtx_", "thrd_",
                             "tss_", "TIME_"}) {
    if (StartsWith(id, p)) return std::string(p);
  }
  if (StartsWithThen(id, "E", [](char c) { return IsDigit(c) || IsUpper(c); })) return "E[0-9A-Z]";
  if (StartsWithThen(id, "SIG", [](char c) { return IsUpper(c) || c == '_'; })) return "SIG[A-Z_]";
  if (StartsWithThen(id, "LC_", IsUpper)) return "LC_[A-Z]";
  for (std::string_view p : {"PRI", "SCN"}) {
    if (StartsWithThen(id, p, [](char c) { return IsLower(c) || c == 'X'; })) {
      return std::string(p) + "[a-zX]";
    }
  }
  for (std::string_view p : {"int", "uint"}) {
    if (StartsWithThen(id, p, IsDigit)) return std::string(p) + "[0-9]";
  }
  return "";
}

}  // namespace

std::string CheckCPrefix(const std::string& prefix) {
  if (prefix.empty()) return "it is empty";
  if (prefix[0] == '_') return "it starts with an underscore (reserved in C)";
  if (!IsAlpha(prefix[0])) return "it must start with a letter";
  for (char c : prefix) {
    if (!IsAlpha(c) && !IsDigit(c) && c != '_') {
      return fmt::format("it contains '{}': only letters, digits and '_' are allowed",
                         std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c)
                                                                     : std::string("?"));
    }
  }
  if (prefix.size() > 31) {
    return fmt::format("it has {} characters, at most 31 are significant in C99", prefix.size());
  }
  for (std::string_view k : kCKeywords) {
    if (prefix == k) return "it is a C keyword";
  }
  // The emitted names are prefix_ and a lower-case letter (prefix_step),
  // and PREFIX_ and an upper-case letter for macros (PREFIX_U_MIN).
  std::string reserved = ReservedPrefixOf(prefix + "_a");
  if (reserved.empty()) reserved = ReservedPrefixOf(Upper(prefix) + "_A");
  if (!reserved.empty()) {
    return fmt::format("names starting with {} are reserved by the C standard library", reserved);
  }
  // <stdint.h> reserves macros that start with INT or UINT and end in _MIN,
  // _MAX or _C, as PREFIX_U_MIN and PREFIX_U_MAX do.
  const std::string upper = Upper(prefix);
  if (StartsWith(upper, "INT") || StartsWith(upper, "UINT")) {
    return fmt::format(
        "the emitted macros {}_U_MIN and {}_U_MAX would start with {} and end in _MIN or _MAX, "
        "names <stdint.h> reserves",
        upper, upper, StartsWith(upper, "INT") ? "INT" : "UINT");
  }
  // The emitted CMakeLists.txt builds the library target <prefix>.
  std::string lower = prefix;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (std::string_view t : kCMakeReservedTargets) {
    if (lower == t) {
      return fmt::format(
          "it is a target name CMake reserves, and the emitted CMakeLists.txt builds the library "
          "target {}",
          prefix);
    }
  }
  return "";
}

std::string CheckSpecName(const std::string& name) {
  if (name.empty()) return "it is empty";
  if (name.size() > 64) return fmt::format("it has {} characters, at most 64 are allowed", name.size());
  if (name.find_first_of("/\\") != std::string::npos) return "it contains a path separator";
  if (!IsAlpha(name[0])) return "it must start with a letter";
  for (char c : name) {
    if (!IsAlpha(c) && !IsDigit(c) && c != '_' && c != '-') {
      return fmt::format("it contains '{}': only letters, digits, '_' and '-' are allowed",
                         std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c)
                                                                     : std::string("?"));
    }
  }
  return "";
}

}  // namespace qlcc
