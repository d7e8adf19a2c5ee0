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

//! A numerical failure inside a step that has no result struct to carry it (the CLIK that
//! makes a simulation's setpoints diverges, Ceres fails): not misuse, so not an Error.
//! The CLI maps it to exit status 1.
class NumericalFailure : public std::runtime_error {
 public:
  explicit NumericalFailure(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace robotune
