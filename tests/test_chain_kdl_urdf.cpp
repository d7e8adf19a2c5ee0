// The URDF loader on its own: its frames against Orocos KDL reading the same file through
// kdl_parser (tool pose at random states, from a product of the loaded joint transforms
// written here), the merging of fixed joints (mass and first moment against hand sums),
// and every bad-file case with a message that names file, line, element and fault.

#include <cmath>
#include <random>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/model/rigid_body_inertia.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "support/kdl_urdf.hpp"
#include "support/user_arm_urdf.hpp"

namespace robotune {
namespace {

const std::string kRobots = std::string(ROBOTUNE_SOURCE_DIR) + "/robots/";

//! Tool pose from the loaded description: Π (origin_i · motion_i(q_i)) · tool. Written
//! independently of SerialChain, to check the loader's frames alone.
Eigen::Matrix4d description_tool_pose(const ChainDescription& d, const Eigen::VectorXd& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    const JointDescription& j = d.joints[i];
    Eigen::Isometry3d o = Eigen::Isometry3d::Identity();
    o.linear() = j.origin_rotation.toRotationMatrix();
    o.translation() = j.origin_xyz;
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    if (j.type == JointType::kPrismatic) m.translation() = j.axis * q(static_cast<int>(i));
    else m.linear() = Eigen::AngleAxisd(q(static_cast<int>(i)), j.axis).toRotationMatrix();
    T = T * o * m;
  }
  return (T * d.tool).matrix();
}

Eigen::VectorXd random_q(const ChainDescription& d, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(static_cast<int>(d.joints.size()));
  for (int i = 0; i < q.size(); ++i) {
    const auto& j = d.joints[static_cast<std::size_t>(i)];
    const double lo = std::isfinite(j.lower) ? j.lower : -3.0, hi = std::isfinite(j.upper) ? j.upper : 3.0;
    q(i) = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
  }
  return q;
}

struct RobotCase {
  std::string file, base, tip;
  int dof;
};
void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.file; }

class UrdfFramesVsKdl : public ::testing::TestWithParam<RobotCase> {};

TEST_P(UrdfFramesVsKdl, ToolPoseAtRandomStates) {
  const RobotCase& c = GetParam();
  const ChainDescription d = load_urdf(kRobots + c.file, {c.base, c.tip});
  ASSERT_EQ(static_cast<int>(d.joints.size()), c.dof);
  test::KdlSolvers kdl(test::kdl_chain_from_urdf(kRobots + c.file, c.base, c.tip), d.gravity);
  ASSERT_EQ(kdl.dof(), c.dof);
  std::mt19937 rng(12);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = random_q(d, rng);
    // KDL and the product above compose the same transforms: agreement to rounding.
    EXPECT_LT((description_tool_pose(d, q) - kdl.tool_pose(q)).cwiseAbs().maxCoeff(), 1e-12)
        << c.file << " q = " << q.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, UrdfFramesVsKdl,
                         ::testing::Values(RobotCase{"ur5.urdf", "base_link", "tool0", 6},
                                           RobotCase{"panda.urdf", "panda_link0", "panda_link8", 7},
                                           RobotCase{"puma560.urdf", "base_link", "tool0", 6},
                                           RobotCase{"scara_seed.urdf", "base_link", "tool", 4}),
                         [](const ::testing::TestParamInfo<RobotCase>& i) {
                           return i.param.file.substr(0, i.param.file.find('.'));
                         });

TEST(UrdfLoader, DefaultChainIsRootToOnlyLeaf) {
  const ChainDescription d = load_urdf(kRobots + "panda.urdf");
  EXPECT_EQ(d.base_link, "panda_link0");
  EXPECT_EQ(d.tip_link, "panda_link8");
  ASSERT_EQ(d.joints.size(), 7u);
  // Limits from the file (Franka's published values).
  EXPECT_DOUBLE_EQ(d.joints[3].lower, -3.0718);
  EXPECT_DOUBLE_EQ(d.joints[3].upper, -0.0698);
  EXPECT_DOUBLE_EQ(d.joints[4].effort_limit, 12.0);
  EXPECT_DOUBLE_EQ(d.joints[0].velocity_limit, 2.175);
  // The flange is the tool frame: 0.107 m along the last z.
  EXPECT_LT((d.tool.translation() - Eigen::Vector3d(0, 0, 0.107)).norm(), 1e-15);
  EXPECT_TRUE(d.warnings.empty());
  // With a base and no tip: the only leaf below that base.
  EXPECT_EQ(load_urdf(kRobots + "panda.urdf", {"panda_link3", ""}).joints.size(), 4u);
}

TEST(UrdfLoader, UserArmAgainstKdlAndMergedMasses) {
  const std::string xml = test::user_arm_urdf();
  const ChainDescription d = parse_urdf(xml, "user_arm.urdf");
  EXPECT_EQ(d.base_link, "world");
  EXPECT_EQ(d.tip_link, "gripper");
  ASSERT_EQ(d.joints.size(), 3u);
  EXPECT_EQ(d.joints[1].type, JointType::kPrismatic);
  EXPECT_EQ(d.joints[2].type, JointType::kContinuous);
  EXPECT_FALSE(std::isfinite(d.joints[2].upper));
  EXPECT_DOUBLE_EQ(d.joints[0].friction.viscous, 0.3);  // <dynamics damping>
  EXPECT_DOUBLE_EQ(d.joints[0].friction.coulomb, 0.2);  // <dynamics friction>
  // Fixed children merged: arm + bracket, wrist + gripper (the pedestal is the base's).
  EXPECT_DOUBLE_EQ(d.joints[0].link.mass, 3.5 + 0.8);
  EXPECT_DOUBLE_EQ(d.joints[1].link.mass, 1.7);
  EXPECT_DOUBLE_EQ(d.joints[2].link.mass, 0.6 + 0.4);
  // First moment of wrist + gripper in the wrist frame: the gripper's com (0, 0, 0.03) in
  // its frame is (0, 0.12, 0) + Rx(π/2)(0, 0, 0.03) = (0, 0.09, 0) in the wrist frame.
  const Eigen::Vector3d h = 0.6 * Eigen::Vector3d(0, 0.05, 0.01) + 0.4 * Eigen::Vector3d(0, 0.09, 0);
  EXPECT_LT((d.joints[2].link.mass * d.joints[2].link.com - h).norm(), 1e-12);

  test::KdlSolvers kdl(test::kdl_chain_from_urdf(xml, "world", "gripper", true), d.gravity);
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = random_q(d, rng);
    EXPECT_LT((description_tool_pose(d, q) - kdl.tool_pose(q)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(UrdfLoader, FixedJointMergeIsTheParallelAxisTheorem) {
  // Two 1 kg point masses at ±0.5 m on x: m = 2, c = 0, I = diag(0, 0.5, 0.5).
  RigidBodyInertia a, b;
  a.mass = b.mass = 1.0;
  a.com = Eigen::Vector3d(-0.5, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.5, 0, 0);
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const RigidBodyInertia m = merge_inertia(a, b, T);
  EXPECT_DOUBLE_EQ(m.mass, 2.0);
  EXPECT_LT(m.com.norm(), 1e-15);
  EXPECT_LT((m.inertia - Eigen::Vector3d(0, 0.5, 0.5).asDiagonal().toDenseMatrix()).norm(), 1e-15);
}

TEST(UrdfLoader, PumaLoadsWithWarningsNamingItsImpossibleLinks) {
  const ChainDescription d = load_urdf(kRobots + "puma560.urdf");
  ASSERT_EQ(d.warnings.size(), 2u);
  EXPECT_NE(d.warnings[0].find("link 'link1'"), std::string::npos) << d.warnings[0];
  EXPECT_NE(d.warnings[0].find("not a physical body"), std::string::npos) << d.warnings[0];
  EXPECT_NE(d.warnings[1].find("link 'link3'"), std::string::npos) << d.warnings[1];
  EXPECT_NE(d.warnings[1].find("triangle inequality"), std::string::npos) << d.warnings[1];
  EXPECT_NE(d.warnings[1].find("puma560.urdf:"), std::string::npos) << d.warnings[1];
  // Link-side friction from <dynamics>: G² B and |G| (Tc+ − Tc−)/2 of joint 1.
  EXPECT_NEAR(d.joints[0].friction.viscous, 62.6111 * 62.6111 * 1.48e-3, 1e-8);
  EXPECT_NEAR(d.joints[0].friction.coulomb, 62.6111 * 0.415, 1e-6);
}

TEST(UrdfLoader, DriveOverridesReplaceUrdfDynamicsAndNameBadValues) {
  ChainDescription d = parse_urdf(test::user_arm_urdf(), "user_arm.urdf");
  JointDriveOverride o;
  o.joint = "swing";
  o.gear_ratio = 100.0;
  o.rotor_inertia = 1e-4;
  o.viscous = 0.05;
  apply_drive_overrides(d, {o}, "problem.yaml");
  EXPECT_DOUBLE_EQ(d.joints[0].motor.gear_ratio, 100.0);
  EXPECT_DOUBLE_EQ(d.joints[0].friction.viscous, 0.05);
  EXPECT_DOUBLE_EQ(d.joints[0].friction.coulomb, 0.2);  // kept from the URDF
  o.joint = "elbow";
  try {
    apply_drive_overrides(d, {o}, "problem.yaml");
    FAIL() << "unknown joint accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("problem.yaml: joint 'elbow'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("swing, slide, twist"), std::string::npos) << e.what();
  }
  o.joint = "slide";
  o.rotor_inertia = -1.0;
  EXPECT_THROW(apply_drive_overrides(d, {o}, "problem.yaml"), Error);
  strip_motors_and_friction(d);
  EXPECT_DOUBLE_EQ(d.joints[0].motor.gear_ratio, 1.0);
  EXPECT_DOUBLE_EQ(d.joints[0].friction.coulomb, 0.0);
}

// ---- bad files: each fails with file, line, element and what is wrong ----

//! The 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t p = text.find(needle);
  return p == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + p, '\n'));
}

//! The user arm with `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = test::user_arm_urdf();
  const std::size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

std::string load_error(const std::string& xml, const UrdfChainSelection& sel = {}) {
  try {
    parse_urdf(xml, "bad.urdf", sel);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

struct BadCase {
  const char* name;
  std::string xml;
  std::string element;   // expected "link 'x'" / "joint 'x'", empty for none
  std::string line_of;   // text whose line the message must give, empty for none
  std::string fault;     // expected words
  UrdfChainSelection sel;
};

TEST(UrdfLoaderErrors, NumbersInCommentsAreNotChecked) {
  std::string xml = test::user_arm_urdf();
  xml.insert(xml.find("<link name=\"carriage\">"), "<!-- <mass value=\"abc\"/> <axis xyz=\"1\"/> -->\n");
  EXPECT_NO_THROW(parse_urdf(xml, "commented.urdf"));
}

TEST(UrdfLoaderErrors, EachBadFileFailsClearly) {
  const std::vector<BadCase> cases = {
      {"negative mass", edited("<mass value=\"1.7\"/>", "<mass value=\"-1.7\"/>"),
       "link 'carriage'", "<link name=\"carriage\">", "negative mass -1.7", {}},
      {"inertia not PSD", edited("ixx=\"0.006\" ixy=\"-0.0005\"", "ixx=\"0.006\" ixy=\"-0.05\""),
       "link 'carriage'", "<link name=\"carriage\">", "not positive semi-definite", {}},
      {"zero axis", edited("<axis xyz=\"0.6 0 0.8\"/>", "<axis xyz=\"0 0 0\"/>"),
       "joint 'slide'", "<joint name=\"slide\"", "zero axis", {}},
      {"mimic", edited("<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 -1 0\"/><mimic joint=\"swing\"/>"),
       "joint 'twist'", "<joint name=\"twist\"", "mimic joint", {}},
      {"planar", edited("name=\"slide\" type=\"prismatic\"", "name=\"slide\" type=\"planar\""),
       "joint 'slide'", "<joint name=\"slide\"", "planar joint", {}},
      {"floating", edited("name=\"twist\" type=\"continuous\"", "name=\"twist\" type=\"floating\""),
       "joint 'twist'", "<joint name=\"twist\"", "floating joint", {}},
      {"limits reversed", edited("lower=\"-0.1\" upper=\"0.3\"", "lower=\"0.3\" upper=\"-0.1\""),
       "joint 'slide'", "<joint name=\"slide\"", "lower limit 0.3 is above the upper limit -0.1", {}},
      {"negative damping", edited("damping=\"0.3\"", "damping=\"-0.3\""),
       "joint 'swing'", "<joint name=\"swing\"", "dynamics damping -0.3", {}},
      {"no path", test::user_arm_urdf(), "", "", "no path from base link 'wrist' to tip link 'arm'",
       {"wrist", "arm"}},
      {"unknown tip", test::user_arm_urdf(), "", "", "no link named 'hand' (--tip)", {"", "hand"}},
      {"several leaves",
       edited("<link name=\"gripper\">", "<link name=\"gripper\"/><joint name=\"cam\" type=\"fixed\">"
              "<parent link=\"wrist\"/><child link=\"camera\"/></joint><link name=\"camera\">"),
       "", "", "below 'world' has 2 leaves, so the tip link must be given (--tip): camera, gripper", {}},
      {"no moving joint", test::user_arm_urdf(), "", "", "no moving joint between base link 'world'",
       {"world", "pedestal"}},
      // urdfdom reads these as zero without a word (found by a review): checked in the text.
      {"mass not a number", edited("<mass value=\"1.7\"/>", "<mass value=\"abc\"/>"), "",
       "<mass value=\"abc\"/>", "<mass value=\"abc\">: must be one finite number", {}},
      {"inertia NaN", edited("ixx=\"0.006\"", "ixx=\"nan\""), "", "ixx=\"nan\"",
       "<inertia ixx=\"nan\">: must be one finite number", {}},
      {"axis of two numbers", edited("<axis xyz=\"0.6 0 0.8\"/>", "<axis xyz=\"0.6 0\"/>"), "",
       "<axis xyz=\"0.6 0\"/>", "<axis xyz=\"0.6 0\">: must be 3 finite numbers", {}},
      {"limit beyond double", edited("lower=\"-0.1\"", "lower=\"-1e400\""), "", "lower=\"-1e400\"",
       "<limit lower=\"-1e400\">: must be one finite number", {}},
      {"broken XML", edited("</robot>", "</robo>"), "", "", "not a valid URDF", {}},
      {"missing child", edited("<child link=\"carriage\"/>", ""), "", "<joint name=\"slide\"",
       "not a valid URDF", {}},
  };
  for (const BadCase& c : cases) {
    const std::string msg = load_error(c.xml, c.sel);
    SCOPED_TRACE(c.name);
    EXPECT_EQ(msg.rfind("bad.urdf", 0), 0u) << msg;
    EXPECT_NE(msg.find(c.fault), std::string::npos) << msg;
    if (!c.element.empty()) EXPECT_NE(msg.find(c.element), std::string::npos) << msg;
    if (!c.line_of.empty()) {
      const std::string at = "bad.urdf:" + std::to_string(line_of(c.xml, c.line_of)) + ":";
      EXPECT_EQ(msg.rfind(at, 0), 0u) << msg << " (expected " << at << ")";
    }
  }
}

TEST(UrdfLoaderErrors, MissingFileIsNamed) {
  try {
    load_urdf("/nonexistent/arm.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.urdf: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace robotune
