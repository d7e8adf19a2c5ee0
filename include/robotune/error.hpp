#pragma once
//! The one exception type of robotune: misuse and bad input (problem files, CLI options,
//! data files). Numerical outcomes (a diverged simulation, an optimizer that stopped early)
//! are reported as a status in the result structs instead.

#include <stdexcept>
#include <string>

namespace robotune {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace robotune
