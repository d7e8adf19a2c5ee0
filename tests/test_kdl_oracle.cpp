// The SCARA model against Orocos KDL on the same chain (rotor inertias and friction set to
// zero, which KDL does not model): kinematics, Jacobian, B, C q̇ and g.

#include <random>

#include <gtest/gtest.h>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "robotune/types.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/kdl_scara.hpp"

namespace robotune {
namespace {

class KdlOracleTest : public ::testing::TestWithParam<double> {};

TEST_P(KdlOracleTest, KinematicsAndDynamicsAgree) {
  const double payload = GetParam();
  const Problem problem = seed_problem();
  const ScaraParameters p = testing::without_rotors(problem.robot.scara);
  const ScaraModel<double> model =
      ScaraModel<double>::from_physical(p, payload, problem.robot.limits);
  const KDL::Chain chain = testing::make_kdl_scara(p, payload);
  ASSERT_EQ(chain.getNrOfJoints(), 4u);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -p.g0));

  std::mt19937 rng(2024);
  const auto& lim = problem.robot.limits;
  for (int trial = 0; trial < 100; ++trial) {
    Vec4 q, qd;
    KDL::JntArray kq(4), kqd(4);
    for (int i = 0; i < 4; ++i) {
      q(i) = std::uniform_real_distribution<double>(lim.lower[i], lim.upper[i])(rng);
      qd(i) = std::uniform_real_distribution<double>(-2, 2)(rng);
      kq(i) = q(i);
      kqd(i) = qd(i);
    }
    // KDL solvers return an error code, ≥ 0 on success. FK and J_A are products of O(1)
    // factors on both sides: round-off ~1e-16 (observed max 8.9e-16 for all of them), so
    // 1e-12 is pure round-off margin.
    KDL::Frame frame;
    ASSERT_GE(fk.JntToCart(kq, frame), 0);
    const Vec4 x = model.forward_kinematics(q);
    double roll, pitch, yaw;
    frame.M.GetRPY(roll, pitch, yaw);
    EXPECT_NEAR(frame.p.x(), x(0), 1e-12);
    EXPECT_NEAR(frame.p.y(), x(1), 1e-12);
    EXPECT_NEAR(frame.p.z(), x(2), 1e-12);
    EXPECT_NEAR(std::remainder(yaw - x(3), 2 * kPi), 0.0, 1e-12);

    KDL::Jacobian J(4);
    ASSERT_GE(jac.JntToJac(kq, J), 0);
    const Matrix<double, 4> JA = model.analytic_jacobian(q);
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(J(0, j), JA(0, j), 1e-12);  // vx
      EXPECT_NEAR(J(1, j), JA(1, j), 1e-12);  // vy
      EXPECT_NEAR(J(2, j), JA(2, j), 1e-12);  // vz
      EXPECT_NEAR(J(5, j), JA(3, j), 1e-12);  // ωz
    }

    KDL::JntSpaceInertiaMatrix M(4);
    KDL::JntArray cor(4), grav(4);
    ASSERT_GE(dyn.JntToMass(kq, M), 0);
    ASSERT_GE(dyn.JntToCoriolis(kq, kqd, cor), 0);
    ASSERT_GE(dyn.JntToGravity(kq, grav), 0);
    const Matrix<double, 4> B = model.inertia_matrix(q);
    const Vec4 Cqd = model.coriolis_matrix(q, qd) * qd;
    const Vec4 g = model.gravity_torque(q);
    // KDL's recursive Newton–Euler against the closed forms: round-off only, observed max
    // 2.1e-14 absolute (≤ 2.2e-15 of 1 + |value|). Tightened from 1e-9 to 1e-12 relative,
    // which still leaves a factor 450.
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j)
        EXPECT_NEAR(M(i, j), B(i, j), 1e-12 * (1 + std::abs(B(i, j))));
      EXPECT_NEAR(cor(i), Cqd(i), 1e-12 * (1 + std::abs(Cqd(i))));
      EXPECT_NEAR(grav(i), g(i), 1e-12 * (1 + std::abs(g(i))));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Payloads, KdlOracleTest, ::testing::Values(0.0, 5.0));

}  // namespace
}  // namespace robotune
