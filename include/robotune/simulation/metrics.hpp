#pragma once
//! Metrics of a closed-loop run and its tracking cost, accumulated at the grid nodes
//! t_k = k h, k = 0..n (T = n h):
//!
//!   max_abs_joint_error_i = max_k |q̃_i|,       rms_joint_error_i = √((1/T) ∫ q̃_i² dt)
//!   max_abs_op_error_j    = max_k |x_d,j − k(q)_j|
//!   peak_torque_i = max_k |τ_i|,                rms_torque_i = √((1/T) ∫ τ_i² dt)
//!   saturation_time       = ∫ [some |τ_i| at its limit] dt          [s]
//!   chattering_i          = (1/T) Σ_k |τ_i(t_{k+1}) − τ_i(t_k)|     (total variation per second)
//!
//!   cost = (1/T) ∫ q̃ᵀ W q̃ dt + λ (1/T) ∫ (τ/τmax)ᵀ (τ/τmax) dt + μ Σ_i chattering_i / τmax_i
//!
//! with W = diag(cost.weights), λ = cost.effort_weight, μ = cost.chattering_weight, τ the
//! applied (saturated) torque (the effort and chattering terms are dimensionless: τ over
//! τmax, and chattering in units of τmax per second), and every ∫ the trapezoidal rule
//! over the nodes. A run that stops early (diverged, left its limits) keeps the sums over
//! the nodes it reached, still divided by the full horizon T; its status says it stopped,
//! and the tuning objective adds its failure penalty to it. This cost
//! is what gain tuning minimizes. Templated on Scalar so that it carries derivatives.

#include <cmath>
#include <sstream>
#include <string>

#include "robotune/types.hpp"

namespace robotune {

//! The plain value of a double or a ceres::Jet.
inline double value_of(double x) { return x; }
template <typename Jet>
auto value_of(const Jet& x) -> decltype(x.a) {
  return x.a;
}

template <typename Scalar, int N>
struct Metrics {
  Vector<Scalar, N> max_abs_joint_error = Vector<Scalar, N>::Zero();
  Vector<Scalar, N> rms_joint_error = Vector<Scalar, N>::Zero();
  Vector<Scalar, N> max_abs_op_error = Vector<Scalar, N>::Zero();
  Vector<Scalar, N> peak_torque = Vector<Scalar, N>::Zero();
  Vector<Scalar, N> rms_torque = Vector<Scalar, N>::Zero();
  Vector<Scalar, N> chattering = Vector<Scalar, N>::Zero();
  //! max_k |u_i| of the controller's command before saturation (the tuning constraint).
  Vector<Scalar, N> peak_command = Vector<Scalar, N>::Zero();
  //! A chain's tool against its desired pose (operational paths): max_k |p_d − p| [m] and
  //! max_k angle(R_dᵀ R) [rad]. Reported, not part of the cost.
  double max_position_error = 0.0, max_orientation_error = 0.0;
  Scalar saturation_time = Scalar(0);
  Scalar cost = Scalar(0);
  //! The cost's three terms: tracking, effort (before λ) and chattering (before μ).
  Scalar tracking_term = Scalar(0), effort_term = Scalar(0), chattering_term = Scalar(0);
};

//! Cost weights (see the header comment).
template <int N>
struct CostWeights {
  Vector<double, N> weights = Vector<double, N>::Ones();
  double effort_weight = 0.0;
  double chattering_weight = 0.0;
};

}  // namespace robotune
