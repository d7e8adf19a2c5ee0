// SerialChain against ScaraModel (the closed forms of spec §4, themselves tested against
// the Lagrangian in test_scara_model.cpp): the seed SCARA built as a chain must give the
// same B, C, g, F, n and τ to 1e-12 relative at random states.

#include <random>

#include <gtest/gtest.h>

#include "robotune/model/scara.hpp"
#include "robotune/model/serial_chain.hpp"
#include "support/scara_chain.hpp"

namespace robotune {
namespace {

using Vec4d = Vector<double, 4>;

// Relative difference ‖a − b‖∞ / max(1, ‖b‖∞).
template <class A, class B>
double rel(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

class ScaraAsChainTest : public ::testing::Test {
 protected:
  ScaraParameters p;
  std::mt19937 rng{20261215};
  Vec4d random_vec(double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return Vec4d(u(rng), u(rng), u(rng), u(rng));
  }
};

TEST_F(ScaraAsChainTest, EqualsScaraModelAtRandomStates) {
  for (double payload : {0.0, 5.0}) {
    const ScaraModel<double> scara = ScaraModel<double>::from_physical(p, payload, JointLimits<4>());
    const SerialChain<double, 4> chain(testing_support::scara_chain_description(p, payload));
    for (int k = 0; k < 100; ++k) {
      const Vec4d q = random_vec(3.0), qd = random_vec(2.0), qdd = random_vec(5.0);
      EXPECT_LT(rel(chain.inertia_matrix(q), scara.inertia_matrix(q)), 1e-12);
      EXPECT_LT(rel(chain.coriolis_matrix(q, qd), scara.coriolis_matrix(q, qd)), 1e-12);
      EXPECT_LT(rel(chain.gravity_torque(q), scara.gravity_torque(q)), 1e-12);
      EXPECT_LT(rel(chain.friction_matrix(), scara.friction_matrix()), 1e-12);
      EXPECT_LT(rel(chain.nonlinear_terms(q, qd), scara.nonlinear_terms(q, qd)), 1e-12);
      EXPECT_LT(rel(chain.inverse_dynamics(q, qd, qdd), scara.inverse_dynamics(q, qd, qdd)), 1e-12);
      EXPECT_LT(rel(chain.forward_dynamics(q, qd, qdd), scara.forward_dynamics(q, qd, qdd)), 1e-12);
      // Both methods; the ABA with the full rotors' coupling terms (spec §4).
      EXPECT_LT(rel(chain.forward_dynamics_aba(q, qd, qdd), scara.forward_dynamics(q, qd, qdd)), 1e-12);
      EXPECT_LT(rel(chain.forward_dynamics_cholesky(q, qd, qdd), scara.forward_dynamics(q, qd, qdd)), 1e-12);
      // Potential energies differ by a constant (ScaraModel's zero is the base, links 1
      // and 2 at height d0 contribute (ml1 + ml2) g0 d0 in the chain).
      const double dU = chain.potential_energy(q) - scara.potential_energy(q);
      EXPECT_NEAR(dU, (p.ml1 + p.ml2) * p.g0 * p.d0, 1e-9);
      EXPECT_NEAR(chain.kinetic_energy(q, qd), scara.kinetic_energy(q, qd), 1e-12 * std::max(1.0, scara.kinetic_energy(q, qd)));
      // Tool position and yaw (spec §3): x = k(q), yaw from the rotation.
      const auto pose = chain.tool_pose(q);
      const Vector<double, 4> x = scara.forward_kinematics(q);
      EXPECT_LT((pose.position - x.head<3>()).norm(), 1e-12);
      EXPECT_NEAR(std::remainder(std::atan2(pose.rotation(1, 0), pose.rotation(0, 0)) - x(3), 2 * kPi), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace robotune
