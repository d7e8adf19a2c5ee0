// The DH loader against Orocos KDL built from the DH table itself (issue 12, item 7): for
// every robots/*.yaml, a KDL chain of KDL::Frame::DH (standard) or KDL::Frame::DH_Craig1989
// (modified) segments with the table's inertials (support/kdl_dh.hpp reads the YAML with
// yaml-cpp, not through the loader), compared with SerialChain at random states (FK, J, B,
// g, C q̇, τ, forward dynamics) to 1e-9 relative to max(1, ‖·‖∞), motors and friction off.
// Tables written here exercise what the shipped files leave at zero (θ and d offsets, a
// prismatic joint with a θ offset, base and tool transforms, a tilted gravity). Then each
// robot shipped both as a DH table and as a URDF is checked to be one robot (issue 12,
// item 5): the two loaders give the same frames and dynamics.

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "support/kdl_compare.hpp"
#include "support/kdl_dh.hpp"
#include "support/json_eigen.hpp"
#include "support/run_command.hpp"

namespace robotune {
namespace {

using Chain = SerialChain<double, Eigen::Dynamic>;
const std::string kRobots = std::string(ROBOTUNE_SOURCE_DIR) + "/robots/";

std::vector<std::string> dh_files() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(kRobots))
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class DhTableVsKdl : public ::testing::TestWithParam<std::string> {};

TEST_P(DhTableVsKdl, EveryAlgorithmAtRandomStates) {
  ChainDescription d = load_dh_file(kRobots + GetParam());
  strip_motors_and_friction(d);
  const test::KdlDhChain k = test::kdl_chain_from_dh_file(kRobots + GetParam());
  // Gravity: the oracle's own reading of the table, not the loader's.
  test::compare_with_kdl(d, k.chain, k.gravity, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Robots, DhTableVsKdl, ::testing::ValuesIn(dh_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param.substr(0, info.param.size() - 5);
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

TEST(DhTableVsKdl, EveryShippedRobotHasATable) {
  const auto files = dh_files();
  for (const char* f : {"puma560.yaml", "scara_seed_dh.yaml", "ur5.yaml", "panda.yaml"})
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
}

// A table with every offset the format has, in both conventions: θ offsets on revolute
// joints, a d offset and a θ offset on a prismatic joint, a base and a tool with all six
// pose numbers, a gravity that is not along −z, full inertia tensors with products.
std::string offset_table(const std::string& convention) {
  return "convention: " + convention + R"(
gravity: [0.5, -1.2, -9.6]
base: {xyz: [0.1, -0.2, 0.3], rpy: [0.2, -0.3, 0.4]}
tool: {xyz: [0.02, 0.03, 0.15], rpy: [-0.5, 0.25, 1.0]}
links:
  - {a: 0.1, alpha: pi/2, d: 0.35, theta: 0.3, mass: 4.0, com: [0.01, -0.05, 0.02],
     inertia: [0.06, 0.05, 0.04, 0.002, -0.003, 0.001], limits: {lower: -2.5, upper: 2.5}}
  - {a: 0.4, alpha: -pi/6, d: -0.05, theta: -pi/2, mass: 3.0, com: [-0.2, 0.01, 0.03],
     inertia: [0.02, 0.09, 0.08, -0.001, 0.004, 0.002]}
  - {joint: prismatic, a: 0.05, alpha: pi/2, d: 0.2, theta: 0.7, mass: 2.0, com: [0, 0.02, -0.1],
     inertia: [0.03, 0.03, 0.01, 0, 0.001, 0], limits: {lower: -0.3, upper: 0.3}}
  - {a: 0, alpha: -pi/2, d: 0.25, theta: pi/3, mass: 1.0, com: [0.0, 0.01, 0.05],
     inertia: [0.004, 0.005, 0.003, 0.0002, 0.0001, -0.0003]}
  - {joint: continuous, a: 0.08, alpha: 0.4, d: 0.1, theta: -0.2, mass: 0.5, com: [0.01, 0.0, 0.02],
     inertia: [0.001, 0.0012, 0.0008, 0, 0, 0.0001]}
)";
}

TEST(DhTableVsKdl, OffsetsBaseToolAndGravityInBothConventions) {
  for (const std::string convention : {"standard", "modified"}) {
    const std::string text = offset_table(convention);
    ChainDescription d = parse_dh(text, convention + ".yaml");
    ASSERT_EQ(d.joints.size(), 5u);
    const test::KdlDhChain k = test::kdl_chain_from_dh_text(text);
    test::compare_with_kdl(d, k.chain, k.gravity, convention + " offsets");
  }
}

// ---- one robot, two files: the DH table and the URDF of UR5, Panda and Puma 560 ----

struct Pair {
  std::string name, dh, urdf, base, tip;
  bool strip;  //!< the DH file has motors and friction that the URDF does not hold
};
void PrintTo(const Pair& p, std::ostream* os) { *os << p.dh; }

class DhTableIsTheUrdfRobot : public ::testing::TestWithParam<Pair> {};

// Frames: each pair is written with the DH file's base frame = the URDF's base link and the
// DH file's last frame (with its tool) = the URDF's tip link (UR5: tool0 = DH frame 6;
// Panda: panda_link8 = MDH frame 7 then 0.107 m along z; Puma: tool0 = DH frame 6), so FK
// is compared with no frame change.
TEST_P(DhTableIsTheUrdfRobot, SameFramesLimitsAndDynamics) {
  const Pair& p = GetParam();
  ChainDescription dh = load_dh_file(kRobots + p.dh);
  ChainDescription urdf = load_urdf(kRobots + p.urdf, {p.base, p.tip});
  if (p.strip) {
    strip_motors_and_friction(dh);
    strip_motors_and_friction(urdf);
  }
  ASSERT_EQ(dh.joints.size(), urdf.joints.size());
  EXPECT_LT(test::rel_error(dh.gravity, urdf.gravity), 1e-15);
  for (std::size_t i = 0; i < dh.joints.size(); ++i) {
    SCOPED_TRACE(p.name + " joint " + std::to_string(i + 1));
    const auto &a = dh.joints[i], &b = urdf.joints[i];
    // Limits: the same numbers, written as pi expressions in the DH file and as decimals
    // in the URDF (15 significant digits in ur5.urdf, 9 decimals of a radian in
    // puma560.urdf: 5e-10 rad); both infinite where a file gives none.
    for (auto [x, y] : {std::pair{a.lower, b.lower}, {a.upper, b.upper}, {a.effort_limit, b.effort_limit},
                        {a.velocity_limit, b.velocity_limit}}) {
      if (std::isinf(x) || std::isinf(y)) EXPECT_EQ(x, y);
      else EXPECT_NEAR(x, y, 1e-9);
    }
    EXPECT_NEAR(a.link.mass, b.link.mass, 1e-15);
  }
  const Chain cd(dh), cu(urdf);
  EXPECT_LT(test::rel_error(cd.friction_matrix(), cu.friction_matrix()), 1e-15);
  std::mt19937 rng(12);
  for (int k = 0; k < 40; ++k) {
    const test::RandomState s = test::random_state(dh, rng);
    SCOPED_TRACE(p.name + " state " + std::to_string(k));
    // 1e-9 (issue 12): both are exact recursions on data that agree to the ~1e-15 of the
    // URDF's 15-digit decimals of π/2 in its rpy attributes.
    EXPECT_LT(test::rel_error(test::pose_matrix(cd, s.q), test::pose_matrix(cu, s.q)), 1e-9);
    EXPECT_LT(test::rel_error(cd.geometric_jacobian(s.q), cu.geometric_jacobian(s.q)), 1e-9);
    EXPECT_LT(test::rel_error(cd.inertia_matrix(s.q), cu.inertia_matrix(s.q)), 1e-9);
    EXPECT_LT(test::rel_error(cd.gravity_torque(s.q), cu.gravity_torque(s.q)), 1e-9);
    EXPECT_LT(test::rel_error(cd.inverse_dynamics(s.q, s.qd, s.qdd), cu.inverse_dynamics(s.q, s.qd, s.qdd)), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Robots, DhTableIsTheUrdfRobot,
    ::testing::Values(Pair{"ur5", "ur5.yaml", "ur5.urdf", "base_link", "tool0", false},
                      Pair{"panda", "panda.yaml", "panda.urdf", "panda_link0", "panda_link8", false},
                      Pair{"puma560", "puma560.yaml", "puma560.urdf", "base_link", "tool0", true}),
    [](const ::testing::TestParamInfo<Pair>& i) { return i.param.name; });

// ---- robotune model --robot FILE.yaml against KDL built from the table ----

using testing_json::csv;
using testing_json::json_matrix;
using testing_json::json_vector;

TEST(CliModelDhRobot, JsonAgreesWithKdlBuiltFromTheTable) {
  // The UR5 and Panda tables have no motors or friction, so the whole JSON is KDL's.
  for (const char* file : {"ur5.yaml", "panda.yaml"}) {
    SCOPED_TRACE(file);
    const ChainDescription d = load_dh_file(kRobots + file);
    const test::KdlDhChain k = test::kdl_chain_from_dh_file(kRobots + file);
    test::KdlSolvers kdl(k.chain, k.gravity);
    std::mt19937 rng(5);
    const test::RandomState s = test::random_state(d, rng);
    const auto r = testing::run_command(testing::cli() + " model --robot " + kRobots + file + " --q " + csv(s.q) +
                                        " --qd " + csv(s.qd) + " --qdd " + csv(s.qdd));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_LT(test::rel_error(json_matrix(j["pose"]), kdl.tool_pose(s.q)), test::kKdlTol);
    EXPECT_LT(test::rel_error(json_matrix(j["J"]), kdl.jacobian(s.q)), test::kKdlTol);
    EXPECT_LT(test::rel_error(json_matrix(j["B"]), kdl.inertia_matrix(s.q)), test::kKdlTol);
    EXPECT_LT(test::rel_error(json_vector(j["g"]), kdl.gravity_torque(s.q)), test::kKdlTol);
    EXPECT_LT(test::rel_error(json_vector(j["tau"]), kdl.inverse_dynamics(s.q, s.qd, s.qdd)), test::kKdlTol);
  }
}

}  // namespace
}  // namespace robotune
