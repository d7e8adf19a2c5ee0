#pragma once
// `robotune ARGS --json` with its stdout parsed (for CLI tests).

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

namespace robotune::testing {

//! `robotune ARGS [--json]`: a test failure unless the exit status is `expected_status`;
//! stdout parsed when the status is 0, null otherwise.
inline nlohmann::json run_cli_json(const std::string& args, int expected_status = 0, bool json = true) {
  const auto r = run_command(cli() + " " + args + (json ? " --json" : ""));
  EXPECT_EQ(r.status, expected_status) << args << "\n" << r.err;
  if (r.status != 0) return {};
  return nlohmann::json::parse(r.out);
}

}  // namespace robotune::testing
