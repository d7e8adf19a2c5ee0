#pragma once
// The message of the robotune::Error that parsing a problem text throws (for tests of the
// problem file's error messages).

#include <string>

#include "robotune/error.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune::testing {

//! What parse_problem(text, source) throws, or "" when it parses.
inline std::string problem_parse_error(const std::string& text, const std::string& source) {
  try {
    parse_problem(text, source);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace robotune::testing
