// The chain regressor and its base parameters: Y π = τ (RNEA) on random chains and every
// DH file; the base-parameter count equals the numerical rank (SVD) of the stacked
// regressor and the closed-form count of the planar 2R arm; Y_b β = Y π at fresh states.

#include <random>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "robotune/model/base_parameters.hpp"
#include "robotune/model/scara.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "support/random_chain.hpp"

namespace robotune {
namespace {

using DynChain = SerialChain<double, Eigen::Dynamic>;
using VX = Eigen::VectorXd;

std::string robot_path(const std::string& name) { return std::string(ROBOTUNE_SOURCE_DIR) + "/robots/" + name; }

VX random_vec(int n, double s, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-s, s);
  VX v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

void expect_regressor_reproduces_rnea(const DynChain& chain, std::mt19937& rng) {
  const VX pi = chain.parameters();
  const int n = chain.dof();
  for (int k = 0; k < 20; ++k) {
    const VX q = random_vec(n, 3.0, rng), qd = random_vec(n, 2.0, rng), qdd = random_vec(n, 5.0, rng);
    const VX tau = chain.inverse_dynamics(q, qd, qdd);
    const VX ypi = chain.regressor<double>(q, qd, qdd) * pi;
    EXPECT_LT((ypi - tau).cwiseAbs().maxCoeff() / std::max(1.0, tau.cwiseAbs().maxCoeff()), 1e-12);
  }
}

TEST(ChainRegressor, ReproducesInverseDynamicsOnRandomChains) {
  std::mt19937 rng(555);
  for (int c = 0; c < 5; ++c) {
    const DynChain chain(testing_support::random_chain_description(3 + c, rng, true));
    expect_regressor_reproduces_rnea(chain, rng);
  }
}

TEST(ChainRegressor, ReproducesInverseDynamicsOnEveryDhFile) {
  std::mt19937 rng(556);
  for (const char* f : {"scara_seed_dh.yaml", "puma560.yaml"}) {
    expect_regressor_reproduces_rnea(DynChain(load_dh_file(robot_path(f))), rng);
  }
}

TEST(ChainRegressor, WithParametersRoundTripsAndScaraYpiEqualsScaraModel) {
  const SerialChain<double, 4> chain(load_dh_file(robot_path("scara_seed_dh.yaml")));
  const auto pi = chain.parameters();
  const SerialChain<double, 4> copy = chain.with_parameters(pi);
  EXPECT_EQ((copy.parameters() - pi).norm(), 0.0);
  const ScaraModel<double> scara = ScaraModel<double>::from_physical(ScaraParameters{}, 0.0, JointLimits<4>());
  std::mt19937 rng(7);
  for (int k = 0; k < 20; ++k) {
    const Vector<double, 4> q = random_vec(4, 3, rng), qd = random_vec(4, 2, rng), qdd = random_vec(4, 5, rng);
    // Y_chain π_chain = Y_scara π_scara = τ.
    const Vector<double, 4> a = chain.regressor<double>(q, qd, qdd) * pi;
    const Vector<double, 4> b = scara.regressor(q, qd, qdd) * scara.parameters();
    EXPECT_LT((a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff()), 1e-12);
  }
}

int svd_rank(const DynChain& chain, int states, unsigned seed, double tol) {
  std::mt19937 rng(seed);
  const int n = chain.dof(), p = chain.num_parameters();
  Eigen::MatrixXd W(states * n, p);
  for (int s = 0; s < states; ++s) {
    W.block(s * n, 0, n, p) = chain.regressor<double>(random_vec(n, 3, rng), random_vec(n, 2, rng), random_vec(n, 5, rng));
  }
  const VX sv = Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues();
  int r = 0;
  while (r < sv.size() && sv(r) > tol * sv(0)) ++r;
  return r;
}

void expect_base_parameters_consistent(const DynChain& chain, unsigned seed) {
  const BaseParameterSet base = compute_base_parameters(chain);
  EXPECT_EQ(base.rank, svd_rank(chain, 100, seed, 1e-8));
  EXPECT_EQ(static_cast<int>(base.names.size()), base.rank);
  const VX beta = base.base_values(chain.parameters());
  std::mt19937 rng(seed);
  const int n = chain.dof();
  for (int k = 0; k < 10; ++k) {
    const VX q = random_vec(n, 3, rng), qd = random_vec(n, 2, rng), qdd = random_vec(n, 5, rng);
    const Eigen::MatrixXd Y = chain.regressor<double>(q, qd, qdd);
    const VX tau = chain.inverse_dynamics(q, qd, qdd);
    EXPECT_LT((base.base_regressor(Y) * beta - tau).cwiseAbs().maxCoeff() / std::max(1.0, tau.cwiseAbs().maxCoeff()), 1e-9);
  }
}

TEST(BaseParameters, CountEqualsNumericalRankAndReproducesTorque) {
  expect_base_parameters_consistent(DynChain(load_dh_file(robot_path("puma560.yaml"))), 11);
  expect_base_parameters_consistent(DynChain(load_dh_file(robot_path("scara_seed_dh.yaml"))), 12);
  std::mt19937 rng(13);
  expect_base_parameters_consistent(DynChain(testing_support::random_chain_description(5, rng, true)), 13);
}

TEST(BaseParameters, PlanarTwoLinkArmHasTheClosedFormCount) {
  // A 2R arm in a vertical plane (joint axes horizontal, gravity in the plane): its
  // inertial base parameters are ZZ1R, MX1R, MY1, ZZ2, MX2, MY2 (Khalil and Dombre,
  // Modeling, Identification and Control of Robots, 2002, §12.3: 6 for the 2R arm).
  // Armature Im1 regroups into ZZ1R, Im2 stays (it acts on τ2 alone): +1; per joint F_v,
  // F_c+, F_c−: +6. Total 13.
  const std::string text =
      "convention: standard\ngravity: [-9.81, 0, 0]\nlinks:\n"
      "  - {a: 1.0, mass: 2, com: [-0.5, 0.1, 0.05], inertia: [0.1, 0.2, 0.25, 0, 0, 0],\n"
      "     motor: {gear_ratio: 10, rotor_inertia: 1e-3, viscous: 0.01, coulomb: 0.1}}\n"
      "  - {a: 0.8, mass: 1, com: [-0.4, 0.05, 0.02], inertia: [0.1, 0.1, 0.15, 0, 0, 0],\n"
      "     motor: {gear_ratio: 10, rotor_inertia: 1e-3, viscous: 0.01, coulomb: 0.1}}\n";
  const DynChain chain(parse_dh(text, "planar2r"));
  const BaseParameterSet base = compute_base_parameters(chain);
  EXPECT_EQ(base.rank, 13);
  // The names show the regrouping: m2 appears only inside combinations.
  bool m2_alone = false;
  for (const auto& s : base.names) m2_alone |= (s == "m2");
  EXPECT_FALSE(m2_alone);
  for (const auto& s : base.names) std::cout << "  " << s << "\n";
}

}  // namespace
}  // namespace robotune
