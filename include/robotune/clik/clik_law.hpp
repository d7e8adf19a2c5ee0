#pragma once
//! The CLIK law of spec §6 at one instant: q̈ (second order) or q̇ (first order) from the
//! operational error, with the damped least-squares inverse near a singularity (clik.hpp
//! writes the law out).

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "robotune/clik/clik_settings.hpp"
#include "robotune/model/model.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/types.hpp"

namespace robotune {

namespace detail {

//! J⁻¹ rhs, or the damped least-squares solution near a singularity.
template <int N>
Vector<double, N> solve_jacobian(const Matrix<double, N, N>& J, const Vector<double, N>& rhs,
                                 double measure, double threshold, double damping,
                                 bool* damped) {
  if (measure >= threshold || threshold <= 0.0) {
    *damped = false;
    return J.partialPivLu().solve(rhs);
  }
  const double r = measure / threshold;
  const double lambda2 = damping * (1.0 - r * r);
  *damped = true;
  const Matrix<double, N, N> JJt =
      J * J.transpose() + lambda2 * Matrix<double, N, N>::Identity();
  return J.transpose() * JJt.partialPivLu().solve(rhs);
}

}  // namespace detail

//! The CLIK law at (t, q, q̇): q̈ (second order) or q̇ (first order); optionally e, ė
//! (second order) and whether the damped inverse was used.
template <class Model, class Path>
Vector<double, Model::kDof> clik_rate(const Model& model, const Path& path,
                                      const ClikSettings<Model::kDof>& settings, double t,
                                      const Vector<double, Model::kDof>& q,
                                      const Vector<double, Model::kDof>& qd,
                                      Vector<double, Model::kDof>* e_out = nullptr,
                                      Vector<double, Model::kDof>* edot_out = nullptr,
                                      bool* damped = nullptr) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  using V = Vector<double, N>;
  const PathSample<N> xd = path.evaluate(t);
  const V e = xd.position - model.forward_kinematics(q);
  const Matrix<double, N, N> J = model.analytic_jacobian(q);
  const double m = model.singularity_measure(q);
  bool d = false;
  V out;
  if (settings.order == 2) {
    const V edot = xd.velocity - J * qd;
    const V rhs = xd.acceleration + settings.kd.cwiseProduct(edot) +
                  settings.kp.cwiseProduct(e) - model.jacobian_derivative(q, qd) * qd;
    out = detail::solve_jacobian<N>(J, rhs, m, settings.singularity_threshold,
                                    settings.damping, &d);
    if (edot_out) *edot_out = edot;
  } else if (settings.method == ClikSettings<N>::Method::kInverse) {
    out = detail::solve_jacobian<N>(J, V(xd.velocity + settings.gain.cwiseProduct(e)), m,
                                    settings.singularity_threshold, settings.damping, &d);
  } else {
    out = J.transpose() * settings.gain.cwiseProduct(e);
  }
  if (damped) *damped = d;
  if (e_out) *e_out = e;
  return out;
}

}  // namespace robotune
