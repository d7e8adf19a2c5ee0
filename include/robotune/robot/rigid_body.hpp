#pragma once
//! Operations on rigid-body inertials used by the robot loaders.

#include <string>

#include <Eigen/Geometry>

#include "robotune/model/chain_description.hpp"

namespace robotune {

//! The union of body `a` (in frame A) and body `b` (in frame B, B placed at `T_AB` in A),
//! in frame A: m = m_a + m_b, c = (m_a c_a + m_b T_AB c_b) / m, and each inertia carried to
//! c by the parallel-axis theorem I + m (|d|² 1 − d dᵀ). Massless bodies keep their inertia
//! (rotated) and add no first moment.
RigidBodyInertia merge_bodies(const RigidBodyInertia& a, const RigidBodyInertia& b,
                              const Eigen::Isometry3d& T_AB);

//! Empty when the inertial is a physical body; else what is wrong with it as a body:
//! a zero mass with a non-zero inertia, principal moments that break the triangle
//! inequality, or a pseudo-inertia J = [[½tr(Ī)1 − Ī, h], [hᵀ, m]] that is not positive
//! definite (Wensing, Kim, Slotine 2017). A massless, inertia-free link (a frame) is fine.
std::string physical_consistency_problem(const RigidBodyInertia& body);

}  // namespace robotune
