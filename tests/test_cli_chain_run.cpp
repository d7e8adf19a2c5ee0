// Issue 13: problem files for robot files (per-joint keys sized by the chain, orientations
// of waypoints, payload bodies) and `robotune run --problem` on the UR5, the Panda and a
// user's URDF that is not in robots/, end to end.

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/error.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/run_command.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

const std::string kSource = ROBOTUNE_SOURCE_DIR;

// A problem for the UR5 written in the source tree's problems/ folder (the robot path is
// relative to it), with `extra` appended.
Problem ur5_problem(const std::string& extra) {
  const std::string text = "robot: {file: ../robots/ur5.yaml}\n" + extra;
  return parse_problem(text, kSource + "/problems/test_chain.yaml");
}

std::string error_of(const std::string& extra) {
  try {
    ur5_problem(extra);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ChainProblemFile, PerJointKeysAreSizedByTheChain) {
  const Problem p = ur5_problem(
      "controller: {kp: [1, 2, 3, 4, 5, 6], kd: 7}\n"
      "simulation: {noise_q: 1.0e-4}\n"
      "cost: {weights: [1, 1, 1, 0.5, 0.5, 0.5]}\n"
      "identification: {noise_tau: [0.1, 0.1, 0.1, 0.02, 0.02, 0.02]}\n");
  ASSERT_EQ(p.chain.dof, 6);
  EXPECT_EQ(p.chain.controller_kp.size(), 6);
  EXPECT_DOUBLE_EQ(p.chain.controller_kp(5), 6.0);
  EXPECT_TRUE((p.chain.controller_kd.array() == 7.0).all());
  EXPECT_TRUE((p.chain.noise_q.array() == 1e-4).all());
  EXPECT_DOUBLE_EQ(p.chain.weights(3), 0.5);
  EXPECT_DOUBLE_EQ(p.chain.id_noise_tau(0), 0.1);
  // Defaults sized by the chain: the seed's scalar defaults on every joint.
  const Problem d = ur5_problem("");
  EXPECT_EQ(d.chain.controller_kp.size(), 6);
  EXPECT_TRUE((d.chain.controller_kp.array() == 100.0).all());
  EXPECT_TRUE((d.chain.weights.array() == 1.0).all());
  EXPECT_EQ(d.plant_payload, 0.0);  // a robot file carries no payload unless written
}

TEST(ChainProblemFile, AWrongCountNamesTheKeyTheCountAndTheChain) {
  const std::string m = error_of("controller:\n  kp: [1, 2, 3, 4]\n");
  EXPECT_NE(m.find("test_chain.yaml:3"), std::string::npos) << m;
  EXPECT_NE(m.find("controller.kp"), std::string::npos) << m;
  EXPECT_NE(m.find("4 values given"), std::string::npos) << m;
  EXPECT_NE(m.find("(6 joints)"), std::string::npos) << m;
  const std::string n = error_of("simulation:\n  noise_q: [0, 0, 0, 0, 0, 0, 0]\n");
  EXPECT_NE(n.find("simulation.noise_q: 7 values given"), std::string::npos) << n;
  const std::string w = error_of("tuning:\n  evaluation: {weights: [1, 1]}\n");
  EXPECT_NE(w.find("tuning.evaluation.weights: 2 values given"), std::string::npos) << w;
  const std::string neg = error_of("controller: {kd: [1, 1, 1, -1, 1, 1]}\n");
  EXPECT_NE(neg.find("value 4 (joint joint4) is -1"), std::string::npos) << neg;
}

TEST(ChainProblemFile, TuningGainsArePerJointOfTheChain) {
  const Problem p = ur5_problem("tuning:\n  free:\n    - {name: kp6, lower: 10, upper: 100}\n    - {name: kd_shared, lower: 1, upper: 10}\n");
  ASSERT_EQ(p.tuning.free.size(), 2u);
  EXPECT_EQ(p.tuning.free[0].name, "kp6");
  const std::string m = error_of("tuning:\n  free:\n    - {name: kp7, lower: 10, upper: 100}\n");
  EXPECT_NE(m.find("kp7"), std::string::npos) << m;
  const std::string twice = error_of(
      "tuning:\n  free:\n    - {name: kp, lower: 10, upper: 100}\n    - {name: kp3, lower: 10, upper: 100}\n");
  EXPECT_NE(twice.find("listed twice"), std::string::npos) << twice;
}

TEST(ChainProblemFile, WaypointOrientationsAndPayloadBodies) {
  const Problem p = ur5_problem(
      "plant: {payload: 2, payload_com: [0, 0, 0.1], payload_inertia: [0.01, 0.02, 0.015]}\n"
      "trajectory:\n  task: pose\n  waypoints:\n"
      "    - {p: [0.1, 0.2, 0.3], rpy: [pi, 0, pi/2], t: 0}\n"
      "    - {p: [0.1, 0.2, 0.4], quaternion: [0, 1, 0, 0], t: 1}\n"
      "    - {p: [0.1, 0.2, 0.5], t: 2}\n");
  ASSERT_EQ(p.chain.waypoints.size(), 3u);
  ASSERT_TRUE(p.chain.waypoints[0].rotation.has_value());
  // rpy [pi, 0, pi/2]: Rz(pi/2) Rx(pi) maps x to y, y to x and z to -z.
  const Eigen::Matrix3d R0 = *p.chain.waypoints[0].rotation;
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  EXPECT_LT((R0 - expected).cwiseAbs().maxCoeff(), 1e-12);
  // quaternion [w, x, y, z] = [0, 1, 0, 0]: a half turn about x.
  EXPECT_LT((*p.chain.waypoints[1].rotation - Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_FALSE(p.chain.waypoints[2].rotation.has_value());  // held from the previous one
  EXPECT_EQ(p.chain.waypoints[1].line, 7);  // line 1 is robot:, 2 plant:, 6 the first waypoint
  EXPECT_DOUBLE_EQ(p.plant_payload, 2.0);
  EXPECT_DOUBLE_EQ(p.chain.plant_payload_com(2), 0.1);
  EXPECT_DOUBLE_EQ(p.chain.plant_payload_inertia(1, 1), 0.02);

  const std::string q = error_of(
      "trajectory:\n  waypoints:\n    - {p: [0, 0, 0], quaternion: [1, 0.1, 0, 0], t: 0}\n    - {p: [0, 0, 1], t: 1}\n");
  EXPECT_NE(q.find("test_chain.yaml:4"), std::string::npos) << q;
  EXPECT_NE(q.find("unit quaternion"), std::string::npos) << q;
  const std::string i = error_of("plant: {payload: 1, payload_inertia: [1, 0.1, 0.1]}\n");
  EXPECT_NE(i.find("plant.payload_inertia"), std::string::npos) << i;
  EXPECT_NE(i.find("triangle inequality"), std::string::npos) << i;
  // The SCARA's sections keep their keys: a payload body is a robot file's.
  try {
    parse_problem("extends: <seed>\nplant: {payload_com: [0, 0, 1]}\n", "inline.yaml");
    ADD_FAILURE() << "payload_com accepted for the SCARA";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("payload_com"), std::string::npos) << e.what();
  }
}

// The must-show figures of issue 13 on one problem's `run --json`.
nlohmann::json check_run(const std::string& problem, int dof) {
  const std::string out = ::testing::TempDir() + "chain_run_" + std::to_string(dof);
  const auto r = run_command(cli() + " run --problem " + kSource + "/problems/" + problem + " --out " + out + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  if (r.status != 0) return {};
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"]["dof"], dof);
  // Second-order CLIK, steps split at the breakpoints: below 1e-6 m and 1e-6 rad.
  EXPECT_LT(j["clik"]["max_position_error"].get<double>(), 1e-6);
  EXPECT_LT(j["clik"]["max_orientation_error"].get<double>(), 1e-6);
  EXPECT_TRUE(j["clik"].contains("min_joint_limit_margin"));
  EXPECT_TRUE(j["clik"].contains("min_joint_limit_margin_without_null_space"));
  // Inverse dynamics on the exact model tracks the CLIK's setpoints to round-off.
  const auto& exact = j["simulate"]["inverse_dynamics_exact"]["max_abs_joint_error"];
  EXPECT_EQ(exact.size(), static_cast<std::size_t>(dof));
  for (const auto& e : exact) EXPECT_LT(e.get<double>(), 1e-9);
  for (const char* c : {"inverse_dynamics_nominal", "robust_nominal"}) {
    EXPECT_EQ(j["simulate"][c]["status"], "ok") << c;
    EXPECT_GT(j["simulate"][c]["cost"].get<double>(), j["simulate"]["inverse_dynamics_exact"]["cost"].get<double>());
  }
  // Robust control on the identified model: at most 1.1 x the exact model, below the nominal.
  const auto& cl = j["identify"]["closed_loop"]["robust"];
  EXPECT_LE(cl["cost_identified"].get<double>(), 1.1 * cl["cost_exact"].get<double>());
  EXPECT_LT(cl["cost_identified"].get<double>(), cl["cost_nominal"].get<double>());
  // Held-out torque RMS near the torque noise (0.05 N m) on every joint.
  for (const auto& v : j["identify"]["validation_rms_torque"]) {
    EXPECT_GT(v.get<double>(), 0.04);
    EXPECT_LT(v.get<double>(), 0.07);
  }
  // Tuning at least halves the baseline cost.
  EXPECT_LE(j["tune"]["tuned_cost"].get<double>(), 0.5 * j["tune"]["baseline_cost"].get<double>());
  for (const char* f : {"plan.csv", "clik.csv", "log_inverse_dynamics_exact.csv", "log_robust_nominal.csv",
                        "identified_base_parameters.csv", "history.csv"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  return j;
}

TEST(ChainRun, Ur5PickPlaceEndToEnd) { check_run("ur5_pick_place.yaml", 6); }

TEST(ChainRun, PandaRedundantEndToEnd) {
  const nlohmann::json j = check_run("panda_redundant.yaml", 7);
  ASSERT_FALSE(j.is_null());
  // The null-space motion keeps the joints inside their limits where the free self-motion
  // of this branch leaves them (the problem file's comment).
  EXPECT_EQ(j["clik"]["redundancy"], 1);
  EXPECT_GT(j["clik"]["min_joint_limit_margin"].get<double>(), 0.1);
  EXPECT_LT(j["clik"]["min_joint_limit_margin_without_null_space"].get<double>(), 0.0);
  EXPECT_FALSE(j["clik"]["joint_limits_violated"].get<bool>());
}

TEST(ChainRun, PlanAndClikCsvColumns) {
  const std::string out = ::testing::TempDir() + "chain_run_csv";
  const auto r = run_command(cli() + " run --problem " + kSource + "/problems/ur5_pick_place.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream plan(out + "/plan.csv");
  std::string header;
  std::getline(plan, header);
  EXPECT_EQ(header, "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz");
  std::ifstream clik(out + "/clik.csv");
  std::getline(clik, header);
  EXPECT_EQ(header.rfind("t,q1,", 0), 0u) << header;
  EXPECT_NE(header.find(",qw,qx,qy,qz,position_error,orientation_error"), std::string::npos) << header;
}

// A user's own arm, not in robots/: a 3-joint URDF written here, position task.
TEST(ChainRun, AUsersUrdfRunsWithNoCodeChange) {
  const std::string dir = ::testing::TempDir() + "users_arm/";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "arm.urdf") << R"(<?xml version="1.0"?>
<robot name="users_arm">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.15 0 0"/><mass value="1.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.005"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="60" velocity="3"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="60" velocity="3"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="30" velocity="3"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0.25 0 0"/></joint>
</robot>
)";
  std::ofstream(dir + "arm.yaml") << R"(robot: {file: arm.urdf}
plant: {payload: 0.5}
trajectory:
  task: position
  q_start: [0.1, 0.3, 0.6]
  duration: 2.0
  waypoints:
    - {p: [0.35, 0.05, 0.15], t: 0}
    - {p: [0.30, 0.20, 0.25], t: 1.0}
    - {p: [0.40, 0.00, 0.20], t: 1.6}
simulation: {duration: 2.0}
cost: {effort_weight: 1.0e-4}
identification: {duration: 6.0, validation_duration: 2.0}
tuning: {max_evaluations: 20}
)";
  const auto r = run_command(cli() + " run --problem " + dir + "arm.yaml --out " + dir + "out --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"]["dof"], 3);
  EXPECT_EQ(j["robot"]["task"], "position");
  EXPECT_LT(j["clik"]["max_position_error"].get<double>(), 1e-6);
  for (const auto& e : j["simulate"]["inverse_dynamics_exact"]["max_abs_joint_error"]) EXPECT_LT(e.get<double>(), 1e-9);
  EXPECT_LT(j["tune"]["tuned_cost"].get<double>(), j["tune"]["baseline_cost"].get<double>());
}

// The seed with its robot as the SCARA chain file (problems/scara_seed_chain.yaml): the
// chain pipeline's three control cases print the seed's max |q~| to 1e-9 relative.
TEST(ChainRun, SeedAsAChainFileTracksAsTheSeed) {
  const std::string dir = ::testing::TempDir() + "seed_chain/";
  std::filesystem::create_directories(dir);
  // A short tuning: the comparison is about the control cases.
  std::ofstream(dir + "seed_chain.yaml") << "extends: " << kSource << "/problems/scara_seed_chain.yaml\n"
                                         << "tuning: {max_evaluations: 3}\n";
  const auto seed = run_command(cli() + " run --out " + dir + "seed --json");
  ASSERT_EQ(seed.status, 0) << seed.err;
  const auto chain = run_command(cli() + " run --problem " + dir + "seed_chain.yaml --out " + dir + "chain --json");
  ASSERT_EQ(chain.status, 0) << chain.err;
  const nlohmann::json a = nlohmann::json::parse(seed.out), b = nlohmann::json::parse(chain.out);
  EXPECT_EQ(b["robot"]["dof"], 4);
  for (const char* c : {"inverse_dynamics_exact", "inverse_dynamics_nominal", "robust_nominal"}) {
    SCOPED_TRACE(c);
    const auto& ea = a["simulate"][c]["max_abs_joint_error"];
    const auto& eb = b["simulate"][c]["max_abs_joint_error"];
    ASSERT_EQ(ea.size(), 4u);
    ASSERT_EQ(eb.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      const double x = ea[i].get<double>(), y = eb[i].get<double>();
      EXPECT_LE(std::abs(x - y), 1e-9 * std::max(std::abs(x), std::abs(y)) + 1e-13) << "joint " << i + 1 << ": " << x << " vs " << y;
    }
    const double ca = a["simulate"][c]["cost"].get<double>(), cb = b["simulate"][c]["cost"].get<double>();
    EXPECT_LE(std::abs(ca - cb), 1e-9 * std::abs(ca)) << ca << " vs " << cb;
  }
}

TEST(ChainRun, AnUnreachableWaypointNamesItsLine) {
  const std::string dir = ::testing::TempDir() + "chain_unreachable/";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "far.yaml") << "robot: {file: " << kSource << "/robots/ur5.yaml}\n"
                                  << "trajectory:\n  task: position\n  waypoints:\n"
                                  << "    - {p: [-0.5, -0.2, 0.3], t: 0}\n"
                                  << "    - {p: [3.0, 0.0, 0.3], t: 1}\n";
  const auto r = run_command(cli() + " run --problem " + dir + "far.yaml --out " + dir + "out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("far.yaml:6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not reachable"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "out/plan.csv"));
}

// A spatial arm of n revolute joints, written here (not in robots/): axes z y y z y z y z …,
// a 0.3 m pedestal, 0.16 m links before the y joints and 0.12 m before the z joints, a
// 0.1 m tool.
std::string serial_arm_urdf(int n) {
  const std::string axes = "zyyzyzyzyzyzyzyz";
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<robot name=\"arm" << n << "\">\n  <link name=\"l0\"/>\n";
  for (int k = 1; k <= n; ++k) {
    const bool y = axes[static_cast<std::size_t>(k - 1)] == 'y';
    const char* origin = k == 1 ? "0 0 0.3" : (y ? "0.16 0 0" : "0 0 0.12");
    u << "  <link name=\"l" << k << "\"><inertial><origin xyz=\"0.05 0 0.02\"/><mass value=\"" << 3.0 - 0.18 * k
      << "\"/><inertia ixx=\"0.010\" ixy=\"0\" ixz=\"0\" iyy=\"0.012\" iyz=\"0\" izz=\"0.008\"/></inertial></link>\n"
      << "  <joint name=\"j" << k << "\" type=\"revolute\"><parent link=\"l" << k - 1 << "\"/><child link=\"l" << k
      << "\"/><origin xyz=\"" << origin << "\"/><axis xyz=\"" << (y ? "0 1 0" : "0 0 1")
      << "\"/><limit lower=\"-2.9\" upper=\"2.9\" effort=\"150\" velocity=\"3\"/></joint>\n";
  }
  u << "  <link name=\"tool\"/>\n  <joint name=\"tool_joint\" type=\"fixed\"><parent link=\"l" << n
    << "\"/><child link=\"tool\"/><origin xyz=\"0.1 0 0\"/></joint>\n</robot>\n";
  return u.str();
}

bool built_for(int joints) {
  const std::vector<int> counts = chain_pipeline_joint_counts();
  return std::find(counts.begin(), counts.end(), joints) != counts.end();
}

// More joints than the Panda: 8 (a 7-joint arm on a rail, in joint count), on the 6-D pose
// task with two degrees of redundancy, through every stage of the main job.
TEST(ChainRun, AnEightJointArmRunsThePipeline) {
  if (!built_for(8)) GTEST_SKIP() << "this build has no pipeline for 8 joints (ROBOTUNE_CHAIN_JOINT_COUNTS)";
  const std::string dir = ::testing::TempDir() + "arm8/";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "arm8.urdf") << serial_arm_urdf(8);
  // q_start puts the tool at [0.5522 0.2338 -0.2000] (the forward kinematics of the URDF
  // above, by hand); the orientation is held at the first waypoint's.
  std::ofstream(dir + "arm8.yaml") << R"(robot: {file: arm8.urdf}
plant: {payload: 0.5}
trajectory:
  task: pose
  q_start: [0.2, 0.5, 0.7, 0.1, 0.6, 0.2, 0.4, 0.1]
  duration: 2.0
  waypoints:
    - {p: [0.552, 0.234, -0.200], t: 0}
    - {p: [0.50, 0.30, -0.15], t: 1.0}
    - {p: [0.58, 0.20, -0.12], t: 1.6}
simulation: {duration: 2.0}
cost: {effort_weight: 1.0e-4}
identification: {duration: 30.0, validation_duration: 4.0}
tuning: {max_evaluations: 20}
)";
  const auto r = run_command(cli() + " run --problem " + dir + "arm8.yaml --out " + dir + "out --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"]["dof"], 8);
  EXPECT_EQ(j["clik"]["redundancy"], 2);
  EXPECT_LT(j["clik"]["max_position_error"].get<double>(), 1e-6);
  EXPECT_LT(j["clik"]["max_orientation_error"].get<double>(), 1e-6);
  const auto& exact = j["simulate"]["inverse_dynamics_exact"]["max_abs_joint_error"];
  ASSERT_EQ(exact.size(), 8u);
  for (const auto& e : exact) EXPECT_LT(e.get<double>(), 1e-9);
  const auto& cl = j["identify"]["closed_loop"]["robust"];
  // 30 s of excitation: 80 base parameters, 50 of them poorly excited, and still the
  // identified model controls as well as the exact one to 10 %.
  EXPECT_LE(cl["cost_identified"].get<double>(), 1.1 * cl["cost_exact"].get<double>());
  EXPECT_LT(cl["cost_identified"].get<double>(), cl["cost_nominal"].get<double>());
  ASSERT_EQ(j["identify"]["validation_rms_torque"].size(), 8u);
  for (const auto& v : j["identify"]["validation_rms_torque"]) {  // the torque noise, 0.05 N m
    EXPECT_GT(v.get<double>(), 0.04);
    EXPECT_LT(v.get<double>(), 0.07);
  }
  EXPECT_LT(j["tune"]["tuned_cost"].get<double>(), j["tune"]["baseline_cost"].get<double>());
}

// A joint count this build lacks names the setting that adds it; one beyond the largest
// that can be compiled says so. Both are input errors (exit 2) before any output.
TEST(ChainRun, AJointCountThisBuildLacksNamesTheSetting) {
  const std::string dir = ::testing::TempDir() + "arm_counts/";
  std::filesystem::create_directories(dir);
  for (const int n : {9, kMaxChainJobJoints + 1}) {
    SCOPED_TRACE(n);
    if (built_for(n)) continue;
    const std::string name = "arm" + std::to_string(n);
    std::ofstream(dir + name + ".urdf") << serial_arm_urdf(n);
    std::ofstream(dir + name + ".yaml") << "robot: {file: " << name << ".urdf}\n"
                                        << "trajectory:\n  task: position\n  waypoints:\n"
                                        << "    - {p: [0.5, 0.1, 0.2], t: 0}\n    - {p: [0.5, 0.2, 0.2], t: 1}\n";
    const auto r = run_command(cli() + " run --problem " + dir + name + ".yaml --out " + dir + name);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(name + ".yaml:1"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("has " + std::to_string(n) + " moving joints"), std::string::npos) << r.err;
    if (n <= kMaxChainJobJoints) {
      std::vector<int> counts = chain_pipeline_joint_counts();  // this build's counts and n
      counts.push_back(n);
      std::sort(counts.begin(), counts.end());
      std::string with;
      for (const int c : counts) with += (with.empty() ? "" : ";") + std::to_string(c);
      EXPECT_NE(r.err.find("-DROBOTUNE_CHAIN_JOINT_COUNTS=\"" + with + "\""), std::string::npos) << r.err;
    } else {
      EXPECT_NE(r.err.find("takes 1 to 12 joints"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir + name + "/plan.csv"));
  }
}

// A task with more rows than the arm has joints is an input error at the task key (or the
// trajectory section, when the task is the default pose), before any stage runs.
TEST(ChainProblemFile, ATaskWithMoreRowsThanJointsNamesTheKey) {
  const std::string dir = ::testing::TempDir() + "arm_rows/";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "arm2.urdf") << serial_arm_urdf(2);
  std::ofstream(dir + "arm5.urdf") << serial_arm_urdf(5);
  const std::string waypoints = "  waypoints:\n    - {p: [0.3, 0.1, 0.2], t: 0}\n    - {p: [0.3, 0.2, 0.2], t: 1}\n";
  std::ofstream(dir + "position.yaml") << "robot: {file: arm2.urdf}\ntrajectory:\n  task: position\n" << waypoints;
  std::ofstream(dir + "pose.yaml") << "robot: {file: arm5.urdf}\ntrajectory:\n" << waypoints;
  std::ofstream(dir + "joint.yaml") << "robot: {file: arm2.urdf}\ntrajectory:\n  space: joint\n  waypoints:\n"
                                    << "    - {q: [0, 0], t: 0}\n    - {q: [0.5, 0.5], t: 1}\n";
  const auto error = [&](const std::string& name) -> std::string {
    try {
      load_problem(dir + name);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  const std::string a = error("position.yaml");
  EXPECT_NE(a.find("position.yaml:3"), std::string::npos) << a;
  EXPECT_NE(a.find("trajectory.task = 'position': the position task has 3 rows"), std::string::npos) << a;
  EXPECT_NE(a.find("(2 joints)"), std::string::npos) << a;
  EXPECT_NE(a.find("trajectory.space: joint"), std::string::npos) << a;
  EXPECT_EQ(error("joint.yaml"), "");  // a joint-space path takes the 2-joint arm
  const auto r = run_command(cli() + " run --problem " + dir + "position.yaml --out " + dir + "out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "out"));
  // The default pose task on 5 joints: the problem loads (model and ik take its robot), the
  // pipeline refuses it at the robot.file line.
  EXPECT_EQ(error("pose.yaml"), "");
  const auto b = run_command(cli() + " run --problem " + dir + "pose.yaml --out " + dir + "out");
  EXPECT_EQ(b.status, 2) << b.err;
  EXPECT_NE(b.err.find("pose.yaml:1: robot.file"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("has 5 moving joints, fewer than the 6 rows of the pose task"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("trajectory.task: position"), std::string::npos) << b.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "out"));
}

// The joint counts the library dispatches to are the ones CMake configured (a stale or
// mistyped list would otherwise only show as a skipped test).
TEST(ChainRun, TheBuildHasTheConfiguredJointCounts) {
  std::vector<int> configured;
  std::stringstream list(ROBOTUNE_CONFIGURED_CHAIN_JOINT_COUNTS);
  for (std::string item; std::getline(list, item, ',');) configured.push_back(std::stoi(item));
  std::sort(configured.begin(), configured.end());
  configured.erase(std::unique(configured.begin(), configured.end()), configured.end());
  EXPECT_EQ(chain_pipeline_joint_counts(), configured) << ROBOTUNE_CONFIGURED_CHAIN_JOINT_COUNTS;
}

}  // namespace
}  // namespace robotune
