#pragma once
//! Motor and friction data for a loaded chain, by joint name: what a problem file adds to a
//! URDF (which has no motors) or overrides in it (its `<dynamics damping friction>`).

#include <optional>
#include <string>
#include <vector>

#include "robotune/model/chain_description.hpp"

namespace robotune {

//! Drive data of one joint; each value left empty keeps the loaded one.
struct JointDriveOverride {
  std::string joint;                      //!< joint name in the robot file
  std::optional<double> gear_ratio;       //!< k_r [-], non-zero
  std::optional<double> rotor_inertia;    //!< I_m [kg m²], >= 0
  std::optional<double> rotor_mass;       //!< m_m [kg], >= 0
  std::optional<bool> armature_only;      //!< see MotorDescription
  std::optional<double> viscous;          //!< F_v [N m s/rad] or [N s/m], >= 0
  std::optional<double> coulomb;          //!< F_c [N m] or [N], >= 0 (for q̇ > 0 with coulomb_negative)
  std::optional<double> coulomb_negative; //!< F_c for q̇ < 0 (an asymmetric pair), >= 0
  std::optional<double> coulomb_width;    //!< w of the sign tanh(q̇/w) [rad/s] or [m/s], > 0
};

//! Applies `overrides` to `chain`; an Error names `origin` (the problem file), the joint and
//! the value when a joint is unknown or a value is out of range.
void apply_drive_overrides(ChainDescription& chain, const std::vector<JointDriveOverride>& overrides,
                           const std::string& origin);

//! Sets every motor to the identity (k_r = 1, no rotor) and every friction to zero: the
//! chain that KDL and DART model, for comparisons.
void strip_motors_and_friction(ChainDescription& chain);

}  // namespace robotune
