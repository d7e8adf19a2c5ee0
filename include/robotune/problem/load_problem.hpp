#pragma once
//! Reading problem files. Every error is a robotune::Error whose message names the file,
//! line, key and value (and the limit it breaks).

#include <string>
#include <string_view>

#include "robotune/problem/problem.hpp"

namespace robotune {

//! Loads and validates a problem file.
Problem load_problem(const std::string& path);
//! Parses and validates problem text; `source` names it in messages.
Problem parse_problem(std::string_view text, const std::string& source);
//! The embedded seed problem (problems/scara_seed.yaml compiled into the library).
Problem seed_problem();
//! FNV-1a 64 hash of `text`, 16 hex digits (Problem::content_hash).
std::string content_hash_of(std::string_view text);
//! The text of the embedded seed problem.
std::string_view seed_problem_text();

}  // namespace robotune
