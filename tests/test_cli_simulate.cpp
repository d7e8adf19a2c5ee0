// robotune simulate through the CLI: the seed comparison of spec §8 (JSON keys, the
// exact-model error at round-off, the nominal model's joint-3 error reduced by the robust
// term, the logs), the table, a single run against the library run in-process, and exit
// status 2 on bad options.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/problem/load_problem.hpp"
#include "robotune/simulation/problem_simulation.hpp"
#include "robotune/simulation/seed_scenario.hpp"
#include "support/run_command.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

const char* const kCases[] = {"inverse_dynamics_exact", "inverse_dynamics_nominal",
                              "robust_nominal"};
const char* const kVectorKeys[] = {"max_abs_joint_error", "rms_joint_error", "max_abs_op_error",
                                   "peak_torque", "rms_torque", "chattering"};

// Header line and number of data rows of a CSV file.
std::string csv_header(const std::string& path, int* rows) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  *rows = 0;
  while (std::getline(in, line))
    if (!line.empty()) ++*rows;
  return header;
}

TEST(CliSimulate, SeedComparisonJsonAndLogs) {
  const std::string out = ::testing::TempDir() + "robotune_simulate_seed";
  for (const char* c : kCases) std::remove((out + "/log_" + c + ".csv").c_str());
  const auto r = run_command(cli() + " simulate --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* c : kCases) {
    ASSERT_TRUE(j.contains(c)) << c;
    const auto& o = j[c];
    for (const char* key : kVectorKeys) {
      ASSERT_TRUE(o.contains(key)) << c << "." << key;
      ASSERT_EQ(o[key].size(), 4u) << c << "." << key;
    }
    for (const char* key : {"saturation_time", "cost"}) {
      ASSERT_TRUE(o.contains(key)) << c << "." << key;
      EXPECT_TRUE(o[key].is_number()) << c << "." << key;
    }
    ASSERT_TRUE(o.contains("status")) << c;
    EXPECT_EQ(o["status"].get<std::string>(), "ok") << c;
    int rows = 0;
    const std::string header = csv_header(out + "/log_" + c + ".csv", &rows);
    EXPECT_EQ(header.substr(0, 20), "t,q_d1,q_d2,q_d3,q_d") << c;
    EXPECT_EQ(rows, 4001) << c;
  }
  // The exact model tracks to round-off (test_simulation's identity; observed exactly 0 with
  // the seed's CLIK setpoints), 1e4 below the nominal model's 1.9e-2.
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(j["inverse_dynamics_exact"]["max_abs_joint_error"][i].get<double>(), 1e-8);
  const double id3 = j["inverse_dynamics_nominal"]["max_abs_joint_error"][2].get<double>();
  const double rb3 = j["robust_nominal"]["max_abs_joint_error"][2].get<double>();
  EXPECT_GT(id3, rb3);    // spec §8 (observed 0.0191 against 0.0149 m)
  EXPECT_GT(id3, 1e-3);  // the unmodelled 5 kg payload sags the quill (observed 19 mm)
  // The CLI's numbers are the library's: the same code, printed with round-trip precision
  // (observed equal bit for bit). Tightened from 1e-6 to 1e-12 relative.
  const std::vector<SeedCase> lib = run_seed_scenario(seed_problem(), false);
  for (const SeedCase& c : lib)
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(j[c.name]["max_abs_joint_error"][i].get<double>(),
                  c.result.metrics.max_abs_joint_error(i),
                  1e-12 * c.result.metrics.max_abs_joint_error(i) + 1e-15)
          << c.name << " joint " << i + 1;
}

TEST(CliSimulate, TableNamesTheThreeCases) {
  const std::string out = ::testing::TempDir() + "robotune_simulate_table";
  const auto r = run_command(cli() + " simulate --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* c : kCases) EXPECT_NE(r.out.find(c), std::string::npos) << c << "\n" << r.out;
  EXPECT_THROW(nlohmann::json::parse(r.out), nlohmann::json::exception) << "a table, not JSON";
}

TEST(CliSimulate, SingleRobustRunWithIkSetpoints) {
  const std::string out = ::testing::TempDir() + "robotune_simulate_single";
  std::remove((out + "/log.csv").c_str());
  const auto r = run_command(cli() +
                             " simulate --controller robust --setpoints ik --kp 100 --kd 20"
                             " --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_object());
  ASSERT_TRUE(j.contains("cost"));
  EXPECT_FALSE(j.contains("robust_nominal")) << "one run, not the comparison";
  EXPECT_EQ(j["setpoints"].get<std::string>(), "ik");
  EXPECT_EQ(j["controller"].get<std::string>(), "robust");
  ASSERT_TRUE(j["integrator"].is_string()) << j["integrator"];  // a name, not the enum's number
  EXPECT_EQ(j["integrator"].get<std::string>(), "rk4");
  int rows = 0;
  const std::string header = csv_header(out + "/log.csv", &rows);
  EXPECT_EQ(header.rfind("t,q_d1,q_d2,q_d3,q_d4,q1,", 0), 0u) << header;
  EXPECT_EQ(rows, 4001);
  // The same run in-process.
  Problem problem = seed_problem();
  problem.controller.type = ControllerType::kRobust;
  problem.controller.setpoints = SetpointSource::kIk;
  const SimulationResult<double, 4> lib = run_simulation(make_simulation_setup(problem), false);
  // Same code path, round-trip JSON: observed equal bit for bit. Tightened from 1e-6 to 1e-12.
  EXPECT_NEAR(j["cost"].get<double>(), lib.metrics.cost, 1e-12 * lib.metrics.cost);
}

TEST(CliSimulate, BadOptionsExitTwo) {
  const std::string out = ::testing::TempDir() + "robotune_simulate_bad";
  struct Case {
    std::string args, mention;
  };
  for (const Case& c : {Case{"--controller foo", "controller"}, Case{"--kp 1,2", "--kp"},
                        Case{"--dt 0", "--dt"},
                        Case{"--controller robust --model /nonexistent.yaml", "nonexistent"},
                        Case{"--eps 0", "--eps"}}) {
    const auto r = run_command(cli() + " simulate " + c.args + " --out " + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
}  // namespace robotune
