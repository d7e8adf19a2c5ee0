// Motor and friction data applied to a loaded chain (see robotune/robot/motor_overrides.hpp).

#include <cmath>
#include <limits>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/robot/motor_overrides.hpp"

namespace robotune {
namespace {

enum class Bound { kNonZero, kNonNegative, kPositive };

void check(const std::string& origin, const std::string& joint, const char* key,
           const std::optional<double>& v, Bound bound) {
  if (!v) return;
  const bool ok = std::isfinite(*v) && (bound == Bound::kNonZero       ? *v != 0.0
                                        : bound == Bound::kNonNegative ? *v >= 0.0
                                                                       : *v > 0.0);
  if (!ok) {
    std::ostringstream s;
    s << origin << ": joint '" << joint << "': " << key << " = " << *v << " (limit: finite and "
      << (bound == Bound::kNonZero ? "non-zero)" : bound == Bound::kNonNegative ? ">= 0)" : "> 0)");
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
    check(origin, o.joint, "gear_ratio", o.gear_ratio, Bound::kNonZero);
    check(origin, o.joint, "rotor_inertia", o.rotor_inertia, Bound::kNonNegative);
    check(origin, o.joint, "rotor_mass", o.rotor_mass, Bound::kNonNegative);
    check(origin, o.joint, "viscous", o.viscous, Bound::kNonNegative);
    check(origin, o.joint, "coulomb", o.coulomb, Bound::kNonNegative);
    check(origin, o.joint, "coulomb for qd < 0", o.coulomb_negative, Bound::kNonNegative);
    check(origin, o.joint, "coulomb_width", o.coulomb_width, Bound::kPositive);
    if (o.coulomb_negative && !o.coulomb)
      throw Error(origin + ": joint '" + o.joint + "': a Coulomb friction for qd < 0 without one for qd > 0");
    if (o.gear_ratio) joint->motor.gear_ratio = *o.gear_ratio;
    if (o.rotor_inertia) joint->motor.rotor_inertia = *o.rotor_inertia;
    if (o.rotor_mass) joint->motor.rotor_mass = *o.rotor_mass;
    if (o.armature_only) joint->motor.armature_only = *o.armature_only;
    if (o.viscous) joint->friction.viscous = *o.viscous;
    if (o.coulomb) {  // symmetric unless a pair is given: replaces an asymmetric pair too
      joint->friction.coulomb = *o.coulomb;
      joint->friction.coulomb_negative =
          o.coulomb_negative ? *o.coulomb_negative : std::numeric_limits<double>::quiet_NaN();
    }
    if (o.coulomb_width) joint->friction.coulomb_width = *o.coulomb_width;
  }
}

void strip_motors_and_friction(ChainDescription& chain) {
  for (auto& j : chain.joints) {
    j.motor = MotorDescription{};
    j.friction = FrictionDescription{};
  }
}

}  // namespace robotune
