// robotune tune / simulate --gains / bench through the CLI.

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

TEST(CliTune, SeedBobyqaHalvesTheCostAndSimulateGainsReproducesIt) {
  const std::string out = ::testing::TempDir() + "robotune_tune";
  const auto r = run_command(cli() + " tune --optimizer LN_BOBYQA --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"baseline_cost", "tuned_cost", "simulations", "gradient_evaluations",
                          "wall_time_s", "status", "gains"})
    EXPECT_TRUE(j.contains(key)) << key;
  const double tuned = j["tuned_cost"], baseline = j["baseline_cost"];
  EXPECT_LE(tuned, 0.5 * baseline);
  EXPECT_EQ(j["free"].size(), 10u);
  const auto s = run_command(cli() + " simulate --gains " + out + "/gains.yaml --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const double again = nlohmann::json::parse(s.out)["cost"];
  EXPECT_NEAR(again, tuned, 1e-9 * tuned);
  std::ifstream history(out + "/history.csv");
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header.substr(0, 36), "evaluation,cost,best_cost,gradient,k");
}

TEST(CliTune, BadOptionsExitTwo) {
  const std::string out = ::testing::TempDir() + "robotune_tune_bad";
  EXPECT_EQ(run_command(cli() + " tune --optimizer LN_BOBYQ --out " + out).status, 2);
  EXPECT_EQ(run_command(cli() + " tune --free kp,kz --out " + out).status, 2);
  EXPECT_EQ(run_command(cli() + " tune --max-evals -3 --out " + out).status, 2);
  EXPECT_EQ(run_command(cli() + " simulate --gains /nonexistent/gains.yaml").status, 2);
  EXPECT_FALSE(std::ifstream(out + "/gains.yaml").good());
}

TEST(CliTune, InterruptKeepsTheBestGainsSoFar) {
  const std::string out = ::testing::TempDir() + "robotune_tune_int";
  std::remove((out + "/gains.yaml").c_str());
  const auto r = run_command("sh -c '" + cli() + " tune --optimizer GN_ISRES --max-evals 1000000 --out " +
                             out + " & pid=$!; sleep 2; kill -INT $pid; wait $pid; echo rc=$?'");
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << r.out << r.err;
  std::ifstream gains(out + "/gains.yaml");
  ASSERT_TRUE(gains.good());
  std::stringstream ss;
  ss << gains.rdbuf();
  EXPECT_NE(ss.str().find("tuned_cost"), std::string::npos);
}

TEST(CliBench, WritesTheTableTheCsvAndTheFigure) {
  const std::string out = ::testing::TempDir() + "robotune_bench";
  const auto r = run_command(cli() + " bench --problems " ROBOTUNE_SOURCE_DIR
                             "/problems --optimizers LN_BOBYQA,LD_LBFGS --starts 2 --max-evals 6 --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"].get<int>(), 6 * 2 * 2);
  std::ifstream csv(out + "/bench.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("problem,optimizer,start,final_cost,simulations,gradient_evaluations,"
                         "wall_time_s,success", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 24);
  for (const char* f : {"/bench.md", "/bench_convergence.png", "/bench_convergence.svg"}) {
    std::ifstream in(out + f, std::ios::binary);
    ASSERT_TRUE(in.good()) << f;
    in.seekg(0, std::ios::end);
    EXPECT_GT(in.tellg(), 1000) << f;
  }
}

}  // namespace
}  // namespace robotune
