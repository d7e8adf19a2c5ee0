// robotune tune / simulate --gains / bench through the CLI.

#include <csignal>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/child_process.hpp"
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
  // The seed's BOBYQA run reaches 0.31× its baseline (robotune run); 0.5× leaves margin and
  // still fails a tuner that barely moves.
  EXPECT_LE(tuned, 0.5 * baseline);
  EXPECT_EQ(j["free"].size(), 10u);
  const auto s = run_command(cli() + " simulate --gains " + out + "/gains.yaml --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const double again = nlohmann::json::parse(s.out)["cost"];
  // Deterministic objective: the same gains give the same cost (1e-9 relative covers the
  // 17-digit round trip of the gains file).
  EXPECT_NEAR(again, tuned, 1e-9 * tuned);
  std::ifstream history(out + "/history.csv");
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header.substr(0, 36), "evaluation,cost,best_cost,gradient,k");
}

// Issue 13 item 9: on problems/tune_robust_pays.yaml (a payload range and mass error the
// nominal model does not know, the worst case over 16 generated plants, gains within the
// drives' bandwidth) the tuned robust controller beats the tuned inverse-dynamics
// controller, which tune_id_pays.yaml tunes on the same cost. Measured 1.68e-4 against
// 1.90e-4 with BOBYQA; the test asks for a 5 % margin.
TEST(CliTune, WhereRobustnessPaysTheTunedRobustControllerWins) {
  const std::string dir = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/";
  double cost[2] = {0.0, 0.0};
  const char* problems[2] = {"tune_robust_pays.yaml", "tune_id_pays.yaml"};
  for (int k = 0; k < 2; ++k) {
    const auto r = run_command(cli() + " tune --json --problem " + dir + problems[k] + " --out " +
                               ::testing::TempDir() + "robotune_pays_" + std::to_string(k));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["scenarios"], 16);
    cost[k] = j["tuned_cost"];
    EXPECT_LT(cost[k], j["baseline_cost"].get<double>());
  }
  EXPECT_LT(cost[0], 0.95 * cost[1]) << "robust " << cost[0] << ", inverse dynamics " << cost[1];
}

TEST(CliTune, BadOptionsExitTwo) {
  const std::string out = ::testing::TempDir() + "robotune_tune_bad";
  EXPECT_EQ(run_command(cli() + " tune --optimizer LN_BOBYQ --out " + out).status, 2);
  EXPECT_EQ(run_command(cli() + " tune --free kp,kz --out " + out).status, 2);
  EXPECT_EQ(run_command(cli() + " tune --max-evals -3 --out " + out).status, 2);
  EXPECT_EQ(run_command(cli() + " simulate --gains /nonexistent/gains.yaml").status, 2);
  EXPECT_FALSE(std::ifstream(out + "/gains.yaml").good());
}

// Issue 15 item 7: the child is started directly (a shell's `&` makes it ignore SIGINT);
// the test waits for a --progress line, so the handler (installed before any work) is in
// place; a handled stop exits 130 by itself (WIFEXITED), which death by the default
// handler (WIFSIGNALED) cannot fake; the kept gains reproduce their cost.
TEST(CliTune, InterruptKeepsTheBestGainsSoFar) {
  const std::string out = ::testing::TempDir() + "robotune_tune_int";
  std::filesystem::remove_all(out);
  const std::string json = out + ".json";
  testing::ChildProcess child({cli(), "tune", "--optimizer", "GN_ISRES", "--max-evals", "1000000",
                               "--progress", "--json", "--out", out},
                              json);
  ASSERT_TRUE(child.wait_for("simulation 5/", 60)) << child.stderr_text();
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int status = child.wait_exit(30);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << child.stderr_text();
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_NE(child.stderr_text().find("interrupted by SIGINT"), std::string::npos) << child.stderr_text();
  EXPECT_NE(child.stderr_text().find("kept the best gains"), std::string::npos) << child.stderr_text();
  const auto j = nlohmann::json::parse(testing::read_text(json));
  EXPECT_EQ(j["status"], "interrupted");
  const double tuned = j["tuned_cost"];
  ASSERT_TRUE(std::filesystem::exists(out + "/gains.yaml"));
  // The kept gains are those of an evaluation that ran to the end: simulate --gains
  // recomputes the same cost (the objective is deterministic; 1e-9 relative covers the
  // thread-order of the scenario sum).
  const auto s = run_command(cli() + " simulate --gains " + out + "/gains.yaml --json");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NEAR(nlohmann::json::parse(s.out)["cost"].get<double>(), tuned, 1e-9 * tuned);
}

// --threads sets the threads of one cost evaluation: scenario s runs on thread s mod T and
// writes only its own slot, so a 16-plant cost tunes to the same gains and cost on 1 and on
// 3 threads; 0 is a usage error.
TEST(CliTune, ThreadsDoNotChangeTheResult) {
  const std::string out = ::testing::TempDir() + "robotune_tune_threads";
  const std::string tune = cli() + " tune --problem " ROBOTUNE_SOURCE_DIR "/problems/tune_robust_pays.yaml "
                           "--optimizer LN_BOBYQA --max-evals 4 --json --out " + out;
  const auto one = run_command(tune + "1 --threads 1");
  const auto three = run_command(tune + "3 --threads 3");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(three.status, 0) << three.err;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(three.out);
  EXPECT_EQ(a["tuned_cost"].get<double>(), b["tuned_cost"].get<double>());
  EXPECT_EQ(a["gains"], b["gains"]);
  const auto zero = run_command(tune + "0 --threads 0");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--threads"), std::string::npos) << zero.err;
}

TEST(CliBench, WritesTheTableTheCsvAndTheFigure) {
  const std::string out = ::testing::TempDir() + "robotune_bench";
  const auto r = run_command(cli() + " bench --problems " ROBOTUNE_SOURCE_DIR
                             "/problems --optimizers LN_BOBYQA,LD_LBFGS --starts 2 --max-evals 6 --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The suite's 8 SCARA problems with a tuning section and its 5 robot-file problems
  // (scara_seed_chain inherits the seed's tuning section), × 2 optimizers × 2 starts: LD_LBFGS
  // runs on the robot files too, on their exact gradient.
  EXPECT_EQ(j["runs"].get<int>(), (8 + 5) * 2 * 2);
  EXPECT_EQ(j["not_run"].size(), 0u);
  std::ifstream csv(out + "/bench.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("problem,optimizer,start,final_cost,simulations,gradient_evaluations,"
                         "wall_time_s,success", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 52);
  for (const char* f : {"/bench.md", "/bench_convergence.png", "/bench_convergence.svg"}) {
    std::ifstream in(out + f, std::ios::binary);
    ASSERT_TRUE(in.good()) << f;
    in.seekg(0, std::ios::end);
    // A header-only bench.md or an empty figure is under 1 kB; real ones are several kB.
    EXPECT_GT(in.tellg(), 1000) << f;
  }
}

}  // namespace
}  // namespace robotune
