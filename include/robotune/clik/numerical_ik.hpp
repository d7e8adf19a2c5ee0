#pragma once
//! Numerical inverse kinematics for any Model (issue 13 item 3): damped least squares on
//! the task error with an adaptive damping (Levenberg–Marquardt), joint limits enforced by
//! projection, and for redundant arms a null-space pull towards a reference configuration
//! so that a path solved sample by sample stays on one branch.
//!
//! Task error e (the rows the task selects):
//!   position          e = p_d − p                                    (3)
//!   position + yaw    e = [p_d − p; wrap(φ_d − φ)], φ = atan2(R₂₁, R₁₁)  (4; the SCARA's task)
//!   pose              e = [p_d − p; e_O], e_O of Siciliano §3.7.3      (6)
//! Step: Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ ė* + (I − J⁺J) k_ns (q_ref − q), with J the geometric
//! Jacobian's task rows and ė* = e, except that the orientation part is 2 e_O (near the
//! solution e_O ≈ ½ δ â for a remaining rotation δ about â, which ω Δt = δ â removes); λ is
//! lowered after a step that reduces |e| and raised (the step refused) after one that does
//! not. Storage is fixed-size for a fixed N (task rows at most 6).

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SVD>

#include "robotune/clik/task_kind.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/model.hpp"
#include "robotune/trajectory/rotation.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! A target: the tool position [m] and, as the task needs, its yaw φ [rad] about the base z
//! axis or its rotation (axes in the base frame).
struct IkTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

//! Settings of the solver (defaults suit arms of about a metre).
struct IkSettings {
  TaskKind task = TaskKind::kPose;
  double position_tolerance = 1e-10;     //!< |p_d − p| at convergence [m]
  double orientation_tolerance = 1e-10;  //!< |e_O| (≈ half the angle) or |Δφ| [rad]
  int max_iterations = 200;
  double initial_damping = 1e-3;  //!< λ of the first step [m or rad]
  double null_space_gain = 0.5;   //!< k_ns of the pull towards the reference (redundant arms)
  bool respect_limits = true;     //!< project every iterate into [lower, upper]
};

//! Outcome: converged or not, the solution (the last iterate when not), the remaining
//! errors, iterations, and a message saying why it stopped.
template <int N>
struct IkSolution {
  bool converged = false;
  Vector<double, N> q;
  double position_error = 0.0;     //!< |p_d − p| [m]
  double orientation_error = 0.0;  //!< |e_O| or |Δφ| [rad] (0 for the position task)
  int iterations = 0;
  std::string message;
};

namespace ik_detail {

inline double wrap_angle(double a) { return std::remainder(a, 2.0 * kPi); }

using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
template <int N>
using TaskJacobian = Eigen::Matrix<double, Eigen::Dynamic, N, 0, 6, N>;
using TaskSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

template <int N, class M>
TaskVector task_error(const M& model, const Vector<double, N>& q, const IkTarget& target, TaskKind task) {
  const FramePose<double> pose = model.tool_pose(q);
  TaskVector e(task_rows(task));
  e.head<3>() = target.position - pose.position;
  if (task == TaskKind::kPositionYaw) {
    e(3) = wrap_angle(target.yaw - std::atan2(pose.rotation(1, 0), pose.rotation(0, 0)));
  } else if (task == TaskKind::kPose) {
    UnitQuaternion<double> qd = unit_quaternion<double>(target.rotation);
    const UnitQuaternion<double> qa = unit_quaternion<double>(pose.rotation);
    continue_hemisphere(qd, qa);
    e.tail<3>() = orientation_error(qd, qa);
  }
  return e;
}

}  // namespace ik_detail

//! Solves for q from `start`; `reference` is the configuration the null-space term pulls
//! towards (the previous sample's solution along a path; `start` when not given). Never
//! throws on an unreachable target: `converged` is false and the message gives the error
//! left and the reason (limits reached, no progress, iteration limit).
template <class M, int N = M::kDof>
IkSolution<N> solve_inverse_kinematics(const M& model, const IkTarget& target, const Vector<double, N>& start,
                                       const IkSettings& settings = {},
                                       const Vector<double, N>* reference = nullptr) {
  static_assert(check_model<M>(), "solve_inverse_kinematics needs a Model");
  const int n = model.dof();
  const int m = task_rows(settings.task);
  const auto& limits = model.joint_limits();
  auto project = [&](Vector<double, N>& q) {
    if (!settings.respect_limits) return;
    for (int i = 0; i < n; ++i) q(i) = std::clamp(q(i), limits.lower[i], limits.upper[i]);
  };
  using ik_detail::TaskVector;
  auto error_norms = [&](const TaskVector& e, double& ep, double& eo) {
    ep = e.head<3>().norm();
    eo = m > 3 ? e.tail(m - 3).norm() : 0.0;
  };
  // The orientation rows weigh like positions at the scale of one metre: |e_O| ≈ ½ angle.
  auto weighted = [&](const TaskVector& e) { return std::hypot(e.head<3>().norm(), m > 3 ? e.tail(m - 3).norm() : 0.0); };

  IkSolution<N> out;
  out.q = start;
  project(out.q);
  const Vector<double, N> q_ref = reference ? *reference : start;
  double lambda = settings.initial_damping;
  TaskVector e = ik_detail::task_error<N>(model, out.q, target, settings.task);
  double cost = weighted(e);
  int stalled = 0;
  for (out.iterations = 0; out.iterations < settings.max_iterations; ++out.iterations) {
    error_norms(e, out.position_error, out.orientation_error);
    if (out.position_error <= settings.position_tolerance && out.orientation_error <= settings.orientation_tolerance) {
      out.converged = true;
      out.message = "converged";
      return out;
    }
    const Matrix<double, 6, N> J6 = model.geometric_jacobian(out.q);
    ik_detail::TaskJacobian<N> J(m, n);
    J.topRows(3) = J6.template topRows<3>();
    TaskVector target_rate = e;
    if (settings.task == TaskKind::kPositionYaw) {
      J.row(3) = J6.row(5);
    } else if (settings.task == TaskKind::kPose) {
      J.bottomRows(3) = J6.template bottomRows<3>();
      target_rate.tail<3>() *= 2.0;  // ė_O ≈ −½ ω near the solution: aim ω at 2 e_O
    }
    const ik_detail::TaskSquare A = J * J.transpose() + lambda * lambda * ik_detail::TaskSquare::Identity(m, m);
    Vector<double, N> dq = J.transpose() * A.ldlt().solve(target_rate);
    if (n > m && settings.null_space_gain > 0.0) {
      // (I − J⁺J) with the pseudo-inverse of the undamped J (SVD: safe at singularities).
      const Eigen::JacobiSVD<ik_detail::TaskJacobian<N>> svd(J, Eigen::ComputeFullV);
      const auto& s = svd.singularValues();
      int rank = 0;
      for (int i = 0; i < s.size(); ++i) rank += s(i) > 1e-9 * std::max(1.0, s(0));
      const Vector<double, N> pull = settings.null_space_gain * (q_ref - out.q);
      const auto V_null = svd.matrixV().rightCols(n - rank);
      dq += V_null * (V_null.transpose() * pull);
    }
    Vector<double, N> trial = out.q + dq;
    project(trial);
    const TaskVector e_trial = ik_detail::task_error<N>(model, trial, target, settings.task);
    const double c_trial = weighted(e_trial);
    if (c_trial < cost || (c_trial <= cost * (1 + 1e-12) && dq.norm() < 1e-14)) {
      out.q = trial;
      e = e_trial;
      stalled = cost - c_trial < 1e-15 * std::max(1.0, cost) ? stalled + 1 : 0;
      cost = c_trial;
      lambda = std::max(lambda / 3.0, 1e-9);
    } else {
      lambda *= 4.0;
      ++stalled;
    }
    if (stalled > 30 || !(lambda < 1e6)) break;
  }
  error_norms(e, out.position_error, out.orientation_error);
  out.converged = out.position_error <= settings.position_tolerance &&
                  out.orientation_error <= settings.orientation_tolerance;
  std::ostringstream s;
  if (out.converged) {
    s << "converged";
  } else {
    int at_limit = -1;
    for (int i = 0; i < n && settings.respect_limits; ++i)
      if (out.q(i) <= limits.lower[i] || out.q(i) >= limits.upper[i]) at_limit = i;
    s << "no solution found: position error " << out.position_error << " m, orientation error "
      << out.orientation_error << " rad left after " << out.iterations << " iterations";
    if (at_limit >= 0) s << " (joint " << at_limit + 1 << " is at its limit)";
    else s << " (the target may be out of reach, or at a singular configuration)";
  }
  out.message = s.str();
  return out;
}

//! solve_inverse_kinematics from `start` and, when that does not converge, from `restarts`
//! seeded random configurations inside the limits (a start at a singular or far
//! configuration is not the target's fault), each pulled towards `start` in the null space.
//! Returns the first converged solution, else the one with the smallest error left.
template <class M, int N = M::kDof>
IkSolution<N> solve_inverse_kinematics_with_restarts(const M& model, const IkTarget& target,
                                                     const Vector<double, N>& start, const IkSettings& settings = {},
                                                     int restarts = 32, unsigned seed = 12345u) {
  IkSolution<N> best = solve_inverse_kinematics(model, target, start, settings);
  if (best.converged) return best;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto& lim = model.joint_limits();
  for (int attempt = 0; attempt < restarts; ++attempt) {
    Vector<double, N> q = start;
    for (int i = 0; i < model.dof(); ++i) {
      const double lo = std::isfinite(lim.lower[i]) ? lim.lower[i] : -kPi;
      const double hi = std::isfinite(lim.upper[i]) ? lim.upper[i] : kPi;
      q(i) = lo + (hi - lo) * u(rng);
    }
    const IkSolution<N> s = solve_inverse_kinematics(model, target, q, settings, &start);
    if (s.converged) return s;
    if (s.position_error + s.orientation_error < best.position_error + best.orientation_error) best = s;
  }
  return best;
}

}  // namespace robotune
