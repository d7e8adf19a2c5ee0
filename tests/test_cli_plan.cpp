// robotune plan / clik through the CLI: plan.csv against an independent implementation of
// spec §5 at every sample, the CLIK's error bound, and exit status 2 naming the waypoint.

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/problem/load_problem.hpp"
#include "support/run_command.hpp"
#include "support/spec_path.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

std::vector<std::vector<double>> read_csv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(CliPlan, PlanCsvMatchesTheSpecAtEverySample) {
  const std::string out = ::testing::TempDir() + "robotune_plan";
  const auto r = run_command(cli() + " plan --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["arrival_time"].get<double>(), 3.4, 1e-12);
  ASSERT_EQ(j["closest_approach"].size(), 5u);
  std::string header;
  const auto rows = read_csv(out + "/plan.csv", &header);
  EXPECT_EQ(header, "t,px,py,pz,phi,vx,vy,vz,vphi,ax,ay,az,aphi");
  ASSERT_EQ(rows.size(), 4001u);
  testing::SpecPath spec;
  for (const auto& row : rows) {
    Eigen::Vector3d x, v, a;
    spec.eval(row[0], x, v, a);
    for (int i = 0; i < 3; ++i) {
      // plan.csv holds every digit (round trip); the reference is tests/support/spec_path.hpp,
      // written from the spec with the unsimplified formulas: they agree to round-off, and
      // 1e-9 leaves room for the reference's different operation order.
      EXPECT_NEAR(row[1 + i], x(i), 1e-9);
      EXPECT_NEAR(row[5 + i], v(i), 1e-9);
      EXPECT_NEAR(row[9 + i], a(i), 1e-9);
    }
  }
}

TEST(CliClik, SecondOrderErrorBelowBoundWithinLimits) {
  const std::string out = ::testing::TempDir() + "robotune_clik";
  const auto r = run_command(cli() + " clik --order 2 --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The library's RK4 CLIK reaches 2.1e-10 at the seed's 1 ms step (fourth order, see
  // Clik.SecondOrderFollowsTheSeedPath); the CLI must report the same order of magnitude.
  for (int i = 0; i < 4; ++i) EXPECT_LT(j["max_abs_error"][i].get<double>(), 1e-8);
  EXPECT_FALSE(j["joint_limits_violated"].get<bool>());
  std::string header;
  const auto rows = read_csv(out + "/clik.csv", &header);
  EXPECT_EQ(rows.size(), 4001u);
  EXPECT_EQ(header.substr(0, 8), "t,q1,q2,");
}

TEST(CliPlan, BadTrajectoriesExitTwoNamingTheWaypoint) {
  const std::string seed(seed_problem_text());
  struct Case {
    std::string from, to, waypoint;
  };
  for (const Case& c :
       {Case{"t: 2.0}", "t: 0.5}", "waypoints[2]"},
        Case{"anticipation: 0.2 ", "anticipation: 0.7 ", "waypoints[1]"},
        Case{"{p: [0.8, 0.0, 0.5]", "{p: [0.8, 0.9, 0.5]", "waypoints[3]"}}) {
    const std::string path =
        testing::write_temp("traj_" + c.waypoint + ".yaml", testing::replace_once(seed, c.from, c.to));
    const std::string out = ::testing::TempDir() + "robotune_bad_plan_" + c.waypoint.substr(10, 1);
    std::remove((out + "/plan.csv").c_str());
    const auto r = run_command(cli() + " plan --out " + out + " --problem " + path);
    EXPECT_EQ(r.status, 2) << c.to;
    EXPECT_NE(r.err.find(c.waypoint), std::string::npos) << r.err;
    EXPECT_FALSE(std::ifstream(out + "/plan.csv").good()) << "no output on a bad input";
  }
}

}  // namespace
}  // namespace robotune
