#pragma once
// Which strings of a spec may reach generated C: names become C identifiers
// only after these checks, and no spec string reaches the code unchecked.
#include <string>

namespace qlcc {

// The implementation prefix: every emitted symbol is `prefix_...` and every
// macro `PREFIX_...`, so the prefix must be a C identifier that neither
// spelling turns into a reserved one: [A-Za-z][A-Za-z0-9_]*, at most 31
// characters (C99's external identifier significance is 31), not a C keyword
// (C89 to C23), no leading underscore (reserved, C11 7.1.3), and none of the
// reserved future-library prefixes of C11 7.31 (is[a-z], to[a-z], str[a-z],
// mem[a-z], wcs[a-z], E[0-9A-Z] of the uppercase macro form, SIG[A-Z_],
// LC_[A-Z], PRI/SCN[a-zX], FE_, ATOMIC_, atomic_, memory_, cnd_, mtx_, thrd_,
// tss_, TIME_, int/uint followed by a digit).
// Returns "" when the prefix is fine, else why it is not (one clause).
std::string CheckCPrefix(const std::string& prefix);

// The spec's name, used for file names and report titles:
// [A-Za-z][A-Za-z0-9_-]*, at most 64 characters (so no path separator, no
// dot, no space). Returns "" when fine, else why not.
std::string CheckSpecName(const std::string& name);

}  // namespace qlcc
