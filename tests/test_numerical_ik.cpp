// Numerical inverse kinematics for any Model: poses reached from the chain's own forward
// kinematics at random configurations (UR5, Panda), one branch kept along a joint path, the
// SCARA's closed form (spec §3) reproduced, and unreachable targets reported, not thrown.

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "robotune/clik/numerical_ik.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/problem/problem.hpp"
#include "robotune/robot/urdf_loader.hpp"

namespace robotune {
namespace {

const std::string kRobots = ROBOTUNE_SOURCE_DIR "/robots/";

template <int N>
Vector<double, N> random_inside(const JointLimits<N>& l, std::mt19937& rng, double shrink) {
  Vector<double, N> q;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < l.size(); ++i) {
    const double lo = std::isfinite(l.lower[i]) ? l.lower[i] : -kPi, hi = std::isfinite(l.upper[i]) ? l.upper[i] : kPi;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * shrink;
    q(i) = mid - half + 2 * half * u(rng);
  }
  return q;
}

template <int N>
IkTarget target_of(const SerialChain<double, N>& chain, const Vector<double, N>& q) {
  const FramePose<double> pose = chain.tool_pose(q);
  IkTarget t;
  t.position = pose.position;
  t.rotation = pose.rotation;
  return t;
}

// The reached pose, checked on the model's own FK (not on the solver's reported errors).
template <int N>
void expect_reaches(const SerialChain<double, N>& chain, const IkSolution<N>& s, const IkTarget& t,
                    const std::string& what) {
  ASSERT_TRUE(s.converged) << what << ": " << s.message;
  const FramePose<double> pose = chain.tool_pose(s.q);
  EXPECT_LT((pose.position - t.position).norm(), 1e-9) << what;
  EXPECT_LT(rotation_log(Eigen::Matrix3d(t.rotation.transpose() * pose.rotation)).norm(), 1e-9) << what;
  for (int i = 0; i < chain.dof(); ++i) {
    EXPECT_GE(s.q(i), chain.joint_limits().lower[i]) << what << " joint " << i + 1;
    EXPECT_LE(s.q(i), chain.joint_limits().upper[i]) << what << " joint " << i + 1;
  }
}

template <int N>
void random_poses(const std::string& file) {
  const SerialChain<double, N> chain(load_urdf(kRobots + file));
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.25);
  int solved = 0;
  for (int k = 0; k < 30; ++k) {
    const Vector<double, N> q = random_inside(chain.joint_limits(), rng, 0.8);
    Vector<double, N> start = q;
    for (int i = 0; i < N; ++i) start(i) += n(rng);  // 0.25 rad per joint away
    const IkTarget t = target_of(chain, q);
    const IkSolution<N> s = solve_inverse_kinematics(chain, t, start);
    expect_reaches(chain, s, t, file + " case " + std::to_string(k));
    solved += s.converged;
  }
  EXPECT_EQ(solved, 30);
}

TEST(NumericalIk, Ur5ReachesPosesOfRandomConfigurations) { random_poses<6>("ur5.urdf"); }
TEST(NumericalIk, PandaReachesPosesOfRandomConfigurations) { random_poses<7>("panda.urdf"); }

TEST(NumericalIk, ContinuationKeepsTheBranchOfAJointPath) {
  // A smooth joint path of the UR5 away from singularities: solving each sample's pose from
  // the previous solution must give back the path itself (the 6-joint arm has isolated
  // solutions, and the next sample's is the one nearest), to 1e-8 rad.
  const SerialChain<double, 6> chain(load_urdf(kRobots + "ur5.urdf"));
  const Vector<double, 6> q0(0.3, -1.2, 1.4, -1.0, 1.2, 0.4), amp(0.6, 0.4, 0.5, 0.7, 0.5, 0.9);
  Vector<double, 6> q = q0;
  double worst = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.01 * k;
    const Vector<double, 6> truth = q0 + amp * std::sin(1.3 * t);
    const IkSolution<6> s = solve_inverse_kinematics(chain, target_of(chain, truth), q);
    ASSERT_TRUE(s.converged) << "sample " << k << ": " << s.message;
    worst = std::max(worst, (s.q - truth).cwiseAbs().maxCoeff());
    q = s.q;
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(NumericalIk, RedundantArmStaysNearItsReferenceAlongAPath) {
  // The Panda has one redundant joint: with the null-space pull towards the previous
  // solution, consecutive solutions differ by a small joint step (no jump to another
  // self-motion configuration). The path's own joint step is ≤ 0.6 · 0.02 = 0.012 rad per
  // sample; allow 0.05.
  const SerialChain<double, 7> chain(load_urdf(kRobots + "panda.urdf"));
  const Vector<double, 7> q0(0.1, -0.4, 0.2, -2.0, 0.1, 1.7, 0.5), amp(0.5, 0.3, 0.4, 0.3, 0.5, 0.3, 0.6);
  Vector<double, 7> q = q0;
  double worst_step = 0.0;
  for (int k = 1; k <= 150; ++k) {
    const Vector<double, 7> truth = q0 + amp * std::sin(0.02 * k);
    const IkTarget t = target_of(chain, truth);
    const IkSolution<7> s = solve_inverse_kinematics(chain, t, q, IkSettings{}, &q);
    expect_reaches(chain, s, t, "sample " + std::to_string(k));
    worst_step = std::max(worst_step, (s.q - q).cwiseAbs().maxCoeff());
    q = s.q;
  }
  EXPECT_LT(worst_step, 0.05);
}

TEST(NumericalIk, ScaraPositionAndYawTaskGivesTheClosedFormSolution) {
  // The SCARA's task x = [p; φ]: started near one elbow branch, the numerical solution is
  // the closed form's (spec §3) on that branch, to 1e-9.
  const Problem problem = seed_problem();
  const ScaraModel<double> model = nominal_model(problem);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  IkSettings settings;
  settings.task = TaskKind::kPositionYaw;
  for (int k = 0; k < 40; ++k) {
    // θ2 ∈ [−1.4, −0.3]: one elbow branch, inside the seed limits [−π/2, π/4].
    const Vector<double, 4> q(1.2 * u(rng), -0.3 - 1.1 * std::abs(u(rng)), 0.5 + 0.2 * u(rng), 2.0 * u(rng));
    const Vector<double, 4> x = model.forward_kinematics(q);
    IkTarget t;
    t.position = x.head<3>();
    t.yaw = x(3);
    Vector<double, 4> start = q;
    start += Vector<double, 4>(0.1 * u(rng), 0.1 * u(rng), 0.02 * u(rng), 0.1 * u(rng));
    const IkSolution<4> s = solve_inverse_kinematics(model, t, start, settings);
    ASSERT_TRUE(s.converged) << s.message;
    const Vector<double, 4> closed = inverse_kinematics_near(model, x, q);
    EXPECT_LT((s.q - closed).cwiseAbs().maxCoeff(), 1e-9) << "case " << k;
  }
}

TEST(NumericalIk, UnreachableTargetIsReportedWithTheErrorLeft) {
  const SerialChain<double, 6> chain(load_urdf(kRobots + "ur5.urdf"));
  IkTarget t;
  t.position = Eigen::Vector3d(2.5, 0.0, 0.3);  // the UR5 reaches about 0.95 m
  const IkSolution<6> s = solve_inverse_kinematics(chain, t, Vector<double, 6>(0.0, -1.0, 1.0, 0.0, 1.0, 0.0));
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(s.q.allFinite());
  EXPECT_GT(s.position_error, 1.0);  // at least 2.5 − 0.95 − margin
  EXPECT_NE(s.message.find("no solution found: position error"), std::string::npos) << s.message;
}

}  // namespace
}  // namespace robotune
