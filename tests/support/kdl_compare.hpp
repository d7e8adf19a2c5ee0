#pragma once
// SerialChain against a KDL chain at random states: tool pose, geometric Jacobian, B, g,
// C q̇, τ and forward dynamics, each to `kKdlTol` relative to max(1, ‖·‖∞) (issue 12).
// Motors and friction must be stripped from the description first (KDL models neither).

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "robotune/model/chain_description.hpp"
#include "robotune/model/serial_chain.hpp"
#include "support/kdl_urdf.hpp"

namespace robotune::test {

// The tolerance of issue 12: both sides are O(1e-16)-exact recursions on the same data;
// 1e-9 relative leaves room for B's conditioning in forward dynamics (cond(B) ≲ 1e5 here).
constexpr double kKdlTol = 1e-9;

inline double rel_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

struct RandomState {
  Eigen::VectorXd q, qd, qdd, tau;
};

//! q uniform inside the limits (±3 where a joint has none), q̇ in ±2, q̈ in ±3, τ in ±10.
inline RandomState random_state(const ChainDescription& d, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = static_cast<int>(d.joints.size());
  RandomState s{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    const auto& j = d.joints[static_cast<std::size_t>(i)];
    const double lo = std::isfinite(j.lower) ? j.lower : -3.0, hi = std::isfinite(j.upper) ? j.upper : 3.0;
    s.q(i) = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
    s.qd(i) = 2.0 * u(rng);
    s.qdd(i) = 3.0 * u(rng);
    s.tau(i) = 10.0 * u(rng);
  }
  return s;
}

template <int N>
Eigen::Matrix4d pose_matrix(const SerialChain<double, N>& c, const Eigen::VectorXd& q) {
  const auto p = c.tool_pose(q);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = p.rotation;
  T.topRightCorner<3, 1>() = p.position;
  return T;
}

//! Compares every algorithm at `count` random states; `what` names the robot in messages.
inline void compare_with_kdl(const ChainDescription& d, const KDL::Chain& kchain, const Eigen::Vector3d& gravity,
                             const std::string& what, int count = 40) {
  const SerialChain<double, Eigen::Dynamic> chain(d);
  KdlSolvers kdl(kchain, gravity);
  ASSERT_EQ(kdl.dof(), chain.dof()) << what;
  std::mt19937 rng(20261215);
  for (int k = 0; k < count; ++k) {
    const RandomState s = random_state(d, rng);
    SCOPED_TRACE(what + " state " + std::to_string(k));
    EXPECT_LT(rel_error(pose_matrix(chain, s.q), kdl.tool_pose(s.q)), kKdlTol);
    EXPECT_LT(rel_error(chain.geometric_jacobian(s.q), kdl.jacobian(s.q)), kKdlTol);
    EXPECT_LT(rel_error(chain.inertia_matrix(s.q), kdl.inertia_matrix(s.q)), kKdlTol);
    EXPECT_LT(rel_error(chain.gravity_torque(s.q), kdl.gravity_torque(s.q)), kKdlTol);
    EXPECT_LT(rel_error(chain.coriolis_matrix(s.q, s.qd) * s.qd, kdl.coriolis_times_qd(s.q, s.qd)), kKdlTol);
    EXPECT_LT(rel_error(chain.inverse_dynamics(s.q, s.qd, s.qdd), kdl.inverse_dynamics(s.q, s.qd, s.qdd)), kKdlTol);
    EXPECT_LT(rel_error(chain.forward_dynamics(s.q, s.qd, s.tau), kdl.forward_dynamics(s.q, s.qd, s.tau)), kKdlTol);
  }
}

}  // namespace robotune::test
