// The base's pose and the gravity vector as problem settings (issue 13 item 12): a chain
// mounted at T = (R, t) is the same robot seen from another frame. Checked against the
// unmounted chain: FK_mounted(q) = T·FK(q), J_mounted = diag(R, R)·J, the same inertia
// matrix, and the gravity torque of the mounted chain under world gravity g equals the
// unmounted chain's under Rᵀg (a wall- or ceiling-mounted arm).

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/problem_error.hpp"
#include "robotune/trajectory/rotation.hpp"

namespace robotune {
namespace {

using Chain = SerialChain<double, Eigen::Dynamic>;
const std::string kRobotsDir = ROBOTUNE_SOURCE_DIR "/robots/";

std::string parse_error(const std::string& text) { return testing::problem_parse_error(text, "mount.yaml"); }

TEST(RobotMount, TheMountedChainIsTheSameRobotSeenFromTheWorld) {
  for (const std::string robot : {"ur5.yaml", "panda.yaml", "puma560.yaml", "scara_seed.urdf"}) {
    SCOPED_TRACE(robot);
    const std::string file = "robot:\n  file: " + kRobotsDir + robot + "\n";
    const Problem plain = parse_problem(file, "mount.yaml");
    // rpy (0.4, −1.1, 2.5): every axis turned; the base 1.5 m up and off the world origin.
    const Problem mounted = parse_problem(
        file + "  mount: {xyz: [0.3, -0.2, 1.5], rpy: [0.4, -1.1, 2.5]}\n  gravity: [0, 0, -9.81]\n", "mount.yaml");
    const Eigen::Matrix3d R = rotation_from_rpy(0.4, -1.1, 2.5);
    const Eigen::Vector3d t(0.3, -0.2, 1.5);
    EXPECT_LT((mounted.robot.file->mount.linear() - R).norm(), 1e-15);
    // The unmounted chain under the world's gravity expressed in the base frame.
    ChainDescription rotated_gravity = plain.robot.file->chain;
    rotated_gravity.gravity = R.transpose() * Eigen::Vector3d(0, 0, -9.81);
    const Chain a(plain.robot.file->chain), b(mounted.robot.file->chain), c(rotated_gravity);
    ASSERT_EQ(a.dof(), b.dof());
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(a.dof()), qd(a.dof()), qdd(a.dof());
      for (int i = 0; i < a.dof(); ++i) q(i) = u(rng), qd(i) = u(rng), qdd(i) = u(rng);
      const FramePose<double> pa = a.tool_pose(q), pb = b.tool_pose(q);
      EXPECT_LT((pb.position - (R * pa.position + t)).norm(), 1e-12);
      EXPECT_LT((pb.rotation - R * pa.rotation).norm(), 1e-12);
      Eigen::Matrix<double, 6, 6> RR = Eigen::Matrix<double, 6, 6>::Zero();
      RR.topLeftCorner<3, 3>() = R;
      RR.bottomRightCorner<3, 3>() = R;
      EXPECT_LT((b.geometric_jacobian(q) - RR * a.geometric_jacobian(q)).norm(), 1e-12);
      EXPECT_LT((b.inertia_matrix(q) - a.inertia_matrix(q)).norm(), 1e-10 * a.inertia_matrix(q).norm());
      const Eigen::VectorXd ga = c.gravity_torque(q), gb = b.gravity_torque(q);
      EXPECT_LT((gb - ga).norm(), 1e-10 * std::max(1.0, ga.norm()));
      EXPECT_LT((b.inverse_dynamics(q, qd, qdd) - c.inverse_dynamics(q, qd, qdd)).norm(),
                1e-10 * std::max(1.0, c.inverse_dynamics(q, qd, qdd).norm()));
    }
    // The turned mount changes the gravity torque: the identity above is not met by accident.
    Eigen::VectorXd q = Eigen::VectorXd::Constant(a.dof(), 0.3);
    EXPECT_GT((b.gravity_torque(q) - a.gravity_torque(q)).norm(), 1e-3 * a.gravity_torque(q).norm());
  }
}

TEST(RobotMount, QuaternionAndRpyGiveTheSameMount) {
  const std::string file = "robot:\n  file: " + kRobotsDir + "ur5.yaml\n";
  // A ceiling mount: half a turn about x, written both ways.
  const Problem a = parse_problem(file + "  mount: {xyz: [0, 0, 2], rpy: [pi, 0, 0]}\n", "mount.yaml");
  const Problem b = parse_problem(file + "  mount: {xyz: [0, 0, 2], quaternion: [0, 1, 0, 0]}\n", "mount.yaml");
  const Chain ca(a.robot.file->chain), cb(b.robot.file->chain);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.4);
  EXPECT_LT((ca.tool_pose(q).position - cb.tool_pose(q).position).norm(), 1e-12);
  EXPECT_LT((ca.tool_pose(q).rotation - cb.tool_pose(q).rotation).norm(), 1e-12);
  // Hanging from the ceiling the shoulder's gravity torque changes sign.
  const Problem up = parse_problem(file, "mount.yaml");
  const Eigen::VectorXd g_up = Chain(up.robot.file->chain).gravity_torque(q), g_down = ca.gravity_torque(q);
  EXPECT_LT((g_down + g_up).norm(), 1e-10 * g_up.norm());
}

// robot.gravity on its own replaces the file's vector: gravity torque is linear in g, so
// g = +9.81 along z gives the negated torque of the file's −9.81 along z, and a sideways g
// another torque (a problem writing the file's own value could not tell the key is read).
TEST(RobotMount, GravityReplacesTheRobotFilesVector) {
  const std::string file = "robot:\n  file: " + kRobotsDir + "ur5.yaml\n";
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.4);
  const Eigen::VectorXd down = Chain(parse_problem(file, "mount.yaml").robot.file->chain).gravity_torque(q);
  const Eigen::VectorXd up =
      Chain(parse_problem(file + "  gravity: [0, 0, 9.81]\n", "mount.yaml").robot.file->chain).gravity_torque(q);
  const Eigen::VectorXd side =
      Chain(parse_problem(file + "  gravity: [9.81, 0, 0]\n", "mount.yaml").robot.file->chain).gravity_torque(q);
  ASSERT_GT(down.norm(), 1.0);
  EXPECT_LT((up + down).norm(), 1e-10 * down.norm());
  EXPECT_GT((side - down).norm(), 1e-3 * down.norm());
}

TEST(RobotMount, BadMountsAndGravityNameTheKey) {
  const std::string file = "robot:\n  file: " + kRobotsDir + "ur5.yaml\n";
  struct Case {
    std::string what, text, expect[2];
  };
  const std::vector<Case> cases{
      {"both orientations", file + "  mount: {rpy: [0, 0, 0], quaternion: [1, 0, 0, 0]}\n",
       {"robot.mount.rpy", "not several"}},
      {"short position", file + "  mount: {xyz: [0, 0]}\n", {"robot.mount.xyz", "expected 3 numbers"}},
      {"misspelt key", file + "  mount: {xzy: [0, 0, 1]}\n", {"unknown key 'robot.mount.xzy'", "did you mean 'xyz'"}},
      {"not a unit quaternion", file + "  mount: {quaternion: [1, 1, 0, 0]}\n", {"robot.mount.quaternion", "unit"}},
      {"gravity of two entries", file + "  gravity: [0, -9.81]\n", {"robot.gravity", "expected 3 numbers"}},
      {"absurd gravity", file + "  gravity: [0, 0, -1e5]\n", {"robot.gravity", "above the limit of 1000"}},
      {"mount on the SCARA's parameters", "extends: <seed>\nrobot:\n  mount: {xyz: [0, 0, 1]}\n",
       {"robot.mount", "with robot.file only"}},
      {"gravity on the SCARA's parameters", "extends: <seed>\nrobot:\n  gravity: [0, 0, -9.81]\n",
       {"robot.gravity", "g0"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string e = parse_error(c.text);
    for (const std::string& part : c.expect) EXPECT_NE(e.find(part), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace robotune
