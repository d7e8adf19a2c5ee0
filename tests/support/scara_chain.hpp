#pragma once
// The seed SCARA (spec scara-seed.md §1–2) written as a ChainDescription by hand, from the
// same physical parameters as ScaraModel: joints 1, 2, 4 about +z, joint 3 along −z (it
// moves the end effector down), link centres of mass at l1, l2 along the links, link 3 and
// the payload on the joint-4 axis, full rotor model (rotor i on link i−1), F_v = kr² Fm.

#include "robotune/model/chain_description.hpp"
#include "robotune/model/scara.hpp"

namespace robotune {
namespace testing_support {

inline ChainDescription scara_chain_description(const ScaraParameters& p, double payload) {
  ChainDescription d;
  d.source = "scara (test)";
  d.gravity = Eigen::Vector3d(0, 0, -p.g0);
  d.joints.resize(4);
  const double Il[4] = {p.Il1, p.Il2, 0.0, p.Il4};
  const double ml[4] = {p.ml1, p.ml2, p.ml3, p.ml4 + payload};
  const double lc[4] = {p.l1, p.l2, 0.0, 0.0};
  const Eigen::Vector3d origin[4] = {{0, 0, p.d0}, {p.a1, 0, 0}, {p.a2, 0, 0}, {0, 0, 0}};
  for (int i = 0; i < 4; ++i) {
    JointDescription& j = d.joints[i];
    j.name = "joint" + std::to_string(i + 1);
    j.child_link = "link" + std::to_string(i + 1);
    j.type = i == 2 ? JointType::kPrismatic : JointType::kRevolute;
    j.axis = i == 2 ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(0, 0, 1);
    j.origin_xyz = origin[i];
    j.link.mass = ml[i];
    j.link.com = Eigen::Vector3d(lc[i], 0, 0);
    // Only the vertical moment matters for a planar SCARA; the others make a thin disc.
    j.link.inertia = Eigen::Vector3d(0.5 * Il[i], 0.5 * Il[i], Il[i]).asDiagonal();
    j.motor.gear_ratio = p.kr[i];
    j.motor.rotor_inertia = p.Im[i];
    j.motor.armature_only = false;
    j.friction.viscous = p.kr[i] * p.kr[i] * p.Fm[i];
  }
  return d;
}

}  // namespace testing_support
}  // namespace robotune
