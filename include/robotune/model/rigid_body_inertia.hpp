#pragma once
//! Operations on the mass properties of one rigid body (`RigidBodyInertia`): merging a
//! rigidly attached child into its parent (what a loader does with a fixed joint), and the
//! checks of physical plausibility that loaders run on published parameter sets.
//!
//! A body is physically realisable exactly when its pseudo-inertia
//!   J = [ Σ  h ; hᵀ  m ],  Σ = ½ tr(I_O) 1 − I_O,  h = m c,  I_O = I_c + m (cᵀc 1 − c cᵀ)
//! is positive semi-definite (Wensing, Kim, Slotine, "Linear matrix inequalities for
//! physically consistent inertial parameter identification", IEEE RA-L 2018). For a body
//! with m > 0 that is equivalent to I_c ⪰ 0 and the triangle inequalities on its principal
//! moments (I_a ≤ I_b + I_c). Positive *definite* J (a body with volume) is the strict form.

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robotune/model/chain_description.hpp"

namespace robotune {

//! The inertia about the frame origin, I_O = I_c + m (cᵀc 1 − c cᵀ) (parallel axis theorem).
inline Eigen::Matrix3d inertia_about_origin(const RigidBodyInertia& b) {
  return b.inertia + b.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() - b.com * b.com.transpose());
}

//! The body `child`, placed at `parent_T_child` in the parent's frame, merged into `parent`:
//! masses add, the centre of mass is the mass-weighted mean, and both inertia tensors are
//! carried to the new centre of mass by the parallel axis theorem.
inline RigidBodyInertia merge_inertia(const RigidBodyInertia& parent, const RigidBodyInertia& child,
                                      const Eigen::Isometry3d& parent_T_child) {
  const Eigen::Matrix3d R = parent_T_child.linear();
  const Eigen::Vector3d c_child = parent_T_child * child.com;
  RigidBodyInertia out;
  out.mass = parent.mass + child.mass;
  if (out.mass > 0.0) {
    out.com = (parent.mass * parent.com + child.mass * c_child) / out.mass;
  } else {
    out.com = parent.com;
  }
  auto shift = [&](double m, const Eigen::Vector3d& c) {
    const Eigen::Vector3d d = c - out.com;
    return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  out.inertia = parent.inertia + shift(parent.mass, parent.com) + R * child.inertia * R.transpose() +
                shift(child.mass, c_child);
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose());
  return out;
}

//! The 4×4 pseudo-inertia J of a body (see the header comment).
inline Eigen::Matrix4d pseudo_inertia(const RigidBodyInertia& b) {
  const Eigen::Matrix3d I_O = inertia_about_origin(b);
  Eigen::Matrix4d J;
  J.topLeftCorner<3, 3>() = 0.5 * I_O.trace() * Eigen::Matrix3d::Identity() - I_O;
  J.topRightCorner<3, 1>() = b.mass * b.com;
  J.bottomLeftCorner<1, 3>() = b.mass * b.com.transpose();
  J(3, 3) = b.mass;
  return J;
}

//! What is wrong with a body's numbers, or "" when nothing: a negative or non-finite mass,
//! a non-symmetric or non-positive-semi-definite inertia tensor. Tolerances are relative to
//! the largest inertia component (1e-9) so that rounding in published tables passes.
std::string inertia_error(const RigidBodyInertia& b);

//! Why a body with valid numbers (inertia_error empty) is not a body with volume, or "":
//! a violated triangle inequality of the principal moments, or a pseudo-inertia that is not
//! positive definite (a point mass, a massless link with inertia, a flat or thin body).
std::string inertia_warning(const RigidBodyInertia& b);

}  // namespace robotune
