#pragma once
// The robots/ DH files carry no drives. These are of the order of a UR5's harmonic drives
// (gear 100, rotor 1e-5 kg m² → 0.1 kg m² armature; viscous 3 N m s/rad, Coulomb 4 N m for
// q̇ > 0 on the big joints, the first three), so that identification sees rotor and friction
// parameters too. A test that wants other friction sets it on the result.

#include <string>

#include "robotune/model/chain_description.hpp"
#include "robotune/robot/dh_loader.hpp"

namespace robotune::testing {

inline std::string robot_path(const std::string& name) {
  return std::string(ROBOTUNE_SOURCE_DIR) + "/robots/" + name;
}

inline ChainDescription with_drives(ChainDescription d) {
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    JointDescription& j = d.joints[i];
    const bool big = i < 3;
    j.motor.gear_ratio = 100.0;
    j.motor.rotor_inertia = big ? 1e-5 : 2e-6;
    j.friction.viscous = big ? 3.0 : 0.8;
    j.friction.coulomb = big ? 4.0 : 1.0;
  }
  return d;
}

//! A robots/ DH file with the drives above.
inline ChainDescription dh_with_drives(const std::string& file) { return with_drives(load_dh_file(robot_path(file))); }

}  // namespace robotune::testing
