// robotune run (the main job) and a successful robotune identify through the CLI: exit
// status, every output file, the JSON summary's keys and the spec's expectations on its
// numbers; an identified model and a logged data file read back through the CLI.

#include <sys/stat.h>

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

TEST(CliRun, SeedPipelineWritesEveryOutputAndMeetsTheSpec) {
  const std::string out = ::testing::TempDir() + "robotune_run_" + std::to_string(::getpid());
  const auto r = run_command(cli() + " run --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* file : {"plan.csv", "clik.csv", "log_inverse_dynamics_exact.csv",
                           "log_inverse_dynamics_nominal.csv", "log_robust_nominal.csv",
                           "data.csv", "identified.yaml", "gains.yaml", "history.csv"})
    EXPECT_TRUE(is_file(out + "/" + file)) << file;
  for (const char* key : {"plan", "clik", "simulate", "identify", "tune", "wall_time_s"})
    ASSERT_TRUE(j.contains(key)) << key << " in " << r.out;
  const auto& sim = j["simulate"];
  // Spec §8: exact-model inverse dynamics tracks to numerical precision (observed 0; 1e-8
  // is the bound of the library's own test, InverseDynamicsOnTheExactModelTracksToRoundOff),
  // the nominal model's error is largest on joint 3 and the robust controller reduces it.
  const auto err = [&](const char* c, int i) { return sim[c]["max_abs_joint_error"][i].get<double>(); };
  for (int i = 0; i < 4; ++i) EXPECT_LT(err("inverse_dynamics_exact", i), 1e-8) << i;
  for (int i : {0, 1, 3}) EXPECT_GT(err("inverse_dynamics_nominal", 2), err("inverse_dynamics_nominal", i));
  EXPECT_LT(err("robust_nominal", 2), err("inverse_dynamics_nominal", 2));
  // The identified model brings both controllers close to the exact model: within 5 % of
  // the nominal model's excess cost (the criterion of
  // Identification.ControlOnTheIdentifiedModelComesCloseToTheExactModel).
  for (const char* c : {"robust", "inverse-dynamics"}) {
    const auto& cl = j["identify"]["closed_loop"][c];
    const double id = cl["cost_identified"], nom = cl["cost_nominal"], ex = cl["cost_exact"];
    EXPECT_LT(std::abs(id - ex), 0.05 * (nom - ex)) << c;
  }
  // Tuning improves on its baseline: the seed's BOBYQA run reaches 0.31× (robotune run);
  // 0.8× is far from that and far from noise (the cost is deterministic).
  EXPECT_LT(j["tune"]["tuned_cost"].get<double>(), 0.8 * j["tune"]["baseline_cost"].get<double>());

  // The written gains and model files are read back by the commands that use them.
  const auto g = run_command(cli() + " simulate --gains " + out + "/gains.yaml --json");
  ASSERT_EQ(g.status, 0) << g.err;
  EXPECT_NEAR(nlohmann::json::parse(g.out)["cost"].get<double>(), j["tune"]["tuned_cost"].get<double>(),
              1e-12 * j["tune"]["tuned_cost"].get<double>());
  const auto m = run_command(cli() + " simulate --controller robust --model " + out +
                             "/identified.yaml --json --out " + out + "/sim");
  EXPECT_EQ(m.status, 0) << m.err;
}

TEST(CliIdentify, GeneratedDataThenTheWrittenLogIdentifyAndValidate) {
  const std::string out = ::testing::TempDir() + "robotune_identify_" + std::to_string(::getpid());
  const auto r = run_command(cli() + " identify --no-closed-loop --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(is_file(out + "/identified.yaml"));
  EXPECT_TRUE(is_file(out + "/data.csv"));
  EXPECT_EQ(j["validation_source"], "simulated validation trajectory");
  ASSERT_EQ(j["parameters"].size(), 13u);
  EXPECT_TRUE(j["physically_consistent"].get<bool>());
  ASSERT_TRUE(j["loss"].is_string()) << j["loss"];  // a name, not the enum's number
  EXPECT_EQ(j["loss"].get<std::string>(), "none");
  // The seed's noise (σ_τ = 0.05, 20-bit encoders) over 8 s: the well-excited parameters
  // come within 0.5 % of the truth (robotune run: 0.0047); 2 % leaves a factor 4.
  for (const auto& p : j["parameters"]) {
    const std::string name = p["name"];
    if (name == "F11" || name == "F22") continue;  // poorly excited, below the torque noise
    EXPECT_LT(std::abs(p["relative_error"].get<double>()), 0.02) << name;
  }
  // The log the run wrote identifies again, now validated on its own held-out end (with
  // the Huber loss: at 1 σ of the weighted residuals it leaves Gaussian noise nearly as is).
  const auto again = run_command(cli() + " identify --no-closed-loop --json --loss huber --data " + out +
                                 "/data.csv --out " + out + "/again");
  ASSERT_EQ(again.status, 0) << again.err;
  const auto k = nlohmann::json::parse(again.out);
  EXPECT_EQ(k["loss"], "huber");
  EXPECT_EQ(k["validation_source"], "held-out log (the last 20 % of the samples)");
  // Torque noise σ = 0.05 N m: a model that fits predicts held-out torques to about σ
  // (observed ≤ 0.074 N m on joint 1 for the simulated validation; 0.1 leaves room).
  for (int i = 0; i < 4; ++i) EXPECT_LT(k["validation_rms_torque"][i].get<double>(), 0.1) << i;
}

}  // namespace
}  // namespace robotune
