#pragma once
//! Exact joint setpoints from the closed-form inverse kinematics (spec §6):
//! q_d = IK(x_d), q̇_d = J_A⁻¹ ẋ_d, q̈_d = J_A⁻¹ (ẍ_d − J̇_A q̇_d).

#include <Eigen/LU>

#include "robotune/types.hpp"
#include "robotune/model/model.hpp"

namespace robotune {

//! A joint-space setpoint.
template <int N>
struct JointSetpoint {
  Vector<double, N> q = Vector<double, N>::Zero();    //!< q_d
  Vector<double, N> qd = Vector<double, N>::Zero();   //!< q̇_d
  Vector<double, N> qdd = Vector<double, N>::Zero();  //!< q̈_d
};

//! The exact setpoint at time t; of several IK solutions the one nearest `reference`.
//! `inverse_kinematics_near(model, x, reference)` is the model's closed-form IK.
template <class Model, class Path>
JointSetpoint<Model::kDof> ik_setpoint(const Model& model, const Path& path, double t,
                                       const Vector<double, Model::kDof>& reference) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  const auto xd = path.evaluate(t);
  JointSetpoint<N> s;
  s.q = inverse_kinematics_near(model, xd.position, reference);
  const Matrix<double, N, N> J = model.analytic_jacobian(s.q);
  const Eigen::PartialPivLU<Matrix<double, N, N>> lu(J);
  s.qd = lu.solve(xd.velocity);
  s.qdd = lu.solve(Vector<double, N>(xd.acceleration - model.jacobian_derivative(s.q, s.qd) * s.qd));
  return s;
}

}  // namespace robotune
