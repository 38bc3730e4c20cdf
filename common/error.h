// Host-side errors: one exception type whose message names the file, field or value at fault.
#pragma once
#include <stdexcept>
#include <string>

namespace apprentice {

/// Thrown by host code on bad input or misuse. The CLI prints what() on one line and exits 1.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace apprentice
