// Issue 13 items 6 and 12 through the CLI: problems/ur5_ceiling.yaml hangs the UR5 of
// problems/ur5_pick_place.yaml from a ceiling and carries its waypoints into the world frame
// by the same mount, so CLIK must make the same joint motion (an identity the two files do
// not share code for: the mount enters the chain, the waypoints are written by hand);
// inverse dynamics on the exact model still tracks to round-off under the turned gravity;
// and its generated scenario set is what tune evaluates.

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_json.hpp"

namespace robotune {
namespace {

const std::string kSource = ROBOTUNE_SOURCE_DIR;
const std::string kCeiling = kSource + "/problems/ur5_ceiling.yaml";
const std::string kUr5 = kSource + "/problems/ur5_pick_place.yaml";

nlohmann::json run_json(const std::string& args) { return testing::run_cli_json(args); }

std::string out_dir(const std::string& name) { return ::testing::TempDir() + "chain_mount_" + name; }

// The joint columns q1..q6 of a clik.csv, row by row.
std::vector<std::vector<double>> joint_columns(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,q1,q2,q3,q4,q5,q6,", 0), 0u) << line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<double> r;
    std::string cell;
    for (int k = 0; k < 7 && std::getline(s, cell, ','); ++k) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

TEST(ChainMount, TheCeilingMountedArmMakesTheSameJointMotion) {
  // --plot: the path and CLIK figures of the stages that ran (this test also runs under the
  // sanitizers, the report's code with it).
  const nlohmann::json hanging = run_json("clik --plot --problem " + kCeiling + " --out " + out_dir("ceiling"));
  ASSERT_FALSE(hanging.is_null());
  EXPECT_EQ(hanging["figures"].size(), 8u);  // path_3d, path_pose, clik_joints, clik_errors: PNG and SVG
  const nlohmann::json upright = run_json("clik --problem " + kUr5 + " --out " + out_dir("upright"));
  ASSERT_FALSE(hanging.is_null());
  ASSERT_FALSE(upright.is_null());
  EXPECT_LT(hanging["max_position_error"].get<double>(), 1e-6);
  EXPECT_LT(hanging["max_orientation_error"].get<double>(), 1e-6);
  const auto a = joint_columns(out_dir("ceiling") + "/clik.csv"), b = joint_columns(out_dir("upright") + "/clik.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1000u);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < 7; ++k) worst = std::max(worst, std::abs(a[i][k] - b[i][k]));
  // Measured 8.9e-16 rad: the waypoints are their formulas (pi, Rx(pi) p) evaluated by the
  // same parser, and the CLIK law is invariant under a rotation of the task frame, so only
  // round-off separates the two; 1e-9 leaves room for another compiler's rounding.
  EXPECT_LT(worst, 1e-9);
}

TEST(ChainMount, ExactModelTracksUnderTheTurnedGravityAndTheTorquesChange) {
  const nlohmann::json hanging = run_json("simulate --problem " + kCeiling + " --out " + out_dir("sim_ceiling"));
  const nlohmann::json upright = run_json("simulate --problem " + kUr5 + " --out " + out_dir("sim_upright"));
  ASSERT_FALSE(hanging.is_null());
  ASSERT_FALSE(upright.is_null());
  for (const auto& e : hanging["inverse_dynamics_exact"]["max_abs_joint_error"]) EXPECT_LT(e.get<double>(), 1e-9);
  // Same joint motion, other gravity: the nominal model's payload error now acts the other
  // way, so the tracking cost moves.
  const double h = hanging["inverse_dynamics_nominal"]["cost"].get<double>();
  const double u = upright["inverse_dynamics_nominal"]["cost"].get<double>();
  EXPECT_GT(std::abs(h - u), 1e-3 * u) << h << " vs " << u;
}

// A generated set is the plants it names: one scenario equal to the plant gives the
// tuning baseline of the problem without a set; moving the payload's centre of mass or its
// mass changes it (the chain tuner uses both).
TEST(ChainMount, AGeneratedScenarioIsThePlantItNames) {
  auto baseline = [&](const std::string& name, const std::string& tuning) {
    const std::string file = ::testing::TempDir() + "chain_mount_" + name + ".yaml";
    std::ofstream(file) << "extends: " << kUr5 << "\ntuning:\n" << tuning;
    const nlohmann::json j = run_json("tune --max-evals 1 --problem " + file + " --out " + out_dir("set_" + name));
    return j.is_null() ? -1.0 : j["baseline_cost"].get<double>();
  };
  const double plant = baseline("none", "  max_evaluations: 1\n");
  // payload unwritten: plant.payload (3 kg); the centre of mass written as the plant's.
  const double same = baseline("same", "  scenario_set: {payload_com: {z: 0.05}}\n");
  const double moved = baseline("moved", "  scenario_set: {payload_com: {z: 0.3}}\n");
  const double light = baseline("light", "  scenario_set: {payload: 0}\n");
  ASSERT_GT(plant, 0.0);
  EXPECT_DOUBLE_EQ(same, plant);
  EXPECT_GT(std::abs(moved - plant), 1e-3 * plant) << moved << " vs " << plant;
  EXPECT_GT(std::abs(light - plant), 1e-3 * plant) << light << " vs " << plant;
}

TEST(ChainMount, TuneEvaluatesEveryGeneratedScenario) {
  const nlohmann::json j = run_json("tune --problem " + kCeiling + " --max-evals 3 --out " + out_dir("tune"));
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["scenarios"], 8);  // tuning.scenario_set: samples: 8
  const int sims = j["simulations"].get<int>();
  EXPECT_EQ(sims % 8, 0) << sims;
  EXPECT_GE(sims, 16);  // the baseline and at least one evaluation, 8 plants each
  EXPECT_LE(sims, 32);
}

}  // namespace
}  // namespace robotune
