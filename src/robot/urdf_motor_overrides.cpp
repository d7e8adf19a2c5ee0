// Motor and friction data applied to a loaded chain (see robotune/robot/motor_overrides.hpp).

#include <cmath>
#include <limits>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/robot/motor_overrides.hpp"

namespace robotune {
namespace {

void check(const std::string& origin, const std::string& joint, const char* key,
           const std::optional<double>& v, bool nonzero) {
  if (!v) return;
  const bool ok = std::isfinite(*v) && (nonzero ? *v != 0.0 : *v >= 0.0);
  if (!ok) {
    std::ostringstream s;
    s << origin << ": joint '" << joint << "': " << key << " = " << *v
      << (nonzero ? " (limit: finite and non-zero)" : " (limit: finite and >= 0)");
    throw Error(s.str());
  }
}

}  // namespace

void apply_drive_overrides(ChainDescription& chain, const std::vector<JointDriveOverride>& overrides,
                           const std::string& origin) {
  for (const JointDriveOverride& o : overrides) {
    JointDescription* joint = nullptr;
    for (auto& j : chain.joints)
      if (j.name == o.joint) joint = &j;
    if (!joint) {
      std::string names;
      for (const auto& j : chain.joints) names += (names.empty() ? "" : ", ") + j.name;
      throw Error(origin + ": joint '" + o.joint + "' is not a moving joint of " + chain.source +
                  " (its joints: " + names + ")");
    }
    check(origin, o.joint, "gear_ratio", o.gear_ratio, true);
    check(origin, o.joint, "rotor_inertia", o.rotor_inertia, false);
    check(origin, o.joint, "rotor_mass", o.rotor_mass, false);
    check(origin, o.joint, "viscous", o.viscous, false);
    check(origin, o.joint, "coulomb", o.coulomb, false);
    if (o.gear_ratio) joint->motor.gear_ratio = *o.gear_ratio;
    if (o.rotor_inertia) joint->motor.rotor_inertia = *o.rotor_inertia;
    if (o.rotor_mass) joint->motor.rotor_mass = *o.rotor_mass;
    if (o.armature_only) joint->motor.armature_only = *o.armature_only;
    if (o.viscous) joint->friction.viscous = *o.viscous;
    if (o.coulomb) {  // symmetric: replaces an asymmetric pair too
      joint->friction.coulomb = *o.coulomb;
      joint->friction.coulomb_negative = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

void strip_motors_and_friction(ChainDescription& chain) {
  for (auto& j : chain.joints) {
    j.motor = MotorDescription{};
    j.friction = FrictionDescription{};
  }
}

}  // namespace robotune
