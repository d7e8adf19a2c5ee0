#pragma once
//! A serial chain as plain data: what a robot loader (URDF, DH table) produces and what
//! `SerialChain` is built from. No algorithm lives here; every quantity is in SI units and
//! expressed in the frame named in its comment.
//!
//! Frames: joint i moves frame i relative to frame i-1. `origin_*` places joint i's frame,
//! at zero joint position, in frame i-1 (URDF's `<joint><origin>`; a DH row is converted to
//! it by the DH loader). The joint then rotates about, or translates along, `axis` (a unit
//! vector in frame i). Link i's inertial is rigidly attached to frame i. Fixed joints are
//! already merged into their parent link by the loader, so every joint here moves.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robotune {

//! How a joint moves.
enum class JointType { kRevolute, kContinuous, kPrismatic };

//! Mass properties of one rigid body.
struct RigidBodyInertia {
  double mass = 0.0;                                       //!< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           //!< centre of mass in the link frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       //!< about the centre of mass, link-frame axes [kg m²]
};

//! The motor that drives a joint, modelled as a rotor mounted on the previous link
//! (spec §1 and §4): rotor angle = gear_ratio · joint angle.
struct MotorDescription {
  double gear_ratio = 1.0;       //!< k_r, rotor turns per joint turn [-]
  double rotor_inertia = 0.0;    //!< I_m about the rotor axis [kg m²]
  double rotor_mass = 0.0;       //!< m_m, carried by the previous link [kg]
  //! true: only k_r² I_m is added on the diagonal of B (most libraries' "armature");
  //! false: the full rotor model with its coupling terms (spec §4).
  bool armature_only = true;
};

//! Default width w of the smoothed Coulomb sign tanh(q̇/w) [rad/s or m/s]: sharp, yet
//! smooth enough for gradients.
inline constexpr double kCoulombWidth = 1e-3;

//! Joint friction: τ_f = F_v q̇ + ½(F_c+ + F_c−) t + ½(F_c+ − F_c−) t², t = tanh(q̇/w): F_c+
//! for q̇ ≫ w, −F_c− for q̇ ≪ −w, 0 at rest (a torque offset is the identification's, not
//! the joint's: identification.friction coulomb or offset).
struct FrictionDescription {
  double viscous = 0.0;   //!< F_v [N m s/rad] or [N s/m]
  double coulomb = 0.0;   //!< F_c [N m] or [N] (for q̇ > 0 when coulomb_negative is set)
  //! Added for issue 12: the magnitude of the Coulomb friction for q̇ < 0 when it differs
  //! from `coulomb` (Corke's Puma 560 set); NaN: the same as `coulomb`.
  double coulomb_negative = std::numeric_limits<double>::quiet_NaN();
  //! The width w of the sign tanh(q̇/w) [rad/s or m/s], > 0: the velocity over which the
  //! Coulomb friction builds up. A friction measured as a sigmoid of slope φ2 [s/rad]
  //! (Gaz et al. 2019) has w = 2/φ2.
  double coulomb_width = kCoulombWidth;
};

//! One moving joint and the link it carries.
struct JointDescription {
  std::string name;                                               //!< joint name in the source file
  std::string child_link;                                         //!< name of the link it moves
  JointType type = JointType::kRevolute;
  Eigen::Vector3d origin_xyz = Eigen::Vector3d::Zero();           //!< [m], in frame i-1
  Eigen::Quaterniond origin_rotation = Eigen::Quaterniond::Identity();  //!< frame i-1 → frame i
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                //!< unit, in frame i
  double lower = -std::numeric_limits<double>::infinity();        //!< position limit [rad] or [m]
  double upper = std::numeric_limits<double>::infinity();
  double velocity_limit = std::numeric_limits<double>::infinity();  //!< [rad/s] or [m/s]
  double effort_limit = std::numeric_limits<double>::infinity();    //!< [N m] or [N]
  RigidBodyInertia link;                                          //!< the child link, fixed children merged
  MotorDescription motor;
  FrictionDescription friction;
};

//! A chain from a base link to a tip link.
struct ChainDescription {
  std::string source;                 //!< the file it was read from (for messages)
  std::string base_link;
  std::string tip_link;
  std::vector<JointDescription> joints;
  //! The tool frame in the tip link's frame (fixed joints after the last moving joint).
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  //!< in the base frame [m/s²]
  std::vector<std::string> warnings;  //!< loadable but suspect data (e.g. a triangle inequality)
};

}  // namespace robotune
