#pragma once
//! Denavit–Hartenberg tables in YAML → `ChainDescription`.
//!
//! File format (SI units; angles may be written as expressions of `pi`, e.g. `-pi/2`):
//!
//!   name: puma560                     # optional
//!   convention: standard | modified   # standard: T_i = Rz(θ) Tz(d) Tx(a) Rx(α) (Spong, Corke);
//!                                     # modified: T_i = Rx(α) Tx(a) Rz(θ) Tz(d) (Craig)
//!   gravity: [0, 0, -9.81]            # in the base frame [m/s²]; default −9.81 z
//!   motors: armature | full           # default armature (k_r² I_m on B's diagonal only)
//!   base: {xyz: [..], rpy: [..]}      # optional base transform (roll-pitch-yaw, rad)
//!   tool: {xyz: [..], rpy: [..]}      # optional tool frame in the last DH frame
//!   links:
//!     - name: link1                   # optional
//!       joint: revolute | continuous | prismatic
//!       a: 0.0     alpha: pi/2   d: 0.0   theta: 0.0   # θ (revolute) or d (prismatic) is
//!                                                        # the offset added to q
//!       limits: {lower: .., upper: .., velocity: .., effort: ..}   # optional
//!       mass: 17.4                    # [kg]
//!       com: [x, y, z]                # centre of mass in DH link frame i [m]
//!       inertia: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]   # about the com, frame-i axes [kg m²]
//!       motor: {gear_ratio: .., rotor_inertia: .., rotor_mass: ..,
//!               viscous: .., coulomb: c | [c_pos, c_neg]}   # motor-side friction
//!       friction: {viscous: .., coulomb: c | [c_pos, c_neg],  # joint-side friction
//!                  coulomb_width: w}  # [rad/s] or [m/s], > 0 (default 1e-3)
//!
//! Motor-side friction is referred to the joint as F_v = k_r² B_m and F_c = |k_r| T_c
//! (Corke's Robotics Toolbox convention; for the SCARA of the seed, F = kr² Fm); joint-side
//! friction adds to it. A negative c_neg is read as its magnitude. The Coulomb friction's
//! sign is tanh(q̇/w) with w the joint's `coulomb_width` (joint velocity, for the motor's
//! Coulomb friction too).
//!
//! Errors (robotune::Error) name the file, the line and column, the key, the value and
//! what is wrong; links that are numbers but not bodies (a violated triangle inequality, a
//! pseudo-inertia that is not positive definite) load with a warning naming them in
//! `ChainDescription::warnings`.

#include <string>

#include "robotune/model/chain_description.hpp"

namespace robotune {

//! Reads a DH table from a file.
ChainDescription load_dh_file(const std::string& path);
//! Parses a DH table from text; `file` names it in messages.
ChainDescription parse_dh(const std::string& text, const std::string& file);

}  // namespace robotune
