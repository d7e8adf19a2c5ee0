// Issue 13: the subcommands on a problem whose robot is a file (plan, clik, simulate,
// identify, tune) are the main job's stages, and `robotune ik` solves any chain's target.
// Checks: each command prints the figures `robotune run` prints for its stage (the same
// library call), writes its files, refuses the SCARA-only options with exit 2, and the
// IK's solution reproduces the target through `robotune model` (forward kinematics, an
// independent evaluation of the chain).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"
#include "support/run_json.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

const std::string kSource = ROBOTUNE_SOURCE_DIR;
const std::string kPanda = kSource + "/problems/panda_redundant.yaml";
const std::string kUr5 = kSource + "/problems/ur5_pick_place.yaml";

// `robotune ARGS [--json]`, its stdout parsed (null when the status is not `expected_status`).
nlohmann::json run_json(const std::string& args, int expected_status = 0, bool json = true) {
  return testing::run_cli_json(args, expected_status, json);
}

std::string out_dir(const std::string& name) { return ::testing::TempDir() + "chain_cmd_" + name; }

// The reference: `robotune run` on the Panda, whose stages the commands stop at. Run once per
// test process (CTest runs the tests of this file in parallel processes: one folder each).
const nlohmann::json& panda_run() {
  static const nlohmann::json j =
      run_json("run --problem " + kPanda + " --out " + out_dir("run_" + std::to_string(::getpid())));
  return j;
}

TEST(ChainCommands, PlanWritesThePosePathAndItsFigures) {
  const std::string out = out_dir("plan");
  const nlohmann::json j = run_json("plan --problem " + kPanda + " --out " + out);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["robot"]["dof"], 7);
  EXPECT_DOUBLE_EQ(j["arrival_time"].get<double>(), panda_run()["plan"]["arrival_time"].get<double>());
  EXPECT_EQ(j["closest_approach"], panda_run()["plan"]["closest_approach"]);
  EXPECT_EQ(j["file"], out + "/plan.csv");
  std::ifstream plan(out + "/plan.csv");
  std::string header;
  std::getline(plan, header);
  EXPECT_EQ(header, "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz");
  int rows = 0;
  for (std::string line; std::getline(plan, line);) ++rows;
  EXPECT_EQ(rows, j["samples"].get<int>());
  EXPECT_FALSE(std::filesystem::exists(out + "/clik.csv"));  // the plan stage only
}

TEST(ChainCommands, ClikReportsTheMarginWithAndWithoutTheNullSpaceMotion) {
  const std::string out = out_dir("clik");
  const nlohmann::json j = run_json("clik --problem " + kPanda + " --out " + out);
  ASSERT_FALSE(j.is_null());
  const nlohmann::json& run = panda_run()["clik"];
  for (const char* k : {"max_position_error", "max_orientation_error", "min_joint_limit_margin",
                        "min_joint_limit_margin_without_null_space"})
    EXPECT_DOUBLE_EQ(j[k].get<double>(), run[k].get<double>()) << k;
  EXPECT_LT(j["max_position_error"].get<double>(), 1e-6);
  EXPECT_LT(j["max_orientation_error"].get<double>(), 1e-6);
  // The problem's branch (problems/panda_redundant.yaml): inside the limits only with the
  // null-space motion.
  EXPECT_GT(j["min_joint_limit_margin"].get<double>(), 0.1);
  EXPECT_LT(j["min_joint_limit_margin_without_null_space"].get<double>(), 0.0);
  ASSERT_EQ(j["joint_limit_margins"].size(), 7u);
  double smallest = 1e300;
  for (const auto& m : j["joint_limit_margins"]) smallest = std::min(smallest, m.get<double>());
  EXPECT_DOUBLE_EQ(smallest, j["min_joint_limit_margin"].get<double>());
  EXPECT_EQ(j["order"], 2);
  EXPECT_EQ(j["file"], out + "/clik.csv");
  EXPECT_TRUE(std::filesystem::exists(out + "/clik.csv"));
  // First order on the same task: another CLIK, still on the path.
  const nlohmann::json first = run_json("clik --order 1 --problem " + kPanda + " --out " + out_dir("clik1"));
  ASSERT_FALSE(first.is_null());
  EXPECT_EQ(first["order"], 1);
  EXPECT_NE(first["max_position_error"].get<double>(), j["max_position_error"].get<double>());
  EXPECT_LT(first["max_position_error"].get<double>(), 1e-3);
}

TEST(ChainCommands, SimulateRunsTheThreeCasesOfTheMainJob) {
  const std::string out = out_dir("simulate");
  const nlohmann::json j = run_json("simulate --problem " + kUr5 + " --out " + out);
  ASSERT_FALSE(j.is_null());
  const nlohmann::json run = run_json("run --problem " + kUr5 + " --out " + out_dir("ur5_run"))["simulate"];
  for (const char* c : {"inverse_dynamics_exact", "inverse_dynamics_nominal", "robust_nominal"}) {
    SCOPED_TRACE(c);
    EXPECT_EQ(j[c]["status"], "ok");
    EXPECT_DOUBLE_EQ(j[c]["cost"].get<double>(), run[c]["cost"].get<double>());
    EXPECT_EQ(j[c]["log"], out + "/log_" + std::string(c) + ".csv");
    EXPECT_TRUE(std::filesystem::exists(out + "/log_" + std::string(c) + ".csv"));
  }
  for (const auto& e : j["inverse_dynamics_exact"]["max_abs_joint_error"]) EXPECT_LT(e.get<double>(), 1e-9);
  // A higher robust gain changes the robust case and leaves inverse dynamics as it was; a
  // higher K_P changes inverse dynamics too.
  const nlohmann::json k = run_json("simulate --problem " + kUr5 + " --rho 200 --out " + out_dir("simulate2"));
  ASSERT_FALSE(k.is_null());
  EXPECT_NE(k["robust_nominal"]["cost"].get<double>(), j["robust_nominal"]["cost"].get<double>());
  EXPECT_EQ(k["inverse_dynamics_nominal"]["cost"].get<double>(), j["inverse_dynamics_nominal"]["cost"].get<double>());
  const nlohmann::json g = run_json("simulate --problem " + kUr5 + " --kp 400 --out " + out_dir("simulate3"));
  ASSERT_FALSE(g.is_null());
  EXPECT_NE(g["inverse_dynamics_nominal"]["cost"].get<double>(), j["inverse_dynamics_nominal"]["cost"].get<double>());
}

TEST(ChainCommands, IdentifyPrintsEveryBaseParameterAndTheClosedLoop) {
  const nlohmann::json j = run_json("identify --problem " + kPanda + " --out " + out_dir("identify"));
  ASSERT_FALSE(j.is_null());
  const nlohmann::json& run = panda_run()["identify"];
  EXPECT_EQ(j["base_parameters"], run["base_parameters"]);
  EXPECT_EQ(j["validation_rms_torque"], run["validation_rms_torque"]);
  EXPECT_EQ(j["closed_loop"], run["closed_loop"]);
  ASSERT_EQ(j["parameters"].size(), j["base_parameters"].get<std::size_t>());
  // Each well-excited estimate within its reported relative error of the plant's truth.
  double worst = 0.0;
  for (const auto& p : j["parameters"]) {
    const double e = p["estimate"].get<double>(), t = p["truth"].get<double>();
    // (β̂ − β)/|β|, or β̂ − β where β = 0 (a rotor or friction parameter the plant does not have).
    if (t == 0.0) EXPECT_NEAR(p["relative_error"].get<double>(), e, 1e-15) << p["name"];
    else EXPECT_NEAR(std::abs(p["relative_error"].get<double>() * t), std::abs(e - t), 1e-9 * (1.0 + std::abs(t)))
        << p["name"];
    if (!p["poorly_excited"].get<bool>()) worst = std::max(worst, std::abs(p["relative_error"].get<double>()));
  }
  EXPECT_DOUBLE_EQ(worst, j["max_relative_error"].get<double>());
  const nlohmann::json bare = run_json("identify --no-closed-loop --problem " + kPanda + " --out " + out_dir("identify2"));
  ASSERT_FALSE(bare.is_null());
  EXPECT_FALSE(bare.contains("closed_loop"));
  EXPECT_EQ(bare["parameters"], j["parameters"]);
}

TEST(ChainCommands, TuneLowersTheCostWithinItsBudget) {
  const std::string out = out_dir("tune");
  const nlohmann::json j = run_json("tune --problem " + kUr5 + " --max-evals 12 --out " + out);
  ASSERT_FALSE(j.is_null());
  EXPECT_LT(j["tuned_cost"].get<double>(), j["baseline_cost"].get<double>());
  // 12 evaluations and the baseline, one scenario each.
  EXPECT_LE(j["simulations"].get<int>(), 13);
  EXPECT_EQ(j["optimizer"], "LN_BOBYQA");
  EXPECT_EQ(j["history_file"], out + "/history.csv");
  std::ifstream history(out + "/history.csv");
  int rows = -1;
  for (std::string line; std::getline(history, line);) ++rows;
  EXPECT_EQ(rows, j["simulations"].get<int>() - 1);
  EXPECT_FALSE(std::filesystem::exists(out + "/log_robust_nominal.csv"));  // no control cases
  // The UR5's sixth joint can be named (kp1..kp6), a seventh cannot.
  const nlohmann::json six = run_json("tune --problem " + kUr5 + " --free kp6,kd_shared --max-evals 4 --out " + out_dir("tune6"));
  ASSERT_FALSE(six.is_null());
  EXPECT_EQ(six["free"], nlohmann::json({"kp6", "kd_shared"}));
  const auto seven = run_command(cli() + " tune --problem " + kUr5 + " --free kp7 --out " + out_dir("tune7"));
  EXPECT_EQ(seven.status, 2);
  EXPECT_NE(seven.err.find("unknown gain 'kp7'"), std::string::npos) << seven.err;
  EXPECT_NE(seven.err.find("kp1..kp6"), std::string::npos) << seven.err;
}

TEST(ChainCommands, ScaraOnlyOptionsAreUsageErrors) {
  std::filesystem::remove_all(out_dir("refused"));  // a previous run's, if any
  for (const std::string& args : {"clik --method transpose --problem " + kUr5, "simulate --controller robust --problem " + kUr5,
                                  "identify --excitation seed --problem " + kUr5, "tune --sweep 5 --problem " + kUr5}) {
    const auto r = run_command(cli() + " " + args + " --out " + out_dir("refused"));
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("ur5_pick_place.yaml"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not taken"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out_dir("refused")));  // refused before the output folder
  const auto k = run_command(cli() + " simulate --problem " + kUr5 + " --kp 1,2,3 --out " + out_dir("refused"));
  EXPECT_EQ(k.status, 2);
  EXPECT_NE(k.err.find("--kp 1,2,3: 3 values given; the robot has 6 joints"), std::string::npos) << k.err;
}

// The tool pose of `q` from `robotune model --robot`: [x, y, z, qw, qx, qy, qz] as text.
std::string pose_of(const std::string& robot, const std::string& q, Eigen::Matrix4d* T) {
  const auto r = run_command(cli() + " model --robot " + robot + " --q " + q);
  EXPECT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) (*T)(a, b) = j["pose"][a][b].get<double>();
  const Eigen::Quaterniond u(Eigen::Matrix3d(T->topLeftCorner<3, 3>()));
  std::ostringstream s;
  s.precision(17);
  s << (*T)(0, 3) << "," << (*T)(1, 3) << "," << (*T)(2, 3) << "," << u.w() << "," << u.x() << "," << u.y() << "," << u.z();
  return s.str();
}

TEST(ChainCommands, IkPoseRoundTripsThroughTheForwardKinematics) {
  for (const char* robot : {"ur5.yaml", "panda.yaml", "puma560.yaml"}) {
    SCOPED_TRACE(robot);
    const std::string file = kSource + "/robots/" + robot;
    Eigen::Matrix4d T;
    // A configuration inside each robot's joint limits.
    const std::string q0 = std::string(robot) == "panda.yaml" ? "0.3,-0.4,0.2,-2.0,0.1,1.8,0.5"
                           : std::string(robot) == "ur5.yaml" ? "0.3,-1.0,1.2,-0.5,0.8,0.4"
                                                              : "0.3,0.6,-1.2,0.5,0.8,0.4";
    const std::string pose = pose_of(file, q0, &T);
    const nlohmann::json j = run_json("ik --robot " + file + " --pose " + pose, 0, false);
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["task"], "pose");
    EXPECT_LT(j["position_error"].get<double>(), 1e-9);
    EXPECT_LT(j["orientation_error"].get<double>(), 1e-8);
    std::string q;
    for (const auto& v : j["solutions"][0]) q += (q.empty() ? "" : ",") + std::to_string(v.get<double>());
    Eigen::Matrix4d back;
    pose_of(file, q, &back);
    // std::to_string keeps 6 decimals of q: the pose agrees to about 1e-6 m per joint.
    EXPECT_LT((back - T).cwiseAbs().maxCoeff(), 1e-5);
    for (const auto& m : j["joint_limit_margins"]) EXPECT_GE(m.get<double>(), 0.0);
  }
}

TEST(ChainCommands, IkOnAProblemsRobotAndItsErrors) {
  // From the problem's q_start, the first waypoint of the UR5 problem (its position task part).
  const nlohmann::json j = run_json("ik --problem " + kUr5 + " --position -0.55,-0.25,0.35", 0, false);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["task"], "position");
  EXPECT_LT(j["position_error"].get<double>(), 1e-9);
  const auto far = run_command(cli() + " ik --robot " + kSource + "/robots/ur5.yaml --position 3,0,0.3");
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("is not reached by"), std::string::npos) << far.err;
  // A start outside the limits is refused, naming the joint and its limits.
  const auto start = run_command(cli() + " ik --robot " + kSource + "/robots/panda.yaml --x 0.4,0.1,0.5,0.3 --q-start 0,0,0,-1.5,0,9,0");
  EXPECT_EQ(start.status, 2);
  EXPECT_NE(start.err.find("q6 = 9 is outside joint 6's limits"), std::string::npos) << start.err;
  const auto few = run_command(cli() + " ik --robot " + kSource + "/robots/ur5.yaml --pose 0.4,0,0.3");
  EXPECT_EQ(few.status, 2);
  EXPECT_NE(few.err.find("3 values given; expected X,Y,Z,QW,QX,QY,QZ"), std::string::npos) << few.err;
  const auto bad = run_command(cli() + " ik --robot " + kSource + "/robots/ur5.yaml --pose 0.4,0,0.3,1,0,0,0.5");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("the quaternion QW,QX,QY,QZ has norm"), std::string::npos) << bad.err;
  const auto scara = run_command(cli() + " ik --pose 0.4,0,0.3,1,0,0,0");
  EXPECT_EQ(scara.status, 2);
  EXPECT_NE(scara.err.find("closed form"), std::string::npos) << scara.err;
}

}  // namespace
}  // namespace robotune
