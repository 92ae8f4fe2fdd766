#pragma once
// A numerical failure the user can act on: what failed, and what to try.
// Distinct from a bad spec (a Diagnostic with a JSON pointer) and from an
// internal invariant (an assertion).
#include <stdexcept>
#include <string>

namespace qlcc {

class NumericalError : public std::runtime_error {
 public:
  NumericalError(const std::string& message, std::string hint = "")
      : std::runtime_error(message), hint_(std::move(hint)) {}
  const std::string& hint() const { return hint_; }

 private:
  std::string hint_;
};

}  // namespace qlcc
