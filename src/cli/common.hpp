#pragma once
// Helpers shared by the robotune subcommands.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "robotune/problem/problem.hpp"

namespace robotune::cli {

//! Exit statuses of the CLI.
enum ExitStatus : int {
  kExitOk = 0,
  kExitFailure = 1,      //!< a numerical outcome that failed (diverged, optimizer failure)
  kExitUsage = 2,        //!< usage or input error
  kExitInterrupted = 130 //!< Ctrl-C
};

//! The problem named by --problem, or the embedded seed problem when it is empty; an
//! Error (exit 2) when its robot is a file (`robot.file`), which only `robotune model`
//! takes so far (cmd_model.cpp reads the problem itself).
// accepts_robot_file: the command runs on a robot file (robot.file); otherwise such a problem is
// refused with require_scara_robot's message.
Problem load_problem_option(const std::string& path, bool accepts_robot_file = false);

//! Splits a comma-separated option value; an empty item ("a,,b", "a,", ",") is an error
//! naming the option.
std::vector<std::string> split_option_list(const std::string& option, const std::string& text);

//! Parses "V" or "V1,V2,V3,V4" given to `option` into a 4-vector; one value fills all.
Vec4 parse_vec4(const std::string& option, const std::string& text, bool allow_scalar);

nlohmann::json to_json(const Vec4& v);
template <typename Derived>
nlohmann::json matrix_to_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

//! A CLI11 check that the value is a finite number, optionally with a lower bound
//! (`strict`: value > lower, else value >= lower).
CLI::Validator finite_number(double lower = -1e300, bool strict = false);

//! Prints a JSON object on stdout; then, when it holds a NaN or an infinity (printed as
//! null), throws require_finite_json's NumericalFailure.
void print_json(const nlohmann::json& j);
//! Throws a NumericalFailure naming the keys of j that hold a NaN or an infinity. A command
//! whose --json summary is its result calls it before it commits its outputs, so that a
//! failed result publishes no files.
void require_finite_json(const nlohmann::json& j);

//! True when stderr is a terminal (progress is shown then).
bool stderr_is_terminal();

//! Each subcommand registers itself on the app.
void register_model(CLI::App& app);
void register_ik(CLI::App& app);
void register_plan(CLI::App& app);
void register_clik(CLI::App& app);
void register_simulate(CLI::App& app);
void register_run(CLI::App& app);
void register_identify(CLI::App& app);
void register_excite(CLI::App& app);
void register_tune(CLI::App& app);
void register_bench(CLI::App& app);
void register_report(CLI::App& app);

}  // namespace robotune::cli
