#pragma once
//! Continuous Lyapunov equation Hᵀ Q + Q H = −P (the convention of spec §7: for a Hurwitz
//! H and P ≻ 0 its solution Q ≻ 0 makes V = ξᵀ Q ξ a Lyapunov function of ξ̇ = H ξ).

#include <Eigen/Core>

#include "robotune/types.hpp"

namespace robotune {

//! Solves Hᵀ Q + Q H = −P by the Kronecker form (I ⊗ Hᵀ + Hᵀ ⊗ I) vec Q = −vec P.
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& H, const Eigen::MatrixXd& P);

//! The residual ‖Hᵀ Q + Q H + P‖_F.
double lyapunov_residual(const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& P);

//! One joint's 2×2 block of the decoupled robust-control Lyapunov problem: with
//! H_i = [0 1; −kp −kd] and P_i = p I₂, the solution Q_i = [q11 q12; q12 q22] is
//!   q12 = p / (2 kp),  q22 = (p + 2 q12) / (2 kd),  q11 = kp q22 + kd q12,
//! so that z_i = (Dᵀ Q ξ)_i = q12 q̃_i + q22 q̃̇_i. Templated for ceres::Jet gains.
template <typename Scalar>
struct JointLyapunov {
  Scalar q11, q12, q22;
};

template <typename Scalar>
JointLyapunov<Scalar> joint_lyapunov(const Scalar& kp, const Scalar& kd, const Scalar& p) {
  JointLyapunov<Scalar> s;
  s.q12 = p / (Scalar(2) * kp);
  s.q22 = (p + Scalar(2) * s.q12) / (Scalar(2) * kd);
  s.q11 = kp * s.q22 + kd * s.q12;
  return s;
}

}  // namespace robotune
