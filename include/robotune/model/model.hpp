#pragma once
//! The `Model` interface that trajectory, CLIK, controllers, simulator, identification
//! and tuning code is written against, checked at compile time (a C++17 emulation of a
//! concept: one static_assert per requirement, each naming what is missing).
//!
//! A type M is a Model when, with N = M::kDof (a joint count or Eigen::Dynamic), S =
//! M::ScalarType, q, q̇, q̈, τ of type Vector<S, N> and m a const M:
//!
//!   M::kDof                                  number of joints (m.dof() at run time)
//!   m.tool_pose(q)                           FramePose<S>: tool rotation and position
//!   m.link_frames(q, FramePose<S>* frames)   every link frame (N of them)
//!   m.geometric_jacobian(q)                  6×N, rows vx vy vz ωx ωy ωz, base frame
//!   m.jacobian_derivative_times_qd(q, q̇)     J̇ q̇ (6)
//!   m.inverse_dynamics(q, q̇, q̈)              τ = B q̈ + C q̇ + F_v q̇ + F_c sgn(q̇) + g
//!   m.inertia_matrix(q)                      B (N×N)
//!   m.coriolis_matrix(q, q̇)                  Christoffel C: Ḃ − 2C skew-symmetric
//!   m.gravity_torque(q)                      g
//!   m.friction_matrix()                      F_v (N×N)
//!   m.nonlinear_terms(q, q̇)                  n = C q̇ + F_v q̇ + F_c sgn(q̇) + g
//!   m.forward_dynamics(q, q̇, τ)              q̈
//!   m.kinetic_energy(q, q̇), m.potential_energy(q)
//!   m.regressor(q, q̇, q̈)                     Y with τ = Y π, π = m.parameters()
//!   m.joint_limits()                         .lower, .upper, .velocity, .effort
//!   m.with_payload(kg, com, inertia)         a copy with a payload on the tool frame
//!   m.with_scaled_masses(s)                  a copy with link masses and inertias × s
//!
//! every algorithm a member template on the state's scalar (double or ceres::Jet).
//! `ScaraModel` and `SerialChain` satisfy it (test_serial_chain_model.cpp).

#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "robotune/model/frame_pose.hpp"
#include "robotune/types.hpp"

namespace robotune {
namespace model_detail {

template <class M>
using S = typename M::ScalarType;
template <class M>
using JV = Vector<S<M>, M::kDof>;

#define ROBOTUNE_MODEL_TRAIT(name, ...)                             \
  template <class M, class = void>                                  \
  struct name : std::false_type {};                                 \
  template <class M>                                                \
  struct name<M, std::void_t<decltype(__VA_ARGS__)>> : std::true_type {};

ROBOTUNE_MODEL_TRAIT(has_kdof, std::integral_constant<int, M::kDof>{})
ROBOTUNE_MODEL_TRAIT(has_scalar, std::declval<typename M::ScalarType>())
ROBOTUNE_MODEL_TRAIT(has_dof, int(std::declval<const M&>().dof()))
ROBOTUNE_MODEL_TRAIT(has_tool_pose, FramePose<S<M>>(std::declval<const M&>().tool_pose(std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_link_frames, std::declval<const M&>().link_frames(std::declval<JV<M>>(), std::declval<FramePose<S<M>>*>()))
ROBOTUNE_MODEL_TRAIT(has_geometric_jacobian,
                     Matrix<S<M>, 6, M::kDof>(std::declval<const M&>().geometric_jacobian(std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_jdot_qd, Vector<S<M>, 6>(std::declval<const M&>().jacobian_derivative_times_qd(
                                      std::declval<JV<M>>(), std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_inverse_dynamics, JV<M>(std::declval<const M&>().inverse_dynamics(
                                               std::declval<JV<M>>(), std::declval<JV<M>>(), std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_inertia_matrix,
                     Matrix<S<M>, M::kDof, M::kDof>(std::declval<const M&>().inertia_matrix(std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_coriolis_matrix, Matrix<S<M>, M::kDof, M::kDof>(std::declval<const M&>().coriolis_matrix(
                                              std::declval<JV<M>>(), std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_gravity_torque, JV<M>(std::declval<const M&>().gravity_torque(std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_friction_matrix, Matrix<S<M>, M::kDof, M::kDof>(std::declval<const M&>().friction_matrix()))
ROBOTUNE_MODEL_TRAIT(has_nonlinear_terms,
                     JV<M>(std::declval<const M&>().nonlinear_terms(std::declval<JV<M>>(), std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_forward_dynamics, JV<M>(std::declval<const M&>().forward_dynamics(
                                               std::declval<JV<M>>(), std::declval<JV<M>>(), std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_kinetic_energy,
                     S<M>(std::declval<const M&>().kinetic_energy(std::declval<JV<M>>(), std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_potential_energy, S<M>(std::declval<const M&>().potential_energy(std::declval<JV<M>>())))
ROBOTUNE_MODEL_TRAIT(has_regressor, (std::declval<const M&>().regressor(std::declval<JV<M>>(), std::declval<JV<M>>(),
                                                                          std::declval<JV<M>>()) *
                                     std::declval<const M&>().parameters()))
ROBOTUNE_MODEL_TRAIT(has_joint_limits, (std::declval<const M&>().joint_limits().lower[0] +
                                        std::declval<const M&>().joint_limits().upper[0] +
                                        std::declval<const M&>().joint_limits().velocity[0] +
                                        std::declval<const M&>().joint_limits().effort[0]))
ROBOTUNE_MODEL_TRAIT(has_with_payload, M(std::declval<const M&>().with_payload(
                                           1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero().eval())))
ROBOTUNE_MODEL_TRAIT(has_with_scaled_masses, M(std::declval<const M&>().with_scaled_masses(1.0)))

#undef ROBOTUNE_MODEL_TRAIT

template <class M, bool = has_kdof<M>::value && has_scalar<M>::value>
struct ModelCheck {
  static_assert(has_kdof<M>::value, "robotune Model: the type lacks `static constexpr int kDof` (number of joints)");
  static_assert(has_scalar<M>::value, "robotune Model: the type lacks `using ScalarType = ...` (its parameters' scalar)");
  static constexpr bool value = false;
};

template <class M>
struct ModelCheck<M, true> {
  static_assert(has_dof<M>::value, "robotune Model: missing `int dof() const`");
  static_assert(has_tool_pose<M>::value, "robotune Model: missing `tool_pose(q)` returning FramePose<Scalar>");
  static_assert(has_link_frames<M>::value, "robotune Model: missing `link_frames(q, FramePose<Scalar>* frames)`");
  static_assert(has_geometric_jacobian<M>::value, "robotune Model: missing `geometric_jacobian(q)` returning a 6xN matrix (rows vx vy vz wx wy wz)");
  static_assert(has_jdot_qd<M>::value, "robotune Model: missing `jacobian_derivative_times_qd(q, qd)` returning a 6-vector");
  static_assert(has_inverse_dynamics<M>::value, "robotune Model: missing `inverse_dynamics(q, qd, qdd)` returning a joint vector");
  static_assert(has_inertia_matrix<M>::value, "robotune Model: missing `inertia_matrix(q)` returning an NxN matrix");
  static_assert(has_coriolis_matrix<M>::value, "robotune Model: missing `coriolis_matrix(q, qd)` returning an NxN matrix");
  static_assert(has_gravity_torque<M>::value, "robotune Model: missing `gravity_torque(q)` returning a joint vector");
  static_assert(has_friction_matrix<M>::value, "robotune Model: missing `friction_matrix()` returning an NxN matrix");
  static_assert(has_nonlinear_terms<M>::value, "robotune Model: missing `nonlinear_terms(q, qd)` returning a joint vector");
  static_assert(has_forward_dynamics<M>::value, "robotune Model: missing `forward_dynamics(q, qd, tau)` returning a joint vector");
  static_assert(has_kinetic_energy<M>::value, "robotune Model: missing `kinetic_energy(q, qd)` returning a scalar");
  static_assert(has_potential_energy<M>::value, "robotune Model: missing `potential_energy(q)` returning a scalar");
  static_assert(has_regressor<M>::value, "robotune Model: missing `regressor(q, qd, qdd)` and `parameters()` with tau = Y pi");
  static_assert(has_joint_limits<M>::value, "robotune Model: missing `joint_limits()` with lower, upper, velocity, effort");
  static_assert(has_with_payload<M>::value, "robotune Model: missing `with_payload(mass, com, inertia)` returning a model");
  static_assert(has_with_scaled_masses<M>::value, "robotune Model: missing `with_scaled_masses(s)` returning a model");
  static constexpr bool value =
      has_dof<M>::value && has_tool_pose<M>::value && has_link_frames<M>::value && has_geometric_jacobian<M>::value &&
      has_jdot_qd<M>::value && has_inverse_dynamics<M>::value && has_inertia_matrix<M>::value &&
      has_coriolis_matrix<M>::value && has_gravity_torque<M>::value && has_friction_matrix<M>::value &&
      has_nonlinear_terms<M>::value && has_forward_dynamics<M>::value && has_kinetic_energy<M>::value &&
      has_potential_energy<M>::value && has_regressor<M>::value && has_joint_limits<M>::value &&
      has_with_payload<M>::value && has_with_scaled_masses<M>::value;
};

}  // namespace model_detail

//! True when M satisfies the Model interface (without failing the build).
template <class M>
inline constexpr bool is_model_v = std::conjunction_v<
    model_detail::has_kdof<M>, model_detail::has_scalar<M>, model_detail::has_dof<M>, model_detail::has_tool_pose<M>,
    model_detail::has_link_frames<M>, model_detail::has_geometric_jacobian<M>, model_detail::has_jdot_qd<M>,
    model_detail::has_inverse_dynamics<M>, model_detail::has_inertia_matrix<M>, model_detail::has_coriolis_matrix<M>,
    model_detail::has_gravity_torque<M>, model_detail::has_friction_matrix<M>, model_detail::has_nonlinear_terms<M>,
    model_detail::has_forward_dynamics<M>, model_detail::has_kinetic_energy<M>, model_detail::has_potential_energy<M>,
    model_detail::has_regressor<M>, model_detail::has_joint_limits<M>, model_detail::has_with_payload<M>,
    model_detail::has_with_scaled_masses<M>>;

//! Fails the build with one readable message per missing member when M is not a Model:
//!   static_assert(check_model<Model>(), "");
template <class M>
constexpr bool check_model() {
  return model_detail::ModelCheck<M>::value;
}

}  // namespace robotune
