#pragma once
// Helpers for tests that derive bad problem files from the seed text.

#include <stdexcept>
#include <string>

namespace robotune::testing {

//! `text` with the first occurrence of `from` replaced by `to` (throws if absent).
inline std::string replace_once(std::string text, const std::string& from,
                                const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test setup: no '" + from + "'");
  return text.replace(at, from.size(), to);
}

//! 1-based line of the first occurrence of `what` in `text`.
inline int line_of(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  if (at == std::string::npos) throw std::runtime_error("test setup: no '" + what + "'");
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

}  // namespace robotune::testing
