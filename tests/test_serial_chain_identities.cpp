// SerialChain identities on random chains (any axes, prismatic joints, full rotors and
// armature, friction) with N fixed and Dynamic: B symmetric positive definite, Ḃ − 2C
// skew (Ḃ by central differences), C q̇ = n − g − F q̇, forward ∘ inverse dynamics = id,
// the power balance d(T + U)/dt = q̇ᵀ (τ − τ_friction), energy conservation of an
// unforced frictionless motion (RK4), the geometric Jacobian and J̇ q̇ against finite
// differences of the tool pose, Jet derivatives against finite differences.

#include <random>

#include <Eigen/Eigenvalues>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "robotune/model/serial_chain.hpp"
#include "support/random_chain.hpp"

namespace robotune {
namespace {

constexpr int kN = 6;
using Chain = SerialChain<double, kN>;
using V = Vector<double, kN>;
using M = Matrix<double, kN, kN>;

class RandomChainTest : public ::testing::Test {
 protected:
  std::mt19937 rng{4242};
  V random_vec(double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    V v;
    for (int i = 0; i < kN; ++i) v(i) = u(rng);
    return v;
  }
  Chain chain(bool coulomb = false) { return Chain(testing_support::random_chain_description(kN, rng, coulomb)); }
};

TEST_F(RandomChainTest, InertiaMatrixSymmetricPositiveDefinite) {
  for (int c = 0; c < 5; ++c) {
    const Chain ch = chain();
    for (int k = 0; k < 20; ++k) {
      const M B = ch.inertia_matrix(random_vec(3.0));
      EXPECT_LT((B - B.transpose()).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<M>(B).eigenvalues().minCoeff(), 0.0);
    }
  }
}

TEST_F(RandomChainTest, BdotMinusTwoCSkewAndCqdMatchesRnea) {
  // Central differences: truncation O(h²) ≈ 1e-10, rounding ≈ 1e-16/h ≈ 1e-10 (relative).
  const double h = 1e-6;
  for (int c = 0; c < 5; ++c) {
    const Chain ch = chain();
    for (int k = 0; k < 10; ++k) {
      const V q = random_vec(3.0), qd = random_vec(2.0);
      const M Bdot = (ch.inertia_matrix(V(q + h * qd)) - ch.inertia_matrix(V(q - h * qd))) / (2 * h);
      const M C = ch.coriolis_matrix(q, qd);
      const double scale = std::max(1.0, Bdot.cwiseAbs().maxCoeff());
      EXPECT_LT((Bdot - C - C.transpose()).cwiseAbs().maxCoeff() / scale, 1e-7);
      const M Nm = Bdot - 2.0 * C;
      EXPECT_LT((Nm + Nm.transpose()).cwiseAbs().maxCoeff() / scale, 1e-7);
      // C q̇ is the velocity part of the RNEA's n(q, q̇).
      const V cqd = ch.nonlinear_terms(q, qd) - ch.gravity_torque(q) - ch.friction_torque(qd);
      EXPECT_LT((C * qd - cqd).cwiseAbs().maxCoeff() / std::max(1.0, cqd.cwiseAbs().maxCoeff()), 1e-12);
    }
  }
}

TEST_F(RandomChainTest, ForwardOfInverseDynamicsIsIdentity) {
  for (int c = 0; c < 5; ++c) {
    const Chain ch = chain(true);
    for (int k = 0; k < 20; ++k) {
      const V q = random_vec(3.0), qd = random_vec(2.0), qdd = random_vec(5.0);
      const V tau = ch.inverse_dynamics(q, qd, qdd);
      EXPECT_LT((ch.forward_dynamics(q, qd, tau) - qdd).cwiseAbs().maxCoeff(), 1e-9);
      // τ = B q̈ + n (RNEA against CRBA).
      EXPECT_LT((ch.inertia_matrix(q) * qdd + ch.nonlinear_terms(q, qd) - tau).cwiseAbs().maxCoeff() /
                    std::max(1.0, tau.cwiseAbs().maxCoeff()), 1e-12);
    }
  }
}

TEST_F(RandomChainTest, DynamicSizeEqualsFixedSize) {
  std::mt19937 r1(7), r2(7);
  const Chain fixed(testing_support::random_chain_description(kN, r1, true));
  const SerialChain<double, Eigen::Dynamic> dyn(testing_support::random_chain_description(kN, r2, true));
  EXPECT_EQ(dyn.dof(), kN);
  const V q = random_vec(2.0), qd = random_vec(2.0), qdd = random_vec(2.0);
  const Eigen::VectorXd qx = q, qdx = qd, qddx = qdd;
  EXPECT_LT((dyn.inverse_dynamics(qx, qdx, qddx) - fixed.inverse_dynamics(q, qd, qdd)).norm(), 1e-12);
  EXPECT_LT((dyn.coriolis_matrix(qx, qdx) - fixed.coriolis_matrix(q, qd)).norm(), 1e-12);
  EXPECT_LT((dyn.forward_dynamics(qx, qdx, qddx) - fixed.forward_dynamics(q, qd, qdd)).norm(), 1e-12);
}

TEST_F(RandomChainTest, PowerBalanceAndEnergyConservation) {
  const Chain ch = chain(true);
  // d(T + U)/dt = q̇ᵀ (τ − τ_f) along the motion q̈ = FD(q, q̇, τ), by central differences.
  const double h = 1e-6;
  for (int k = 0; k < 10; ++k) {
    const V q = random_vec(2.0), qd = random_vec(1.0), tau = random_vec(10.0);
    const V qdd = ch.forward_dynamics(q, qd, tau);
    auto E = [&](double t) {
      const V qt = q + t * qd + 0.5 * t * t * qdd, qdt = qd + t * qdd;
      return ch.kinetic_energy(qt, qdt) + ch.potential_energy(qt);
    };
    const double dE = (E(h) - E(-h)) / (2 * h);
    const double power = qd.dot(tau - ch.friction_torque(qd));
    EXPECT_NEAR(dE, power, 1e-6 * std::max(1.0, std::abs(power)));
  }
  // Unforced, frictionless: T + U is constant; RK4 at dt = 1e-3 over 1 s (error O(dt⁴)).
  ChainDescription d = testing_support::random_chain_description(kN, rng, false);
  for (auto& j : d.joints) j.friction.viscous = 0.0;
  const Chain free_chain(d);
  V q = random_vec(1.0), qd = random_vec(1.0);
  const V zero = V::Zero();
  const double E0 = free_chain.kinetic_energy(q, qd) + free_chain.potential_energy(q);
  const double dt = 1e-3;
  for (int s = 0; s < 1000; ++s) {
    auto f = [&](const V& x, const V& xd) { return free_chain.forward_dynamics(x, xd, zero); };
    const V k1v = qd, k1a = f(q, qd);
    const V k2v = qd + 0.5 * dt * k1a, k2a = f(q + 0.5 * dt * k1v, k2v);
    const V k3v = qd + 0.5 * dt * k2a, k3a = f(q + 0.5 * dt * k2v, k3v);
    const V k4v = qd + dt * k3a, k4a = f(q + dt * k3v, k4v);
    q += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    qd += dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
  }
  const double E1 = free_chain.kinetic_energy(q, qd) + free_chain.potential_energy(q);
  EXPECT_NEAR(E1, E0, 1e-6 * std::max(1.0, std::abs(E0)));
}

TEST_F(RandomChainTest, JacobiansAgainstFiniteDifferencesOfThePose) {
  const Chain ch = chain();
  const double h = 1e-6;
  for (int k = 0; k < 10; ++k) {
    const V q = random_vec(3.0), qd = random_vec(1.0);
    const Matrix<double, 6, kN> J = ch.geometric_jacobian(q);
    const auto p = ch.tool_pose(V(q + h * qd)), m = ch.tool_pose(V(q - h * qd)), c = ch.tool_pose(q);
    const Eigen::Vector3d v = (p.position - m.position) / (2 * h);
    // [ω]× = Ṙ Rᵀ.
    const Eigen::Matrix3d W = (p.rotation - m.rotation) / (2 * h) * c.rotation.transpose();
    const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
    const Vector<double, 6> Jqd = J * qd;
    EXPECT_LT((Jqd.head<3>() - v).norm(), 1e-8);
    EXPECT_LT((Jqd.tail<3>() - w).norm(), 1e-8);
    // J̇ q̇ = d/dt (J(q) q̇) at constant q̇.
    const Vector<double, 6> Jdqd =
        (ch.geometric_jacobian(V(q + h * qd)) * qd - ch.geometric_jacobian(V(q - h * qd)) * qd) / (2 * h);
    EXPECT_LT((ch.jacobian_derivative_times_qd(q, qd) - Jdqd).norm(), 1e-7);
  }
}

TEST_F(RandomChainTest, JetDerivativesMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, kN>;
  const Chain ch = chain(true);
  const V q = random_vec(2.0), qd = random_vec(1.0), qdd = random_vec(1.0);
  Vector<Jet, kN> qj;
  for (int i = 0; i < kN; ++i) qj(i) = Jet(q(i), i);
  const Vector<Jet, kN> tau = ch.inverse_dynamics<Jet>(qj, qd.cast<Jet>(), qdd.cast<Jet>());
  const Vector<Jet, kN> acc = ch.forward_dynamics<Jet>(qj, qd.cast<Jet>(), qdd.cast<Jet>());
  const double h = 1e-6;
  for (int i = 0; i < kN; ++i) {
    V e = V::Zero();
    e(i) = h;
    const V dtau = (ch.inverse_dynamics(V(q + e), qd, qdd) - ch.inverse_dynamics(V(q - e), qd, qdd)) / (2 * h);
    const V dacc = (ch.forward_dynamics(V(q + e), qd, qdd) - ch.forward_dynamics(V(q - e), qd, qdd)) / (2 * h);
    for (int r = 0; r < kN; ++r) {
      EXPECT_NEAR(tau(r).v(i), dtau(r), 1e-6 * std::max(1.0, std::abs(dtau(r))));
      EXPECT_NEAR(acc(r).v(i), dacc(r), 1e-6 * std::max(1.0, std::abs(dacc(r))));
    }
  }
  // Both forward-dynamics methods, derivatives with respect to q, q̇ and τ in turn (the
  // Coulomb width w = 1e-3 makes ∂/∂q̇ steep near q̇ = 0: |q̇_i| ≥ 0.1 here, so h = 1e-6
  // stays where tanh is smooth; central-difference error O(h²) plus rounding 1e-16/h).
  V qv = qd;
  for (int i = 0; i < kN; ++i) qv(i) += qv(i) < 0 ? -0.1 : 0.1;
  for (int wrt = 0; wrt < 3; ++wrt) {
    Vector<Jet, kN> xq = q.cast<Jet>(), xqd = qv.cast<Jet>(), xtau = qdd.cast<Jet>();
    Vector<Jet, kN>& x = wrt == 0 ? xq : wrt == 1 ? xqd : xtau;
    for (int i = 0; i < kN; ++i) x(i).v(i) = 1.0;
    const Vector<Jet, kN> aba = ch.forward_dynamics_aba<Jet>(xq, xqd, xtau);
    const Vector<Jet, kN> chol = ch.forward_dynamics_cholesky<Jet>(xq, xqd, xtau);
    for (int i = 0; i < kN; ++i) {
      V e = V::Zero();
      e(i) = h;
      V dq = q, dqd = qv, dtau = qdd, mq = q, mqd = qv, mtau = qdd;
      (wrt == 0 ? dq : wrt == 1 ? dqd : dtau) += e;
      (wrt == 0 ? mq : wrt == 1 ? mqd : mtau) -= e;
      const V fd = (ch.forward_dynamics_cholesky(dq, dqd, dtau) - ch.forward_dynamics_cholesky(mq, mqd, mtau)) / (2 * h);
      for (int r = 0; r < kN; ++r) {
        EXPECT_NEAR(aba(r).v(i), fd(r), 1e-6 * std::max(1.0, std::abs(fd(r)))) << "wrt " << wrt << " i " << i;
        EXPECT_NEAR(chol(r).v(i), fd(r), 1e-6 * std::max(1.0, std::abs(fd(r)))) << "wrt " << wrt << " i " << i;
        EXPECT_NEAR(aba(r).a, chol(r).a, 1e-9 * std::max(1.0, std::abs(chol(r).a)));
      }
    }
  }
  // A Jet chain (derivatives with respect to the parameters) agrees in value.
  const SerialChain<Jet, kN> jc = ch.cast<Jet>();
  const Vector<Jet, kN> tj = jc.inverse_dynamics<Jet>(q.cast<Jet>(), qd.cast<Jet>(), qdd.cast<Jet>());
  for (int r = 0; r < kN; ++r) EXPECT_NEAR(tj(r).a, tau(r).a, 1e-12 * std::max(1.0, std::abs(tau(r).a)));
  const Vector<Jet, kN> aj = jc.forward_dynamics_aba<Jet>(q.cast<Jet>(), qd.cast<Jet>(), qdd.cast<Jet>());
  for (int r = 0; r < kN; ++r) EXPECT_NEAR(aj(r).a, acc(r).a, 1e-9 * std::max(1.0, std::abs(acc(r).a)));
}

}  // namespace
}  // namespace robotune
