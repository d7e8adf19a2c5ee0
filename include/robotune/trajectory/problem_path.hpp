#pragma once
//! The paths a problem's trajectory section describes, validated at the boundary: errors
//! name the file, line and waypoint, and every waypoint is checked through the inverse
//! kinematics against the workspace and the joint limits.

#include "robotune/model/scara.hpp"
#include "robotune/problem/problem.hpp"
#include "robotune/trajectory/via_point_path.hpp"

namespace robotune {

//! The operational-space path [px, py, pz, φ] of an operational trajectory section
//! (φ held from the previous waypoint where it is absent, 0 at the first).
ViaPointPath<4> operational_path(const Problem& problem, const ScaraModel<double>& model);

//! The joint-space path of a joint trajectory section.
ViaPointPath<4> joint_path(const Problem& problem);

}  // namespace robotune
