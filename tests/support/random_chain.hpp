#pragma once
// Random serial chains for identity tests: random joint types, axes, origins, link
// inertials (physically consistent) and motors (full rotor model or armature), fixed seed.

#include <random>

#include <Eigen/Geometry>

#include "robotune/model/chain_description.hpp"

namespace robotune {
namespace testing_support {

inline ChainDescription random_chain_description(int n, std::mt19937& rng, bool coulomb) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 1.0);
  ChainDescription d;
  d.source = "random chain (test)";
  d.gravity = Eigen::Vector3d(0.3, -0.2, -9.81);
  d.joints.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    JointDescription& j = d.joints[static_cast<std::size_t>(i)];
    j.name = "j" + std::to_string(i);
    j.child_link = "l" + std::to_string(i);
    j.type = (i % 3 == 2) ? JointType::kPrismatic : JointType::kRevolute;
    j.axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    j.origin_xyz = 0.4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    j.origin_rotation = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    j.link.mass = pos(rng) * 3.0;
    j.link.com = 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    // A box of random sides, randomly rotated: a physically consistent inertia.
    const Eigen::Vector3d s(pos(rng), pos(rng), pos(rng));
    const Eigen::Vector3d I = j.link.mass / 12.0 *
        Eigen::Vector3d(s(1) * s(1) + s(2) * s(2), s(0) * s(0) + s(2) * s(2), s(0) * s(0) + s(1) * s(1));
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    j.link.inertia = R * I.asDiagonal() * R.transpose();
    j.motor.gear_ratio = 1.0 + 50.0 * pos(rng);
    j.motor.rotor_inertia = 1e-4 * pos(rng);
    j.motor.rotor_mass = 0.5 * pos(rng);
    j.motor.armature_only = (i % 4 == 3);
    j.friction.viscous = 0.5 * pos(rng);
    j.friction.coulomb = coulomb ? 0.3 * pos(rng) : 0.0;
    if (coulomb && i % 2 == 1) j.friction.coulomb_negative = 0.5 * pos(rng);
    // Widths of the order of the tests' velocities, so that a width left out shows.
    if (coulomb) j.friction.coulomb_width = 0.3 + 0.4 * (i % 3);
  }
  d.tool = Eigen::Translation3d(0.1, 0.05, 0.2) * Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
  return d;
}

}  // namespace testing_support
}  // namespace robotune
