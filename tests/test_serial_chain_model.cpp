// The Model interface: ScaraModel and SerialChain (fixed and Dynamic size, double and
// Jet) satisfy it; ScaraModel's new members (geometric Jacobian, J̇ q̇, link frames,
// payload and scaled-mass copies) agree with the SCARA built as a chain and with
// from_physical; no heap allocation inside a SerialChain time step for N ≤ 7.

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "robotune/model/model.hpp"
#include "robotune/model/scara.hpp"
#include "robotune/model/serial_chain.hpp"
#include "support/random_chain.hpp"
#include "support/scara_chain.hpp"

// Replaces operator new of the whole test executable (it only counts): the allocation test.
#include "support/allocation_counter.hpp"

namespace robotune {
namespace {

using Jet = ceres::Jet<double, 4>;
static_assert(check_model<ScaraModel<double>>(), "");
static_assert(check_model<ScaraModel<Jet>>(), "");
static_assert(check_model<SerialChain<double, 4>>(), "");
static_assert(check_model<SerialChain<double, 7>>(), "");
static_assert(check_model<SerialChain<double, Eigen::Dynamic>>(), "");
static_assert(check_model<SerialChain<Jet, 6>>(), "");
struct NotAModel {
  static constexpr int kDof = 2;
  using ScalarType = double;
};
static_assert(!is_model_v<NotAModel>, "a type without the members is not a Model");
static_assert(!is_model_v<int>, "");

using V4 = Vector<double, 4>;

TEST(ModelInterface, ScaraKinematicsMatchTheChain) {
  const ScaraParameters p;
  const ScaraModel<double> scara = ScaraModel<double>::from_physical(p, 0.0, JointLimits<4>());
  const SerialChain<double, 4> chain(testing_support::scara_chain_description(p, 0.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 50; ++k) {
    const V4 q(u(rng), u(rng), u(rng), u(rng)), qd(u(rng), u(rng), u(rng), u(rng));
    EXPECT_LT((scara.geometric_jacobian(q) - chain.geometric_jacobian(q)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((scara.jacobian_derivative_times_qd(q, qd) - chain.jacobian_derivative_times_qd(q, qd)).cwiseAbs().maxCoeff(), 1e-12);
    FramePose<double> fs[4], fc[4];
    scara.link_frames(q, fs);
    chain.link_frames(q, fc);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT((fs[i].rotation - fc[i].rotation).norm(), 1e-12) << i;
      EXPECT_LT((fs[i].position - fc[i].position).norm(), 1e-12) << i;
    }
  }
}

TEST(ModelInterface, PayloadAndScaledMassCopies) {
  const ScaraParameters p;
  const auto lim = JointLimits<4>();
  const ScaraModel<double> bare = ScaraModel<double>::from_physical(p, 0.0, lim);
  const ScaraModel<double> loaded = ScaraModel<double>::from_physical(p, 5.0, lim);
  // The seed's payload (a 5 kg point mass on the joint-4 axis, spec §2) two ways.
  EXPECT_LT((bare.with_payload(5.0, Eigen::Vector3d::Zero()).parameters() - loaded.parameters()).cwiseAbs().maxCoeff(), 1e-12);
  // A payload inertia Izz acts as Il4 does.
  ScaraParameters p4 = p;
  p4.Il4 += 0.3;
  const Eigen::Matrix3d I = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
  EXPECT_LT((bare.with_payload(5.0, Eigen::Vector3d(0, 0, -0.1), I).parameters() -
             ScaraModel<double>::from_physical(p4, 5.0, lim).parameters()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(bare.with_payload(1.0, Eigen::Vector3d(0.1, 0, 0)), Error);
  // Scaled masses: links × 1.2, motors unchanged (tuning/objective.cpp's `scaled`).
  ScaraParameters ps = p;
  for (double* x : {&ps.ml1, &ps.ml2, &ps.ml3, &ps.ml4, &ps.Il1, &ps.Il2, &ps.Il4}) *x *= 1.2;
  EXPECT_LT((loaded.with_scaled_masses(1.2).parameters() - ScaraModel<double>::from_physical(ps, 5.0, lim).parameters())
                .cwiseAbs().maxCoeff(), 1e-12);
  const ScaraModel<double> identified(1.0, 0.5, 0.5, 9.81, loaded.parameters(), lim);
  EXPECT_THROW(identified.with_scaled_masses(1.2), Error);
  // The chain's copies equal the chain built with the payload / scaled masses.
  const SerialChain<double, 4> chain(testing_support::scara_chain_description(p, 0.0));
  const SerialChain<double, 4> chain5(testing_support::scara_chain_description(p, 5.0));
  const V4 q(0.3, -0.5, 0.4, 1.0), qd(0.2, -1.0, 0.5, 0.7), qdd(1.0, 2.0, -1.0, 0.5);
  EXPECT_LT((chain.with_payload(5.0, Eigen::Vector3d::Zero()).inverse_dynamics(q, qd, qdd) -
             chain5.inverse_dynamics(q, qd, qdd)).norm(), 1e-10);
  EXPECT_LT((chain5.with_scaled_masses(1.2).inverse_dynamics(q, qd, qdd) -
             ScaraModel<double>::from_physical(ps, 5.0 * 1.2, lim).inverse_dynamics(q, qd, qdd)).norm(), 1e-10);
}

template <int N>
void expect_no_allocation_in_a_step() {
  std::mt19937 rng(N);
  const SerialChain<double, N> chain(testing_support::random_chain_description(N, rng, true));
  using V = Vector<double, N>;
  const V q = V::Constant(0.3), qd = V::Constant(-0.2), qdd = V::Constant(0.7);
  V acc = V::Zero();
  double e = 0.0;
  g_allocations = 0;
  g_counting = true;
  acc += chain.inverse_dynamics(q, qd, qdd);
  acc += chain.forward_dynamics(q, qd, qdd);
  acc += chain.forward_dynamics_aba(q, qd, qdd);
  acc += chain.forward_dynamics_cholesky(q, qd, qdd);
  acc += chain.gravity_torque(q);
  acc += chain.inertia_matrix(q) * qd;
  acc += chain.coriolis_matrix(q, qd) * qd;
  acc += chain.geometric_jacobian(q).transpose() * chain.jacobian_derivative_times_qd(q, qd);
  e += chain.kinetic_energy(q, qd) + chain.potential_energy(q) + chain.tool_pose(q).position.sum();
  acc += chain.template regressor<double>(q, qd, qdd) * chain.parameters();
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "N = " << N;
  EXPECT_TRUE(acc.allFinite() && std::isfinite(e));
}

TEST(SerialChainAllocation, NoHeapInATimeStepUpToSevenJoints) {
  expect_no_allocation_in_a_step<1>();
  expect_no_allocation_in_a_step<4>();
  expect_no_allocation_in_a_step<6>();
  expect_no_allocation_in_a_step<7>();
  // The counter works: the Dynamic chain allocates.
  std::mt19937 rng(9);
  const SerialChain<double, Eigen::Dynamic> dyn(testing_support::random_chain_description(7, rng, true));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  g_allocations = 0;
  g_counting = true;
  const Eigen::VectorXd tau = dyn.inverse_dynamics(q, q, q);
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
  g_allocations = 0;
  g_counting = true;
  const Eigen::VectorXd qdd = dyn.forward_dynamics_aba(q, q, q);
  g_counting = false;
  EXPECT_TRUE(qdd.allFinite());
  EXPECT_GT(g_allocations.load(), 0);
  EXPECT_TRUE(tau.allFinite());
}

}  // namespace
}  // namespace robotune
