//! DH tables in YAML → ChainDescription (format in robotune/robot/dh_loader.hpp).

#include "robotune/robot/dh_loader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "io/yaml_reader.hpp"
#include "robotune/error.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/model/rigid_body_inertia.hpp"

namespace robotune {
namespace {

Eigen::Isometry3d rot_x(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); }
Eigen::Isometry3d rot_z(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }
Eigen::Isometry3d trans(double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); }

Eigen::Vector3d vec3(const YamlReader& r, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!r.has(key)) return fallback;
  const std::vector<double> v = r.numbers(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

//! {xyz, rpy} → transform (URDF's fixed-axis roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r)).
Eigen::Isometry3d read_pose(const YamlReader& r) {
  r.require_map();
  r.check_keys({"xyz", "rpy"});
  const Eigen::Vector3d xyz = vec3(r, "xyz", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = vec3(r, "rpy", Eigen::Vector3d::Zero());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = xyz;
  T.linear() = (Eigen::AngleAxisd(rpy(2), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy(1), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy(0), Eigen::Vector3d::UnitX())).toRotationMatrix();
  return T;
}

//! Coulomb friction as one number (symmetric) or [positive, negative] magnitudes.
void read_coulomb(const YamlReader& r, const std::string& key, double scale, double* pos, double* neg) {
  if (!r.has(key)) return;
  const YAML::Node n = r.node()[key];
  std::vector<double> v = n.IsSequence() ? r.numbers(key, 2) : std::vector<double>{r.number(key)};
  if (v.size() == 1) v.push_back(v[0]);
  if (v[0] < 0.0) r.fail(key, "Coulomb friction for positive velocity must be >= 0");
  *pos += scale * v[0];
  *neg += scale * std::abs(v[1]);
}

}  // namespace

ChainDescription parse_dh(const std::string& text, const std::string& file) {
  return with_yaml_errors(file, [&] {
    const YamlReader root = YamlReader::parse(text, file);
    root.require_map();
    root.check_keys({"name", "convention", "gravity", "motors", "base", "tool", "links", "source"});
    ChainDescription d;
    d.source = file;
    const std::string convention = root.choice_or("convention", "", {"standard", "modified"});
    if (convention.empty()) root.fail("convention", "required: 'standard' or 'modified'");
    const bool modified = convention == "modified";
    const bool full_motors = root.choice_or("motors", "armature", {"armature", "full"}) == "full";
    d.gravity = vec3(root, "gravity", Eigen::Vector3d(0.0, 0.0, -9.81));
    if (!d.gravity.allFinite()) root.fail("gravity", "not finite");
    const Eigen::Isometry3d base = root.has("base") ? read_pose(root.child("base")) : Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d tool = root.has("tool") ? read_pose(root.child("tool")) : Eigen::Isometry3d::Identity();
    const std::vector<YamlReader> links = root.sequence("links");
    if (links.empty()) root.fail("links", "the table has no link");
    d.base_link = "base";

    // Standard DH: frame i's row is applied after joint i; the joint-i frame of the
    // description sits after Rz(θ_i) Tz(d_i), and Tx(a_i) Rx(α_i) carries on to the next
    // joint (or the tool). Modified DH: the row's Rx(α) Tx(a) precedes joint i.
    Eigen::Isometry3d pending = base;
    for (std::size_t i = 0; i < links.size(); ++i) {
      const YamlReader& L = links[i];
      L.require_map();
      L.check_keys({"name", "joint", "a", "alpha", "d", "theta", "limits", "mass", "com", "inertia", "motor", "friction"});
      JointDescription j;
      j.child_link = L.string_or("name", "link" + std::to_string(i + 1));
      j.name = "joint" + std::to_string(i + 1);
      const std::string type = L.choice_or("joint", "revolute", {"revolute", "continuous", "prismatic"});
      j.type = type == "prismatic" ? JointType::kPrismatic
               : type == "continuous" ? JointType::kContinuous : JointType::kRevolute;
      const double a = L.number_or("a", 0.0), alpha = L.number_or("alpha", 0.0);
      const double dd = L.number_or("d", 0.0), theta = L.number_or("theta", 0.0);
      for (const char* k : {"a", "alpha", "d", "theta"}) {
        if (L.has(k) && !std::isfinite(L.number(k))) L.fail(k, "not finite");
      }
      // Offset of the joint variable, then the fixed part of the row.
      const Eigen::Isometry3d offset = j.type == JointType::kPrismatic ? rot_z(theta) * trans(0, 0, dd)
                                                                       : trans(0, 0, dd) * rot_z(theta);
      const Eigen::Isometry3d row_after = trans(a, 0, 0) * rot_x(alpha);  // standard: after the joint
      Eigen::Isometry3d origin = modified ? pending * rot_x(alpha) * trans(a, 0, 0) * offset : pending * offset;
      j.origin_xyz = origin.translation();
      j.origin_rotation = Eigen::Quaterniond(origin.linear());
      j.axis = Eigen::Vector3d::UnitZ();
      // The link inertial is given in DH frame i; for standard DH that is the joint frame
      // followed by Tx(a) Rx(α).
      const Eigen::Isometry3d joint_T_link = modified ? Eigen::Isometry3d::Identity() : row_after;
      pending = modified ? Eigen::Isometry3d::Identity() : row_after;

      if (L.has("limits")) {
        const YamlReader lim = L.child("limits");
        lim.require_map();
        lim.check_keys({"lower", "upper", "velocity", "effort"});
        j.lower = lim.number_or("lower", j.lower);
        j.upper = lim.number_or("upper", j.upper);
        j.velocity_limit = lim.number_or("velocity", j.velocity_limit);
        j.effort_limit = lim.number_or("effort", j.effort_limit);
        if (!(j.lower <= j.upper)) lim.fail("upper", "upper limit below the lower limit " + std::to_string(j.lower));
        if (!(j.velocity_limit > 0.0)) lim.fail("velocity", "must be > 0");
        if (!(j.effort_limit > 0.0)) lim.fail("effort", "must be > 0");
      }

      RigidBodyInertia body;
      body.mass = L.number_or("mass", 0.0);
      if (!(body.mass >= 0.0) || !std::isfinite(body.mass)) L.fail("mass", "link '" + j.child_link + "': the mass must be finite and >= 0");
      body.com = vec3(L, "com", Eigen::Vector3d::Zero());
      if (!body.com.allFinite()) L.fail("com", "link '" + j.child_link + "': not finite");
      if (L.has("inertia")) {
        const std::vector<double> I = L.numbers("inertia", 6);
        body.inertia << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
      }
      const std::string bad = inertia_error(body);
      if (!bad.empty()) L.fail("inertia", "link '" + j.child_link + "': " + bad);
      const std::string odd = inertia_warning(body);
      if (!odd.empty()) {
        std::ostringstream w;
        w << file << ": link '" << j.child_link << "' (links[" << i << "]) is not a physical body: " << odd;
        d.warnings.push_back(w.str());
      }
      // Into the joint frame: c' = T c, I' = R I Rᵀ.
      j.link.mass = body.mass;
      j.link.com = joint_T_link * body.com;
      j.link.inertia = joint_T_link.linear() * body.inertia * joint_T_link.linear().transpose();

      j.motor.armature_only = !full_motors;
      double c_pos = 0.0, c_neg = 0.0;
      if (L.has("motor")) {
        const YamlReader m = L.child("motor");
        m.require_map();
        m.check_keys({"gear_ratio", "rotor_inertia", "rotor_mass", "viscous", "coulomb"});
        j.motor.gear_ratio = m.number_or("gear_ratio", 1.0);
        if (!std::isfinite(j.motor.gear_ratio) || j.motor.gear_ratio == 0.0) m.fail("gear_ratio", "must be finite and non-zero");
        j.motor.rotor_inertia = m.number_or("rotor_inertia", 0.0);
        m.require_min("rotor_inertia", j.motor.rotor_inertia, 0.0, false);
        j.motor.rotor_mass = m.number_or("rotor_mass", 0.0);
        m.require_min("rotor_mass", j.motor.rotor_mass, 0.0, false);
        const double kr = j.motor.gear_ratio;
        const double bm = m.number_or("viscous", 0.0);
        m.require_min("viscous", bm, 0.0, false);
        j.friction.viscous += kr * kr * bm;
        read_coulomb(m, "coulomb", std::abs(kr), &c_pos, &c_neg);
      }
      if (L.has("friction")) {
        const YamlReader f = L.child("friction");
        f.require_map();
        f.check_keys({"viscous", "coulomb", "coulomb_width"});
        const double fv = f.number_or("viscous", 0.0);
        f.require_min("viscous", fv, 0.0, false);
        j.friction.viscous += fv;
        read_coulomb(f, "coulomb", 1.0, &c_pos, &c_neg);
        j.friction.coulomb_width = f.number_or("coulomb_width", kCoulombWidth);
        f.require_min("coulomb_width", j.friction.coulomb_width, 0.0, true);
      }
      j.friction.coulomb = c_pos;
      j.friction.coulomb_negative = c_neg;
      d.joints.push_back(j);
    }
    d.tip_link = d.joints.back().child_link;
    d.tool = pending * tool;
    return d;
  });
}

ChainDescription load_dh_file(const std::string& path) {
  return parse_dh(read_input_file(path, "DH file"), path);
}

}  // namespace robotune
