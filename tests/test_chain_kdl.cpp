// Every chain algorithm against Orocos KDL reading the same URDF through kdl_parser
// (issue 12, item 7), at random states for the UR5, the Panda, the Puma 560 and a user's arm
// that is not in robots/: tool pose, geometric Jacobian, B, g, C q̇, τ and forward dynamics,
// to 1e-9 relative to max(1, ‖·‖∞), motors and friction off (KDL models neither). The
// `robotune model --robot` JSON is checked against KDL the same way.

#include <cmath>
#include <random>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/model/scara.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "support/kdl_compare.hpp"
#include "support/kdl_urdf.hpp"
#include "support/json_eigen.hpp"
#include "support/run_command.hpp"
#include "support/user_arm_urdf.hpp"

namespace robotune {
namespace {

using Chain = SerialChain<double, Eigen::Dynamic>;
using test::random_state;
using State = test::RandomState;
const std::string kRobots = std::string(ROBOTUNE_SOURCE_DIR) + "/robots/";
constexpr double kTol = test::kKdlTol;  // 1e-9, issue 12 (see support/kdl_compare.hpp)

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return test::rel_error(a, b); }

void compare_with_kdl(const ChainDescription& d, const KDL::Chain& kchain, const std::string& what,
                      int count = 40) {
  test::compare_with_kdl(d, kchain, d.gravity, what, count);
}

struct RobotCase {
  std::string name, file, base, tip;
};
void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.file; }

class ChainVsKdl : public ::testing::TestWithParam<RobotCase> {};

TEST_P(ChainVsKdl, EveryAlgorithmAtRandomStates) {
  const RobotCase& c = GetParam();
  ChainDescription d = load_urdf(kRobots + c.file, {c.base, c.tip});
  strip_motors_and_friction(d);
  compare_with_kdl(d, test::kdl_chain_from_urdf(kRobots + c.file, c.base, c.tip), c.name);
}

INSTANTIATE_TEST_SUITE_P(
    Robots, ChainVsKdl,
    ::testing::Values(RobotCase{"ur5", "ur5.urdf", "base_link", "tool0"},
                      RobotCase{"panda", "panda.urdf", "panda_link0", "panda_link8"},
                      RobotCase{"puma560", "puma560.urdf", "base_link", "tool0"}),
    [](const ::testing::TestParamInfo<RobotCase>& i) { return i.param.name; });

TEST(ChainVsKdl, UserArmWithPrismaticJointAndOddAxes) {
  ChainDescription d = parse_urdf(test::user_arm_urdf(), "user_arm.urdf");
  strip_motors_and_friction(d);
  compare_with_kdl(d, test::kdl_chain_from_urdf(test::user_arm_urdf(), "world", "gripper", true), "user_arm");
}

TEST(ChainVsKdl, PumaDhFileIsTheRobotOfPumaUrdf) {
  // robots/puma560.yaml (the DH loader) and robots/puma560.urdf (this loader) are written
  // separately from the same table; motors and friction off, both must be KDL's Puma.
  ChainDescription d = load_dh_file(kRobots + "puma560.yaml");
  strip_motors_and_friction(d);
  compare_with_kdl(d, test::kdl_chain_from_urdf(kRobots + "puma560.urdf", "base_link", "tool0"), "puma560.yaml");
}

TEST(ChainVsKdl, SubChainChosenByBaseAndTip) {
  // The Panda from link 2 to link 6: four joints, the base moved; KDL cuts the same chain.
  ChainDescription d = load_urdf(kRobots + "panda.urdf", {"panda_link2", "panda_link6"});
  strip_motors_and_friction(d);
  ASSERT_EQ(d.joints.size(), 4u);
  compare_with_kdl(d, test::kdl_chain_from_urdf(kRobots + "panda.urdf", "panda_link2", "panda_link6"),
                   "panda 2-6", 10);
}

TEST(ScaraUrdf, WithTheProblemsMotorsEqualsScaraModel) {
  // robots/scara_seed.urdf has the seed's links only; the motors come as the problem's drive
  // data (full rotor model, F_v = kr² Fm, spec §1), the payload on the tool frame. Together
  // they must give ScaraModel's closed forms (spec §4) to rounding.
  const ScaraParameters p;  // the seed values
  ChainDescription d = load_urdf(kRobots + "scara_seed.urdf");
  std::vector<JointDriveOverride> drives;
  for (int i = 0; i < 4; ++i) {
    JointDriveOverride o;
    o.joint = "joint" + std::to_string(i + 1);
    o.gear_ratio = p.kr[i];
    o.rotor_inertia = p.Im[i];
    o.armature_only = false;
    o.viscous = p.kr[i] * p.kr[i] * p.Fm[i];
    drives.push_back(o);
  }
  apply_drive_overrides(d, drives, "scara_seed.yaml");
  for (double payload : {0.0, 5.0}) {
    const SerialChain<double, 4> chain = SerialChain<double, 4>(d).with_payload(payload, Eigen::Vector3d::Zero());
    const ScaraModel<double> scara = ScaraModel<double>::from_physical(p, payload, JointLimits<4>());
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 100; ++k) {
      const Vector<double, 4> q(1.5 * u(rng), 1.5 * u(rng), 0.6 + 0.3 * u(rng), 3.0 * u(rng));
      const Vector<double, 4> qd(2 * u(rng), 2 * u(rng), 2 * u(rng), 2 * u(rng));
      const Vector<double, 4> qdd(5 * u(rng), 5 * u(rng), 5 * u(rng), 5 * u(rng));
      EXPECT_LT(rel(chain.inertia_matrix(q), scara.inertia_matrix(q)), 1e-12);
      EXPECT_LT(rel(chain.coriolis_matrix(q, qd), scara.coriolis_matrix(q, qd)), 1e-12);
      EXPECT_LT(rel(chain.gravity_torque(q), scara.gravity_torque(q)), 1e-12);
      EXPECT_LT(rel(chain.friction_matrix(), scara.friction_matrix()), 1e-12);
      EXPECT_LT(rel(chain.inverse_dynamics(q, qd, qdd), scara.inverse_dynamics(q, qd, qdd)), 1e-12);
      const auto pose = chain.tool_pose(q);
      EXPECT_LT((pose.position - scara.forward_kinematics(q).head<3>()).norm(), 1e-12);
    }
  }
}

// ---- robotune model --robot: the JSON against KDL ----

using testing_json::csv;
using testing_json::json_matrix;
using testing_json::json_vector;

TEST(CliModelRobot, JsonAgreesWithKdl) {
  for (const RobotCase& c : {RobotCase{"ur5", "ur5.urdf", "base_link", "tool0"},
                             RobotCase{"panda", "panda.urdf", "panda_link0", "panda_link8"},
                             RobotCase{"puma560", "puma560.urdf", "base_link", "tool0"}}) {
    const ChainDescription d = load_urdf(kRobots + c.file);
    test::KdlSolvers kdl(test::kdl_chain_from_urdf(kRobots + c.file, c.base, c.tip), d.gravity);
    std::mt19937 rng(7);
    for (int k = 0; k < 3; ++k) {
      const State s = random_state(d, rng);
      // --rigid-body: motors and friction out, the model KDL computes.
      const std::string args = " model --robot " + kRobots + c.file + " --q " + csv(s.q) + " --qd " + csv(s.qd) +
                               " --qdd " + csv(s.qdd);
      const auto r = testing::run_command(testing::cli() + args + " --rigid-body");
      ASSERT_EQ(r.status, 0) << r.err;
      const nlohmann::json j = nlohmann::json::parse(r.out);
      SCOPED_TRACE(c.name);
      for (const char* key : {"pose", "J", "Jdot_qd", "B", "C", "g", "F", "n", "tau"})
        EXPECT_TRUE(j.contains(key)) << key;
      EXPECT_LT(rel(json_matrix(j["pose"]), kdl.tool_pose(s.q)), kTol);
      EXPECT_LT(rel(json_matrix(j["J"]), kdl.jacobian(s.q)), kTol);
      EXPECT_LT(rel(json_matrix(j["B"]), kdl.inertia_matrix(s.q)), kTol);
      EXPECT_LT(rel(json_vector(j["g"]), kdl.gravity_torque(s.q)), kTol);
      EXPECT_LT(rel(json_matrix(j["C"]) * s.qd, kdl.coriolis_times_qd(s.q, s.qd)), kTol);
      EXPECT_LT(rel(json_vector(j["tau"]), kdl.inverse_dynamics(s.q, s.qd, s.qdd)), kTol);
      EXPECT_LT(rel(json_vector(j["n"]), kdl.coriolis_times_qd(s.q, s.qd) + kdl.gravity_torque(s.q)), kTol);
      EXPECT_EQ(json_matrix(j["F"]).cwiseAbs().maxCoeff(), 0.0);
      // J̇ q̇ against a central difference of KDL's Jacobian along q̇ (error O(h²) ≈ 1e-10).
      const double h = 1e-5;
      const Eigen::MatrixXd dJ = (kdl.jacobian(s.q + h * s.qd) - kdl.jacobian(s.q - h * s.qd)) / (2 * h);
      EXPECT_LT(rel(json_vector(j["Jdot_qd"]), dJ * s.qd), 1e-7);
      // Without --rigid-body the file's <dynamics damping friction> (the Puma's; none in the
      // UR5 and Panda files) add F_v q̇ + F_c tanh(q̇ / 1e-3), with the values read from the
      // URDF text here.
      const auto full = testing::run_command(testing::cli() + args);
      ASSERT_EQ(full.status, 0) << full.err;
      const nlohmann::json jf = nlohmann::json::parse(full.out);
      const std::string text = testing::read_text(kRobots + c.file);
      static const std::regex dyn(R"re(<dynamics\s+damping="([^"]+)"\s+friction="([^"]+)")re");
      Eigen::VectorXd friction = Eigen::VectorXd::Zero(s.q.size());
      int i = 0;
      for (auto it = std::sregex_iterator(text.begin(), text.end(), dyn); it != std::sregex_iterator(); ++it, ++i) {
        ASSERT_LT(i, friction.size());
        friction(i) = std::stod((*it)[1]) * s.qd(i) + std::stod((*it)[2]) * std::tanh(s.qd(i) / 1e-3);
      }
      EXPECT_EQ(i, c.name == "puma560" ? 6 : 0);
      EXPECT_LT(rel(json_vector(jf["tau"]), kdl.inverse_dynamics(s.q, s.qd, s.qdd) + friction), kTol);
    }
  }
}

TEST(CliModelRobot, PayloadIsAPointMassOnTheToolFrame) {
  // KDL reads the same UR5 with a 2 kg point mass given as tool0's <inertial>.
  std::string text = testing::read_text(kRobots + "ur5.urdf");
  text.replace(text.find("<link name=\"tool0\"/>"), 20,
               "<link name=\"tool0\"><inertial><mass value=\"2\"/>"
               "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>");
  test::KdlSolvers kdl(test::kdl_chain_from_urdf(text, "base_link", "tool0", true), Eigen::Vector3d(0, 0, -9.81));
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.3, -1.1, 0.8, -0.4, 1.3, 0.2).finished();
  const auto r = testing::run_command(testing::cli() + " model --robot " + kRobots + "ur5.urdf --payload 2 --q " + csv(q));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(rel(json_matrix(j["B"]), kdl.inertia_matrix(q)), kTol);
  EXPECT_LT(rel(json_vector(j["g"]), kdl.gravity_torque(q)), kTol);
  EXPECT_DOUBLE_EQ(j["payload"].get<double>(), 2.0);
}

TEST(CliModelRobot, UserUrdfWorksTheSameWay) {
  const std::string path = testing::write_temp("user_arm.urdf", test::user_arm_urdf());
  ChainDescription d = load_urdf(path);
  test::KdlSolvers kdl(test::kdl_chain_from_urdf(path, "world", "gripper"), d.gravity);
  const Eigen::VectorXd q = (Eigen::VectorXd(3) << 0.3, 0.1, -1.2).finished();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
  const auto r = testing::run_command(testing::cli() + " model --robot " + path + " --q " + csv(q));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(rel(json_matrix(j["B"]), kdl.inertia_matrix(q)), kTol);
  EXPECT_LT(rel(json_vector(j["tau"]), kdl.inverse_dynamics(q, zero, zero)), kTol);  // q̇ = 0: no friction
}

TEST(CliModelRobot, BadInputsExitTwoWithClearMessages) {
  const std::string ur5 = kRobots + "ur5.urdf";
  auto r = testing::run_command(testing::cli() + " model --robot " + ur5 + " --q 0,0,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--q 0,0,0,0,0: 5 values given, the robot has 6 joints"), std::string::npos) << r.err;
  r = testing::run_command(testing::cli() + " model --robot " + ur5 + " --q 0,0,0,0,0,0 --qdd 1,2,3,4,5,6,7");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--qdd 1,2,3,4,5,6,7: 7 values given, the robot has 6 joints"), std::string::npos) << r.err;
  r = testing::run_command(testing::cli() + " model --robot " + ur5 + " --tip nowhere --q 0,0,0,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no link named 'nowhere' (--tip)"), std::string::npos) << r.err;
  r = testing::run_command(testing::cli() + " model --robot /nonexistent.urdf --q 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent.urdf: cannot open"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  // Two leaves and no --tip: the message lists them.
  std::string two = test::user_arm_urdf();
  two.replace(two.find("</robot>"), 8,
              "<joint name=\"cam\" type=\"fixed\"><parent link=\"wrist\"/><child link=\"camera\"/></joint>"
              "<link name=\"camera\"/></robot>");
  const std::string path = testing::write_temp("two_leaves.urdf", two);
  r = testing::run_command(testing::cli() + " model --robot " + path + " --q 0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("camera, gripper"), std::string::npos) << r.err;
  r = testing::run_command(testing::cli() + " model --robot " + path + " --tip camera --q 0,0,0");
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(CliModelRobot, DhFileGivesTheSameKeys) {
  const auto r = testing::run_command(testing::cli() + " model --robot " + kRobots +
                                      "puma560.yaml --q 0.1,0.2,0.3,0.4,0.5,0.6 --qd 1,1,1,1,1,1");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"pose", "J", "Jdot_qd", "B", "C", "g", "F", "n", "tau"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["B"].size(), 6u);
  // --base/--tip select URDF links only.
  EXPECT_EQ(testing::run_command(testing::cli() + " model --robot " + kRobots + "puma560.yaml --tip link3 --q 0").status, 2);
}

TEST(CliModelRobot, PumaWarningsGoToStderr) {
  const auto r = testing::run_command(testing::cli() + " model --robot " + kRobots + "puma560.urdf --q 0,0,0,0,0,0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos);
  EXPECT_NE(r.err.find("link 'link3'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace robotune
