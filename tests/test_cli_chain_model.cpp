// Issue 13 items 3, 5 and 9 on a robot file's problem, through the CLI:
// - model files: `identify` writes identified.yaml, and `--model` / controller.model read it
//   back; the closed loop on the reloaded model costs what identification's closed loop on
//   the identified model in memory cost (the file is faithful), and bad model files are
//   input errors naming the file, the line and the key;
// - the `ik` setpoint source: on a square task (UR5, 6 joints, pose) its joint rates are the
//   exact derivatives of its positions, so inverse dynamics on the exact model tracks them
//   to the integrator's accuracy, and its positions are the CLIK's to the CLIK's error;
// - `robotune bench` on a folder holding robot-file problems;
// - Ctrl-C during a robot file's tuning keeps the best gains found so far.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "support/child_process.hpp"
#include "support/run_command.hpp"
#include "support/run_json.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

const std::string kSource = ROBOTUNE_SOURCE_DIR;
const std::string kUr5 = kSource + "/problems/ur5_pick_place.yaml";
const std::string kPanda = kSource + "/problems/panda_redundant.yaml";
const std::string kPandaFriction = kSource + "/problems/identification/panda_identification.yaml";

nlohmann::json run_json(const std::string& args, int expected_status = 0) {
  return testing::run_cli_json(args, expected_status);
}

std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "chain_model_" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Column `name` of a CSV file, every row.
std::vector<double> csv_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string header, cell;
  std::getline(in, header);
  std::stringstream h(header);
  int index = -1;
  for (int i = 0; std::getline(h, cell, ','); ++i)
    if (cell == name) index = i;
  EXPECT_GE(index, 0) << name << " in " << path;
  std::vector<double> out;
  for (std::string line; std::getline(in, line);) {
    std::stringstream row(line);
    for (int i = 0; std::getline(row, cell, ','); ++i)
      if (i == index) out.push_back(std::stod(cell));
  }
  return out;
}

TEST(ChainModelFile, IdentifyWritesAModelThatSimulateReadsBack) {
  const std::string d = fresh("roundtrip");
  const nlohmann::json id = run_json("identify --problem " + kUr5 + " --out " + d + "/id");
  ASSERT_FALSE(id.is_null());
  const std::string model = id["model_file"].get<std::string>();
  ASSERT_EQ(model, d + "/id/identified.yaml");
  const std::string text = read_text(model);
  EXPECT_NE(text.find("robot: serial_chain"), std::string::npos);
  EXPECT_NE(text.find("\"Fc-6\": "), std::string::npos);  // 14 parameters per joint, 84 in all
  const nlohmann::json sim = run_json("simulate --problem " + kUr5 + " --model " + model + " --out " + d + "/sim");
  ASSERT_FALSE(sim.is_null());
  EXPECT_EQ(sim["controller"]["model"], model);
  // The *_nominal cases run on the file's model: their costs are identification's closed
  // loop on the identified model, which never went through the file (17 significant digits:
  // the same doubles, so the same costs).
  const nlohmann::json& loop = id["closed_loop"];
  EXPECT_DOUBLE_EQ(sim["robust_nominal"]["cost"].get<double>(), loop["robust"]["cost_identified"].get<double>());
  EXPECT_DOUBLE_EQ(sim["inverse_dynamics_nominal"]["cost"].get<double>(),
                   loop["inverse-dynamics"]["cost_identified"].get<double>());
  // ... and not the nominal model's (which does not know the 3 kg part).
  EXPECT_LT(sim["inverse_dynamics_nominal"]["cost"].get<double>(),
            0.5 * loop["inverse-dynamics"]["cost_nominal"].get<double>());
  // controller.model in a problem file, relative to that file, is the same model.
  write_text(d + "/p.yaml", "extends: " + kUr5 + "\ncontroller:\n  model: id/identified.yaml\n");
  const nlohmann::json viaProblem = run_json("simulate --problem " + d + "/p.yaml --out " + d + "/sim2");
  ASSERT_FALSE(viaProblem.is_null());
  EXPECT_EQ(viaProblem["robust_nominal"]["cost"], sim["robust_nominal"]["cost"]);
  // The tuning runs its controller on it too: its baseline is the robust case's cost.
  const nlohmann::json tune = run_json("tune --problem " + d + "/p.yaml --max-evals 4 --out " + d + "/tune");
  ASSERT_FALSE(tune.is_null());
  EXPECT_DOUBLE_EQ(tune["baseline_cost"].get<double>(), sim["robust_nominal"]["cost"].get<double>());
}

TEST(ChainModelFile, BadModelFilesAreInputErrors) {
  const std::string d = fresh("bad");
  const nlohmann::json id = run_json("identify --no-closed-loop --problem " + kUr5 + " --out " + d + "/id");
  ASSERT_FALSE(id.is_null());
  const std::string good = read_text(id["model_file"].get<std::string>());
  struct Case {
    std::string name, text, expect;
  };
  const std::string m6 = good.substr(good.find("\"m6\": "), good.find('\n', good.find("\"m6\": ")) - good.find("\"m6\": "));
  const std::vector<Case> cases = {
      {"scara", read_text(kSource + "/problems/models/scara_identified.yaml"), "this is a SCARA model file"},
      {"joints", testing::replace_once(good, "\"joint2\"", "\"joint_a\""), "written for another robot"},
      {"misspelt", testing::replace_once(good, "\"Izz3\":", "\"Izz33\":"), "did you mean"},
      {"missing", testing::replace_once(good, "  " + m6 + "\n", ""), "parameters.m6: missing value"},
      {"nan", testing::replace_once(good, m6, "\"m6\": .nan"), "parameters.m6 = '.nan'"},
      {"kinematics", testing::replace_once(good, "{type: revolute", "{type: prismatic"), "written for another robot"},
      {"not_pd", testing::replace_once(good, m6, "\"m6\": -50"), "not positive definite"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = d + "/" + c.name + ".yaml";
    write_text(file, c.text);
    const auto r = run_command(cli() + " simulate --problem " + kUr5 + " --model " + file + " --out " + d + "/o_" + c.name);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d + "/o_" + c.name + "/log_robust_nominal.csv"));
  }
  // The Puma's DH joints are named as the UR5's (joint1..joint6): its kinematics tell them apart.
  const auto puma = run_command(cli() + " simulate --problem " + kSource + "/problems/puma560_weld.yaml --model " +
                                id["model_file"].get<std::string>() + " --out " + d + "/o_puma");
  EXPECT_EQ(puma.status, 2) << puma.err;
  EXPECT_NE(puma.err.find("the model file was written for another robot"), std::string::npos) << puma.err;
  // The line of the key is named.
  const std::string misspelt = d + "/misspelt.yaml";
  const auto r = run_command(cli() + " simulate --problem " + kUr5 + " --model " + misspelt + " --out " + d + "/o");
  EXPECT_NE(r.err.find(misspelt + ":" + std::to_string(testing::line_of(read_text(misspelt), "\"Izz33\""))),
            std::string::npos)
      << r.err;
  const auto exact = run_command(cli() + " simulate --problem " + kUr5 + " --model exact --out " + d + "/o");
  EXPECT_EQ(exact.status, 2);
  EXPECT_NE(exact.err.find("--model exact: not taken"), std::string::npos) << exact.err;
}

// A model file carries the Coulomb widths its F_c+ and F_c- were identified with: loaded
// into a problem whose robot has other widths (on a joint with Coulomb friction) it is an
// input error naming the joint and both widths, not the same coefficients silently under
// another friction law. The Panda with Gaz et al.'s friction (widths 0.12 to 0.39 rad/s)
// against the Panda with the sharp default (1e-3 rad/s).
TEST(ChainModelFile, TheCoulombWidthsGoWithTheModel) {
  const std::string d = fresh("widths");
  const nlohmann::json id = run_json("identify --no-closed-loop --problem " + kPandaFriction + " --out " + d + "/id");
  ASSERT_FALSE(id.is_null());
  const std::string wide = id["model_file"].get<std::string>();
  const std::string text = read_text(wide);
  const std::size_t at = text.find("\ncoulomb_width: [0.39077");  // joint 1's, as the problem's drives
  ASSERT_NE(at, std::string::npos) << text;
  const auto simulate = [&](const std::string& problem, const std::string& model, const std::string& out) {
    std::filesystem::remove_all(d + "/" + out);
    return run_command(cli() + " simulate --problem " + problem + " --model " + model + " --out " + d + "/" + out);
  };
  const auto same = simulate(kPandaFriction, wide, "same");
  EXPECT_EQ(same.status, 0) << same.err;
  const auto other = simulate(kPanda, wide, "other");
  EXPECT_EQ(other.status, 2) << other.err;
  // Every joint in one message, each with both widths and the drive key to give.
  for (const std::string& part : {wide + ":", std::string("coulomb_width"), std::string("on joints 'joint1' 0.39077 rad/s (the problem's 0.001), 'joint2' 0.22061 rad/s"),
                                  std::string("'joint7' 0.1935 rad/s (the problem's 0.001):"),
                                  std::string("(robot.drives.joint1.coulomb_width: 0.39077, robot.drives.joint2.coulomb_width: 0.22061, "),
                                  std::string("the drives are the simulated plant's too"),
                                  "identify the model on this problem (controller.model of " + kPanda + ")"})
    EXPECT_NE(other.err.find(part), std::string::npos) << part << "\n" << other.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/other/log_robust_nominal.csv"));
  // A file without the key (written before the widths were recorded) was identified with the
  // default: it loads where the robot has the default, and is refused where it has not.
  const std::size_t end = text.find('\n', at + 1);
  const std::string old = d + "/old.yaml";
  write_text(old, text.substr(0, at) + text.substr(end));
  EXPECT_EQ(simulate(kPanda, old, "old_sharp").status, 0);
  const auto old_wide = simulate(kPandaFriction, old, "old_wide");
  EXPECT_EQ(old_wide.status, 2) << old_wide.err;
  // No line to name for a missing key: the file and the default it means.
  EXPECT_NE(old_wide.err.find(old + ": coulomb_width (not in the file: the default 0.001): the file's F_c+"),
            std::string::npos) << old_wide.err;
  // Where a joint's F_c+ and F_c- are 0 its width does not matter: with every Coulomb
  // coefficient set to 0 the wide file loads on the sharp robot.
  std::string frictionless = text;
  for (int k = 1; k <= 7; ++k)
    for (const char* sign : {"+", "-"}) {
      const std::string key = std::string("\"Fc") + sign + std::to_string(k) + "\": ";
      const std::size_t from = frictionless.find(key);
      ASSERT_NE(from, std::string::npos) << key;
      const std::size_t to = frictionless.find('\n', from);
      frictionless.replace(from, to - from, key + "0");
    }
  write_text(d + "/frictionless.yaml", frictionless);
  const auto loads = simulate(kPanda, d + "/frictionless.yaml", "frictionless");
  EXPECT_EQ(loads.status, 0) << loads.err;
  // A width that is not > 0 is an error naming the joint.
  const std::size_t first = at + std::string("\ncoulomb_width: [").size();
  write_text(d + "/zero.yaml", text.substr(0, first) + "0" + text.substr(text.find(',', first)));
  const auto zero = simulate(kPandaFriction, d + "/zero.yaml", "zero");
  EXPECT_EQ(zero.status, 2) << zero.err;
  EXPECT_NE(zero.err.find("joint 'joint1': 0 (limit: > 0)"), std::string::npos) << zero.err;
}

TEST(ChainIkSetpoints, OnASquareTaskTheyAreExactAndMatchTheClik) {
  const std::string d = fresh("ik");
  const nlohmann::json ik = run_json("simulate --problem " + kUr5 + " --setpoints ik --out " + d + "/ik");
  const nlohmann::json clik = run_json("simulate --problem " + kUr5 + " --out " + d + "/clik");
  ASSERT_FALSE(ik.is_null());
  ASSERT_FALSE(clik.is_null());
  EXPECT_EQ(ik["controller"]["setpoints"], "ik");
  EXPECT_EQ(clik["controller"]["setpoints"], "clik");
  // q̇_d and q̈_d are the derivatives of q_d: the exact model's inverse dynamics tracks to
  // the integrator's accuracy (an error in either rate leaves an error of its size).
  for (const auto& e : ik["inverse_dynamics_exact"]["max_abs_joint_error"]) EXPECT_LT(e.get<double>(), 1e-9);
  // The IK's positions are the CLIK's, whose task error stays below 1e-6.
  double worst = 0.0;
  for (int i = 1; i <= 6; ++i) {
    const std::string col = "q_d" + std::to_string(i);
    const std::vector<double> a = csv_column(d + "/ik/log_inverse_dynamics_exact.csv", col),
                              b = csv_column(d + "/clik/log_inverse_dynamics_exact.csv", col);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 100u);
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(worst, 0.0);  // two different sources
}

TEST(ChainIkSetpoints, RedundantArmAndTheTuningsOwnSource) {
  const std::string d = fresh("ik_panda");
  const nlohmann::json ik = run_json("simulate --problem " + kPanda + " --setpoints ik --out " + d + "/ik");
  ASSERT_FALSE(ik.is_null());
  // The minimum-norm rates with their null-space rate, and positions kept on that flow by
  // the IK's minimum-norm correction of a carried-forward start (chain_ik_setpoint_table):
  // the exact model tracks them to 3e-7 rad here (1.3e-2 without the null-space rate).
  for (const auto& e : ik["inverse_dynamics_exact"]["max_abs_joint_error"]) EXPECT_LT(e.get<double>(), 1e-5);
  // tuning.evaluation.setpoints: ik tunes on its own setpoints.
  write_text(d + "/p.yaml", "extends: " + kUr5 + "\ntuning:\n  evaluation: {setpoints: ik}\n");
  const nlohmann::json t = run_json("tune --problem " + d + "/p.yaml --max-evals 3 --out " + d + "/tune");
  const nlohmann::json c = run_json("tune --problem " + kUr5 + " --max-evals 3 --out " + d + "/tune_clik");
  ASSERT_FALSE(t.is_null());
  ASSERT_FALSE(c.is_null());
  EXPECT_NE(t["baseline_cost"].get<double>(), c["baseline_cost"].get<double>());
  EXPECT_NEAR(t["baseline_cost"].get<double>(), c["baseline_cost"].get<double>(), 0.01 * c["baseline_cost"].get<double>());
}

// A suite in d/p of one SCARA problem (and the seed it extends, which has a tuning section
// too), one robot file's problem, and a robot file's problem whose tuning baseline fails
// (every state counts as diverged).
void write_bench_suite(const std::string& d) {
  std::filesystem::create_directories(d + "/p");
  for (const char* name : {"scara_seed.yaml", "tune_robust_noisy.yaml", "ur5_pick_place.yaml"})
    std::filesystem::copy_file(kSource + "/problems/" + name, d + "/p/" + name);
  std::filesystem::copy(kSource + "/robots", d + "/robots", std::filesystem::copy_options::recursive);
  write_text(d + "/p/z_fails.yaml", "extends: ur5_pick_place.yaml\nsimulation: {divergence_threshold: 1.0e-6}\n");
}

// bench.csv without its wall_time_s column, line by line.
std::vector<std::string> csv_without_wall_time(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::size_t from = 0;
    for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1)
      cells.push_back(line.substr(from, comma - from));
    cells.push_back(line.substr(from));
    if (cells.size() > 6) cells.erase(cells.begin() + 6);  // problem,...,gradient_evaluations,[wall_time_s],...
    std::string kept;
    for (const std::string& c : cells) kept += c + ",";
    out.push_back(kept);
  }
  return out;
}

TEST(ChainBench, RobotFileProblemsRunBesideTheScarasWithEveryOptimizer) {
  const std::string d = fresh("bench");
  // The failing problem is listed once as not run, and the others go on.
  write_bench_suite(d);
  const nlohmann::json j = run_json("bench --problems " + d + "/p --optimizers LN_BOBYQA,LD_LBFGS --starts 2 "
                                    "--max-evals 5 --no-figure --out " + d + "/o");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["runs"].get<int>(), 3 * 2 * 2);  // LD_LBFGS on the UR5 too, on its exact gradient
  ASSERT_EQ(j["not_run"].size(), 1u);
  EXPECT_EQ(j["not_run"][0]["problem"], "z_fails");
  EXPECT_EQ(j["not_run"][0]["optimizer"], "every optimizer");
  EXPECT_FALSE(j["best_known"].contains("z_fails"));
  EXPECT_NE(read_text(d + "/o/bench.md").find("## Not run"), std::string::npos);
  // Start 0 is `robotune tune` with the same budget: the same best cost.
  const nlohmann::json t = run_json("tune --problem " + d + "/p/ur5_pick_place.yaml --max-evals 5 --out " + d + "/t");
  ASSERT_FALSE(t.is_null());
  const std::vector<double> cost = csv_column(d + "/o/bench.csv", "final_cost"),
                            start = csv_column(d + "/o/bench.csv", "start"),
                            sims = csv_column(d + "/o/bench.csv", "simulations"),
                            gradients = csv_column(d + "/o/bench.csv", "gradient_evaluations");
  std::ifstream csv(d + "/o/bench.csv");
  std::vector<std::string> problems, optimizers;
  std::string line;
  std::getline(csv, line);
  // The columns scripts parse, in order; message (the solver's words on a failure) is last.
  EXPECT_EQ(line,
            "problem,optimizer,start,final_cost,simulations,gradient_evaluations,wall_time_s,success,baseline_cost,"
            "status,message");
  while (std::getline(csv, line)) {
    const std::size_t a = line.find(','), b = line.find(',', a + 1);
    problems.push_back(line.substr(0, a));
    optimizers.push_back(line.substr(a + 1, b - a - 1));
  }
  ASSERT_EQ(problems.size(), 12u);
  int ur5 = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    if (problems[k] != "ur5_pick_place") continue;
    ++ur5;
    EXPECT_LE(sims[k], 5) << k;  // the budget holds (NLopt's LD_LBFGS passes it unless stopped)
    if (optimizers[k] == "LD_LBFGS") {
      EXPECT_GT(gradients[k], 0) << k;  // the exact gradient of the chain's cost
      continue;
    }
    EXPECT_EQ(gradients[k], 0) << k;
    if (start[k] == 0) EXPECT_DOUBLE_EQ(cost[k], t["tuned_cost"].get<double>());
    else EXPECT_NE(cost[k], t["tuned_cost"].get<double>());  // a random start in the box
  }
  EXPECT_EQ(ur5, 4);
}

// A job array's shards (--shard I/K) merged (--merge) write the bench.csv of one run, wall
// times aside, for K = 2 and 3 (the runs of one problem spread over the shards; each shard
// meets the failing problem and the merge lists it once); a missing, repeated or foreign
// shard is an input error.
TEST(ChainBench, ShardsMergedEqualOneRun) {
  const std::string d = fresh("bench_shards");
  write_bench_suite(d);
  const std::string suite = "bench --problems " + d + "/p --optimizers LN_BOBYQA,LD_LBFGS --starts 2 --max-evals 5 ";
  const nlohmann::json one = run_json(suite + "--no-figure --json --out " + d + "/one");
  ASSERT_FALSE(one.is_null());
  const std::vector<std::string> expected = csv_without_wall_time(d + "/one/bench.csv");
  ASSERT_EQ(expected.size(), 13u);  // the header and 12 runs
  for (const int k : {2, 3}) {
    std::string dirs;
    int runs = 0;
    for (int i = 1; i <= k; ++i) {
      const std::string dir = d + "/s" + std::to_string(k) + "_" + std::to_string(i);
      const nlohmann::json s = run_json(suite + "--shard " + std::to_string(i) + "/" + std::to_string(k) +
                                        " --json --out " + dir);
      ASSERT_FALSE(s.is_null());
      EXPECT_EQ(s["shard"].get<int>(), i);
      EXPECT_FALSE(s.contains("best_known"));  // over every shard only
      runs += s["runs"].get<int>();
      dirs += " " + dir;
    }
    EXPECT_EQ(runs, 12) << k;
    const nlohmann::json m = run_json("bench --merge" + dirs + " --no-figure --json --out " + d + "/m" + std::to_string(k));
    ASSERT_FALSE(m.is_null());
    EXPECT_EQ(csv_without_wall_time(d + "/m" + std::to_string(k) + "/bench.csv"), expected) << k;
    EXPECT_EQ(m["best_known"], one["best_known"]) << k;
    EXPECT_EQ(m["not_run"], one["not_run"]) << k;
    EXPECT_EQ(m["successes"], one["successes"]) << k;
    EXPECT_TRUE(m["complete"].get<bool>());
  }
  const auto missing = run_command(cli() + " bench --merge " + d + "/s3_1 " + d + "/s3_3 --out " + d + "/bad");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("shard 2 of 3 missing"), std::string::npos) << missing.err;
  const auto twice = run_command(cli() + " bench --merge " + d + "/s2_1 " + d + "/s2_1 " + d + "/s2_2 --out " + d + "/bad");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("is also"), std::string::npos) << twice.err;
  const auto mixed = run_command(cli() + " bench --merge " + d + "/s2_1 " + d + "/s3_2 " + d + "/s3_3 --out " + d + "/bad");
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("not a shard of the same benchmark"), std::string::npos) << mixed.err;
  const auto bad = run_command(cli() + " " + suite + "--shard 3/2 --out " + d + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--shard 3/2"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/bad"));  // nothing half-written
}

// mpirun -n 2 and -n 3 (oversubscribed on two cores; CI runs as root): rank 0 hands the runs
// out and writes the bench.csv of one process, wall times aside. Another command under
// mpirun is refused: it would run whole on every rank.
TEST(ChainBench, MpiRanksWriteTheCsvOfOneProcess) {
  const std::string mpiexec = ROBOTUNE_MPIEXEC;
  if (mpiexec.empty()) GTEST_SKIP() << "built without MPI (ROBOTUNE_WITH_MPI off)";
  const std::string d = fresh("bench_mpi");
  write_bench_suite(d);
  const std::string suite = "bench --problems " + d + "/p --optimizers LN_BOBYQA,LD_LBFGS --starts 2 --max-evals 5 "
                            "--threads 1 --no-figure --json ";
  const nlohmann::json one = run_json(suite + "--out " + d + "/one");
  ASSERT_FALSE(one.is_null());
  EXPECT_EQ(one["ranks"].get<int>(), 1);
  const std::string launcher =
      mpiexec + " --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none -n ";
  for (const int k : {2, 3}) {
    const std::string out = d + "/mpi" + std::to_string(k);
    const auto r = run_command(launcher + std::to_string(k) + " " + cli() + " " + suite + "--out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);  // rank 0 alone prints
    EXPECT_EQ(j["ranks"].get<int>(), k);
    EXPECT_EQ(csv_without_wall_time(out + "/bench.csv"), csv_without_wall_time(d + "/one/bench.csv")) << k;
    EXPECT_EQ(j["best_known"], one["best_known"]) << k;
    EXPECT_EQ(j["not_run"], one["not_run"]) << k;
    EXPECT_TRUE(j["complete"].get<bool>());
  }
  const auto simulate = run_command(launcher + "2 " + cli() + " simulate --out " + d + "/simulate");
  EXPECT_NE(simulate.status, 0);
  EXPECT_NE(simulate.err.find("only `robotune bench` and `robotune tune` share their work"), std::string::npos)
      << simulate.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/simulate"));
  // tune shares its scenarios over the ranks, the SCARA's too (ScaraTuneRanks below).
  const auto tune = run_command(launcher + "2 " + cli() + " tune --max-evals 2 --out " + d + "/tune");
  EXPECT_EQ(tune.status, 0) << tune.err;
  EXPECT_TRUE(std::filesystem::exists(d + "/tune/gains.yaml"));
}

// Ctrl-C on mpirun (issue 16 item 7): Open MPI passes it on to every rank as SIGTERM; the
// ranks stop their runs, rank 0 writes what finished to bench.md marked incomplete, prints
// `complete: false` and exits 130 (mpirun itself exits 1 after a signal, whatever its
// ranks return: Open MPI 4.1's choice).
TEST(ChainBench, CtrlCOnMpirunWritesWhatFinishedMarkedIncomplete) {
  const std::string mpiexec = ROBOTUNE_MPIEXEC;
  if (mpiexec.empty()) GTEST_SKIP() << "built without MPI (ROBOTUNE_WITH_MPI off)";
  const std::string d = fresh("bench_mpi_stop");
  std::filesystem::create_directories(d + "/p");
  for (const char* name : {"scara_seed.yaml", "tune_robust_noisy.yaml"})
    std::filesystem::copy_file(kSource + "/problems/" + name, d + "/p/" + name);
  testing::ChildProcess child({mpiexec, "--allow-run-as-root", "--oversubscribe", "--mca",
                               "btl_vader_single_copy_mechanism", "none", "-n", "2", cli(), "bench", "--problems",
                               d + "/p", "--optimizers", "LN_BOBYQA,GN_ISRES", "--max-evals", "100000", "--threads",
                               "1", "--no-figure", "--json", "--out", d + "/o"},
                              d + "/bench.json");
  ::usleep(6000000);  // both ranks inside GN_ISRES's long runs by now
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int status = child.wait_exit(60);
  ASSERT_TRUE(WIFEXITED(status)) << "died by signal " << WTERMSIG(status) << ": " << child.stderr_text();
  EXPECT_NE(WEXITSTATUS(status), 0) << child.stderr_text();
  EXPECT_NE(child.stderr_text().find("robotune bench: interrupted by SIGTERM after"), std::string::npos)
      << child.stderr_text();
  EXPECT_EQ(child.stderr_text().find("MPI_ABORT"), std::string::npos) << child.stderr_text();  // rank 0 ends cleanly
  EXPECT_NE(read_text(d + "/o/bench.md").find("INCOMPLETE: interrupted by SIGTERM"), std::string::npos)
      << read_text(d + "/o/bench.md");
  const nlohmann::json j = nlohmann::json::parse(read_text(d + "/bench.json"));
  EXPECT_FALSE(j["complete"].get<bool>());
  EXPECT_EQ(j["ranks"].get<int>(), 2);
}

// A robot file's tuning under mpirun -n K shares each evaluation's scenarios over the ranks
// (issue 16 item 5): on the Panda with 12 sampled payloads, `tune --evaluate` prints the
// cost and exact gradient of one process bit for bit (JSON doubles round-trip) for K = 1, 2
// and 3, and a gradient-based tuning under -n 2 takes the same steps to the same gains.
TEST(ChainTuneRanks, ScenarioCostAndGradientAreThoseOfOneProcessForAnyK) {
  const std::string mpiexec = ROBOTUNE_MPIEXEC;
  if (mpiexec.empty()) GTEST_SKIP() << "built without MPI (ROBOTUNE_WITH_MPI off)";
  const std::string d = fresh("tune_mpi");
  const std::string problem = d + "/panda_set.yaml";
  write_text(problem, "extends: " + kSource + "/problems/panda_redundant.yaml\nsimulation: {duration: 0.4}\ntuning:\n  scenario_set: "
                      "{sampling: random, samples: 12, seed: 5, payload: [0, 3]}\n");
  const std::string evaluate = "tune --problem " + problem + " --evaluate --json";
  const nlohmann::json one = run_json(evaluate);
  ASSERT_FALSE(one.is_null());
  EXPECT_EQ(one["scenarios"].get<int>(), 12);
  EXPECT_EQ(one["ranks"].get<int>(), 1);
  ASSERT_EQ(one["gradient"].size(), 4u);  // kp_shared, kd_shared, rho, eps
  EXPECT_GT(std::abs(one["gradient"][0].get<double>()), 0.0);
  const std::string launcher =
      mpiexec + " --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none -n ";
  for (const int k : {1, 2, 3}) {
    const auto r = run_command(launcher + std::to_string(k) + " " + cli() + " " + evaluate);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);  // rank 0 alone prints
    EXPECT_EQ(j["ranks"].get<int>(), k);
    EXPECT_EQ(j["cost"], one["cost"]) << k;  // the same double, bit for bit
    EXPECT_EQ(j["gradient"], one["gradient"]) << k;
  }
  const std::string tune = "tune --problem " + problem + " --optimizer LD_LBFGS --max-evals 4 --json --out ";
  const nlohmann::json serial = run_json(tune + d + "/serial");
  ASSERT_FALSE(serial.is_null());
  const auto r = run_command(launcher + "2 " + cli() + " " + tune + d + "/ranks");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json ranks = nlohmann::json::parse(r.out);
  for (const char* key : {"baseline_cost", "tuned_cost", "gains", "simulations", "gradient_evaluations", "status"})
    EXPECT_EQ(ranks[key], serial[key]) << key;
  EXPECT_EQ(read_text(d + "/ranks/history.csv"), read_text(d + "/serial/history.csv"));
  // A baseline that fails: its scenarios run over the ranks (the others build no baseline of
  // their own), rank 0 finds the failure in the terms, says so once and exits 1, and the other
  // ranks are released; nothing aborts.
  write_text(d + "/fails.yaml", "extends: " + problem + "\nsimulation: {divergence_threshold: 1.0e-6}\n");
  const auto fails = run_command(launcher + "2 " + cli() + " tune --problem " + d + "/fails.yaml --out " + d + "/f");
  EXPECT_EQ(fails.status, 1) << fails.err;
  EXPECT_NE(fails.err.find("the tuning baseline"), std::string::npos) << fails.err;
  EXPECT_EQ(fails.err.find("MPI_ABORT"), std::string::npos) << fails.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/f/history.csv"));
}

// The SCARA's tuning under mpirun -n K (issue 16 item 5): rank 0 runs the optimizer and every
// evaluation's scenarios are shared over the ranks (the others hold objectives that only
// compute scenario terms). `tune --evaluate` on the payload sets prints the cost and exact
// gradient of one process bit for bit for K = 1, 2, 3; Ipopt with the peak commands as
// constraints (their gradients cross the ranks too) and pso_gen (whole generations) under
// -n 2 write the gains and history.csv of one process.
TEST(ScaraTuneRanks, CostGradientAndTuningAreThoseOfOneProcess) {
  const std::string mpiexec = ROBOTUNE_MPIEXEC;
  if (mpiexec.empty()) GTEST_SKIP() << "built without MPI (ROBOTUNE_WITH_MPI off)";
  const std::string d = fresh("scara_tune_mpi");
  const std::string launcher =
      mpiexec + " --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none -n ";
  for (const char* name : {"tune_robust_payloads_mean.yaml", "tune_robust_payloads_worst.yaml"}) {
    const std::string evaluate = "tune --problem " + kSource + "/problems/" + name + " --evaluate --json";
    const nlohmann::json one = run_json(evaluate + " --threads 1");
    ASSERT_FALSE(one.is_null()) << name;
    EXPECT_GE(one["scenarios"].get<int>(), 3) << name;
    EXPECT_GT(std::abs(one["gradient"][0].get<double>()), 0.0) << name;
    for (const int k : {1, 2, 3}) {
      const auto r = run_command(launcher + std::to_string(k) + " " + cli() + " " + evaluate);
      ASSERT_EQ(r.status, 0) << r.err;
      const nlohmann::json j = nlohmann::json::parse(r.out);  // rank 0 alone prints
      EXPECT_EQ(j["ranks"].get<int>(), k);
      EXPECT_EQ(j["cost"], one["cost"]) << name << ", K = " << k;  // the same double, bit for bit
      EXPECT_EQ(j["gradient"], one["gradient"]) << name << ", K = " << k;
    }
  }
  const std::string problem = kSource + "/problems/tune_robust_payloads_worst.yaml";
  for (const std::string how : {"--optimizer ipopt --constraints", "--optimizer pagmo_pso_gen"}) {
    const std::string tune = "tune --problem " + problem + " " + how + " --max-evals 30 --json --threads 1 --out ";
    const std::string tag = how.substr(12, 5);
    const auto serial = run_command(cli() + " " + tune + d + "/serial_" + tag);
    if (serial.status == 2 && serial.err.find("built without") != std::string::npos) continue;
    ASSERT_EQ(serial.status, 0) << serial.err;
    const auto r = run_command(launcher + "2 " + cli() + " " + tune + d + "/ranks_" + tag);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json one = nlohmann::json::parse(serial.out), two = nlohmann::json::parse(r.out);
    for (const char* key : {"baseline_cost", "tuned_cost", "gains", "simulations", "gradient_evaluations", "status"})
      EXPECT_EQ(two[key], one[key]) << how << ": " << key;
    EXPECT_GT(one["simulations"].get<int>(), 5) << how;
    EXPECT_EQ(read_text(d + "/ranks_" + tag + "/history.csv"), read_text(d + "/serial_" + tag + "/history.csv")) << how;
  }
}

// pagmo_pso_gen hands a whole generation to the batch evaluator: on a single-scenario Panda
// the candidates of a generation run on two threads or two ranks at once, and the tuning is
// that of one thread: the same costs, gains and history.csv.
TEST(ChainTuneRanks, PsoGenGenerationsRunAsOneBatchOnThreadsAndRanks) {
  const std::string d = fresh("tune_pso_batch");
  const std::string problem = d + "/panda_short.yaml";
  write_text(problem, "extends: " + kSource + "/problems/panda_redundant.yaml\nsimulation: {duration: 0.4}\n");
  const std::string tune = "tune --problem " + problem + " --optimizer pagmo_pso_gen --max-evals 20 --json ";
  const auto pagmo = run_command(cli() + " " + tune + "--threads 1 --out " + d + "/serial");
  if (pagmo.status == 2 && pagmo.err.find("built without pagmo2") != std::string::npos)
    GTEST_SKIP() << "built without pagmo2";
  ASSERT_EQ(pagmo.status, 0) << pagmo.err;
  const nlohmann::json serial = nlohmann::json::parse(pagmo.out);
  EXPECT_EQ(serial["simulations"].get<int>(), 16 + 1);  // a population of 8, one generation, the baseline
  const auto same = [&](const nlohmann::json& j, const std::string& dir, const std::string& how) {
    for (const char* key : {"baseline_cost", "tuned_cost", "gains", "simulations", "status"})
      EXPECT_EQ(j[key], serial[key]) << how << ": " << key;
    EXPECT_EQ(read_text(dir + "/history.csv"), read_text(d + "/serial/history.csv")) << how;
  };
  const nlohmann::json threads = run_json(tune + "--threads 2 --out " + d + "/threads");
  ASSERT_FALSE(threads.is_null());
  same(threads, d + "/threads", "2 threads");
  const std::string mpiexec = ROBOTUNE_MPIEXEC;
  if (mpiexec.empty()) return;
  const std::string launcher =
      mpiexec + " --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none -n 2 ";
  const auto r = run_command(launcher + cli() + " " + tune + "--threads 1 --out " + d + "/ranks");
  ASSERT_EQ(r.status, 0) << r.err;
  same(nlohmann::json::parse(r.out), d + "/ranks", "2 ranks");
}

TEST(ChainGradientTuning, IpoptAndTheLdMethodsTuneOnTheExactGradient) {
  const std::string d = fresh("gradient");
  for (const char* optimizer : {"ipopt", "LD_SLSQP"}) {
    const nlohmann::json j = run_json(std::string("tune --problem ") + kUr5 + " --optimizer " + optimizer +
                                      " --max-evals 12 --out " + d + "/" + optimizer);
    ASSERT_FALSE(j.is_null()) << optimizer;
    EXPECT_EQ(j["optimizer"], optimizer);
    EXPECT_GT(j["gradient_evaluations"].get<int>(), 0) << optimizer;
    EXPECT_LE(j["simulations"].get<int>(), 12 + 1 + 1) << optimizer;  // the budget and the baseline
    // Gradient steps from the problem's gains: the cost falls well below the baseline's.
    EXPECT_LT(j["tuned_cost"].get<double>(), 0.8 * j["baseline_cost"].get<double>()) << optimizer;
    EXPECT_EQ(j["status"].get<std::string>().rfind("failure", 0), std::string::npos) << optimizer << ": " << j["status"];
  }
  // pd-gravity on the Panda without saturation: the baseline's closed loop chatters out of the
  // joint limits within 0.02 s, its cost stays finite and its derivatives overflow. The tuning
  // stops at the first such gradient, says why, and keeps the baseline's gains.
  write_text(d + "/panda_pd.yaml", "extends: " + kPanda + "\ntuning: {controller: pd-gravity}\n");
  const nlohmann::json pd =
      run_json("tune --problem " + d + "/panda_pd.yaml --optimizer LD_LBFGS --max-evals 10 --out " + d + "/pd");
  ASSERT_FALSE(pd.is_null());
  // The status is the closed set's word; the cause is the message beside it (as the SCARA's).
  EXPECT_EQ(pd["status"], "failure");
  EXPECT_EQ(pd["message"].get<std::string>().rfind("the exact gradient is not finite at evaluation 1", 0), 0u)
      << pd["message"];
  EXPECT_EQ(pd["simulations"].get<int>(), 2);  // the baseline and the one evaluation
  EXPECT_LE(pd["tuned_cost"].get<double>(), pd["baseline_cost"].get<double>());
  // Settings a robot file's tuning does not take are input errors, not ignored.
  write_text(d + "/ineq.yaml", "extends: " + kUr5 + "\ntuning: {constraint: inequality}\n");
  write_text(d + "/fd.yaml", "extends: " + kUr5 + "\ntuning: {gradient: finite-difference}\n");
  for (const char* f : {"/ineq.yaml", "/fd.yaml"}) {
    const auto r = run_command(cli() + " tune --problem " + d + f + " --out " + d + "/bad");
    EXPECT_EQ(r.status, 2) << f << r.err;
    EXPECT_NE(r.err.find(f[1] == 'i' ? "tuning.constraint = inequality" : "tuning.gradient = finite-difference"),
              std::string::npos) << r.err;
  }
  // A derivative-free method evaluates no gradient.
  const nlohmann::json f = run_json(std::string("tune --problem ") + kUr5 + " --max-evals 4 --out " + d + "/free");
  ASSERT_FALSE(f.is_null());
  EXPECT_EQ(f["gradient_evaluations"].get<int>(), 0);
}

TEST(ChainTuneInterrupted, CtrlCKeepsTheBestGainsFoundSoFar) {
  const std::string d = fresh("interrupt");
  // A budget no test waits for; plan, CLIK and the baseline take well under a second here.
  testing::ChildProcess child({cli(), "tune", "--problem", kUr5, "--optimizer", "GN_ISRES", "--max-evals", "100000",
                               "--json", "--out", d + "/o"},
                              d + "/stdout.json");
  ::sleep(3);
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int status = child.wait_exit(30);
  ASSERT_TRUE(WIFEXITED(status)) << "died by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << child.stderr_text();
  EXPECT_NE(child.stderr_text().find("kept the best gains found so far"), std::string::npos) << child.stderr_text();
  const nlohmann::json j = nlohmann::json::parse(read_text(d + "/stdout.json"));
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_EQ(j["message"], "");  // a stop request is not a failure
  EXPECT_EQ(j["gains"].size(), 4u);  // kp_shared, kd_shared, rho, eps
  // history.csv holds every evaluation made; its best is the tuned cost, and the kept gains
  // are those of that evaluation (x, or 10^x for a gain searched on a log scale).
  const std::vector<double> cost = csv_column(d + "/o/history.csv", "cost");
  ASSERT_FALSE(cost.empty());
  const std::size_t best = static_cast<std::size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  ASSERT_LT(cost[best], j["baseline_cost"].get<double>());  // GN_ISRES finds better gains within seconds here
  EXPECT_DOUBLE_EQ(cost[best], j["tuned_cost"].get<double>());
  for (const auto& [name, value] : j["gains"].items()) {
    const double x = csv_column(d + "/o/history.csv", "x_" + name)[best], g = value.get<double>();
    EXPECT_TRUE(std::abs(g - x) <= 1e-12 * std::abs(g) || std::abs(g - std::pow(10.0, x)) <= 1e-9 * std::abs(g))
        << name << " = " << g << ", x = " << x;
  }
}

}  // namespace
}  // namespace robotune
