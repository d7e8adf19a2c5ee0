// visit_chain: the fixed-size chain is chosen from the joint count read at load time (1 to
// 7 joints; Eigen::Dynamic above), and computes what the dynamic-size chain computes.

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/model/chain_dispatch.hpp"
#include "support/random_chain.hpp"

namespace robotune {
namespace {

TEST(ChainDispatch, FixedSizeUpToSevenJointsAndTheSameDynamics) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 1; n <= 9; ++n) {
    const ChainDescription d = testing_support::random_chain_description(n, rng, true);
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q(i) = u(rng), qd(i) = u(rng), qdd(i) = u(rng);
    int kdof = 0;
    const Eigen::VectorXd tau = visit_chain(d, [&](const auto& chain) {
      using Chain = std::decay_t<decltype(chain)>;
      kdof = Chain::kDof;
      using V = Vector<double, Chain::kDof>;
      return Eigen::VectorXd(chain.inverse_dynamics(V(q), V(qd), V(qdd)));
    });
    EXPECT_EQ(kdof, n <= kMaxFixedJoints ? n : Eigen::Dynamic) << n << " joints";
    const SerialChain<double, Eigen::Dynamic> reference(d);
    EXPECT_LT((tau - reference.inverse_dynamics(q, qd, qdd)).cwiseAbs().maxCoeff(),
              1e-12 * std::max(1.0, tau.cwiseAbs().maxCoeff()))
        << n << " joints";
  }
}

TEST(ChainDispatch, AnEmptyChainNamesItsSource) {
  ChainDescription d;
  d.source = "arm.urdf";
  try {
    visit_chain(d, [](const auto& chain) { return chain.dof(); });
    FAIL() << "an empty chain was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "arm.urdf: the chain has no moving joint");
  }
}

}  // namespace
}  // namespace robotune
