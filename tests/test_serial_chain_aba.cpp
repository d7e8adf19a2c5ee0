// The articulated-body forward dynamics (`forward_dynamics_aba`) against two independent
// computations of q̈: the Cholesky path B(q)⁻¹ (τ − n(q, q̇)) (CRBA + RNEA, checked against
// KDL and ScaraModel elsewhere) on random chains with full rotors, armature-only motors,
// prismatic joints and asymmetric Coulomb friction, fixed N = 1…7 and Dynamic; and Orocos
// KDL's ChainFdSolver_RNE (a CRBA + RNEA + LDL solver written independently) reading every
// URDF in robots/ and a user's URDF, motors and friction off (KDL models neither). Jet
// derivatives of the ABA are in test_serial_chain_identities.cpp, the seed SCARA (full
// rotors with their coupling terms) against ScaraModel's closed form in
// test_serial_chain.cpp and test_serial_chain_dh.cpp.

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "support/kdl_urdf.hpp"
#include "support/random_chain.hpp"
#include "support/user_arm_urdf.hpp"

namespace robotune {
namespace {

const std::string kRobots = std::string(ROBOTUNE_SOURCE_DIR) + "/robots/";

// ‖a − b‖∞ / max(1, ‖b‖∞).
template <class A, class B>
double rel(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// Both sides solve B q̈ = τ − n with O(1e-16) recursions; their difference is rounding times
// cond(B), which is below 1e5 on these chains (the random chains' gear ratios reach 51, so
// k_r² I_m up to 0.26 kg m² beside link inertias of 1e-2…1): 1e-9 relative leaves room.
constexpr double kTol = 1e-9;

template <int N>
void expect_aba_equals_cholesky_on_random_chains(unsigned seed) {
  using V = Vector<double, N>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rnd = [&](double s) {
    V v;
    for (int i = 0; i < N; ++i) v(i) = s * u(rng);
    return v;
  };
  for (int c = 0; c < 10; ++c) {
    // Odd chains: every rotor the full model; even: random_chain_description's mix (every
    // fourth joint armature only). Coulomb friction (asymmetric on odd joints) on all.
    ChainDescription d = testing_support::random_chain_description(N, rng, true);
    if (c % 2 == 1)
      for (auto& j : d.joints) j.motor.armature_only = false;
    const SerialChain<double, N> chain(d);
    for (int k = 0; k < 20; ++k) {
      const V q = rnd(3.0), qd = rnd(2.0), tau = rnd(20.0);
      const V aba = chain.forward_dynamics_aba(q, qd, tau), chol = chain.forward_dynamics_cholesky(q, qd, tau);
      EXPECT_LT(rel(aba, chol), kTol) << "N = " << N << ", chain " << c << ", state " << k;
      // forward_dynamics is one of the two.
      EXPECT_LT(rel(chain.forward_dynamics(q, qd, tau), chol), kTol);
    }
  }
}

TEST(SerialChainAba, EqualsCholeskyOnRandomChainsWithMotorsAndFriction) {
  expect_aba_equals_cholesky_on_random_chains<1>(11);
  expect_aba_equals_cholesky_on_random_chains<2>(12);
  expect_aba_equals_cholesky_on_random_chains<3>(13);
  expect_aba_equals_cholesky_on_random_chains<4>(14);
  expect_aba_equals_cholesky_on_random_chains<5>(15);
  expect_aba_equals_cholesky_on_random_chains<6>(16);
  expect_aba_equals_cholesky_on_random_chains<7>(17);
}

TEST(SerialChainAba, DynamicSizeBeyondSevenJoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {3, 9, 12}) {
    ChainDescription d = testing_support::random_chain_description(n, rng, true);
    const SerialChain<double, Eigen::Dynamic> chain(d);
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd q(n), qd(n), tau(n);
      for (int i = 0; i < n; ++i) q(i) = 3 * u(rng), qd(i) = 2 * u(rng), tau(i) = 20 * u(rng);
      EXPECT_LT(rel(chain.forward_dynamics_aba(q, qd, tau), chain.forward_dynamics_cholesky(q, qd, tau)), kTol)
          << "n = " << n;
      // τ = ID(q, q̇, ABA(q, q̇, τ)): the ABA inverts the RNEA (motors and friction included).
      EXPECT_LT(rel(chain.inverse_dynamics(q, qd, Eigen::VectorXd(chain.forward_dynamics_aba(q, qd, tau))), tau), 1e-9);
    }
  }
}

TEST(SerialChainAba, FixedSizeEqualsDynamicSize) {
  std::mt19937 r1(8), r2(8);
  const SerialChain<double, 7> fixed(testing_support::random_chain_description(7, r1, true));
  const SerialChain<double, Eigen::Dynamic> dyn(testing_support::random_chain_description(7, r2, true));
  const Vector<double, 7> q = Vector<double, 7>::LinSpaced(-1.0, 1.2), qd = Vector<double, 7>::LinSpaced(0.7, -0.9);
  const Vector<double, 7> tau = Vector<double, 7>::LinSpaced(-5.0, 8.0);
  const Eigen::VectorXd qx = q, qdx = qd, taux = tau;
  EXPECT_LT((dyn.forward_dynamics_aba(qx, qdx, taux) - fixed.forward_dynamics_aba(q, qd, tau)).norm(), 1e-12);
}

// ---- every robot file: against KDL (motors and friction off), and ABA = Cholesky with
// the file's motors and friction and with full rotors on every joint ----

std::vector<std::string> robot_files(const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(kRobots))
    if (e.path().extension() == ext) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

struct Random {
  std::mt19937 rng{20261215};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  //! q within the limits (±3 where unbounded), q̇ in [−2, 2], τ in [−10, 10]·scale.
  void state(const ChainDescription& d, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& tau,
             double tau_scale = 10.0) {
    const int n = static_cast<int>(d.joints.size());
    q.resize(n), qd.resize(n), tau.resize(n);
    for (int i = 0; i < n; ++i) {
      const auto& j = d.joints[static_cast<std::size_t>(i)];
      const double lo = std::isfinite(j.lower) ? j.lower : -3.0, hi = std::isfinite(j.upper) ? j.upper : 3.0;
      q(i) = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
      qd(i) = 2.0 * u(rng);
      tau(i) = tau_scale * u(rng);
    }
  }
};

void compare_aba_with_kdl(ChainDescription d, const KDL::Chain& kchain, const std::string& what) {
  strip_motors_and_friction(d);
  const SerialChain<double, Eigen::Dynamic> chain(d);
  test::KdlSolvers kdl(kchain, d.gravity);
  ASSERT_EQ(kdl.dof(), chain.dof()) << what;
  Random r;
  Eigen::VectorXd q, qd, tau;
  for (int k = 0; k < 40; ++k) {
    r.state(d, q, qd, tau);
    EXPECT_LT(rel(chain.forward_dynamics_aba(q, qd, tau), kdl.forward_dynamics(q, qd, tau)), kTol)
        << what << " state " << k;
  }
}

TEST(SerialChainAba, EqualsKdlOnEveryUrdfInRobots) {
  const auto files = robot_files(".urdf");
  ASSERT_GE(files.size(), 4u);  // ur5, panda, puma560, scara_seed
  for (const std::string& f : files) {
    const ChainDescription d = load_urdf(kRobots + f);  // root link to the only leaf
    compare_aba_with_kdl(d, test::kdl_chain_from_urdf(kRobots + f, d.base_link, d.tip_link), f);
  }
}

TEST(SerialChainAba, EqualsKdlOnAUsersUrdfAndOnThePumaDhFile) {
  compare_aba_with_kdl(parse_urdf(test::user_arm_urdf(), "user_arm.urdf"),
                       test::kdl_chain_from_urdf(test::user_arm_urdf(), "world", "gripper", true), "user_arm");
  // robots/puma560.yaml is KDL's Puma of robots/puma560.urdf (test_chain_kdl.cpp).
  compare_aba_with_kdl(load_dh_file(kRobots + "puma560.yaml"),
                       test::kdl_chain_from_urdf(kRobots + "puma560.urdf", "base_link", "tool0"), "puma560.yaml");
}

TEST(SerialChainAba, EqualsCholeskyOnEveryRobotFileWithMotorsAndFriction) {
  std::vector<ChainDescription> chains;
  for (const std::string& f : robot_files(".urdf")) chains.push_back(load_urdf(kRobots + f));
  for (const std::string& f : robot_files(".yaml")) chains.push_back(load_dh_file(kRobots + f));
  Random r;
  for (ChainDescription d : chains) {
    for (int variant = 0; variant < 2; ++variant) {
      // Variant 0: the file's own motors and friction (the Puma's armature and asymmetric
      // Coulomb friction, the SCARA DH file's full rotors). Variant 1: a full rotor on every
      // joint (gear ratios 20…100, I_m 1e-5…1e-4 kg m²) and friction on every joint.
      if (variant == 1) {
        for (auto& j : d.joints) {
          j.motor.armature_only = false;
          j.motor.gear_ratio = 60.0 + 40.0 * r.u(r.rng);
          j.motor.rotor_inertia = 5.5e-5 + 4.5e-5 * r.u(r.rng);
          j.friction.viscous = 1.0 + 0.5 * r.u(r.rng);
          j.friction.coulomb = 2.0 + r.u(r.rng);
          j.friction.coulomb_negative = 2.0 + r.u(r.rng);
        }
      }
      const SerialChain<double, Eigen::Dynamic> chain(d);
      Eigen::VectorXd q, qd, tau;
      for (int k = 0; k < 20; ++k) {
        r.state(d, q, qd, tau, 50.0);
        EXPECT_LT(rel(chain.forward_dynamics_aba(q, qd, tau), chain.forward_dynamics_cholesky(q, qd, tau)), kTol)
            << d.source << " variant " << variant << " state " << k;
      }
    }
  }
}

}  // namespace
}  // namespace robotune
