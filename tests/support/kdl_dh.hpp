#pragma once
// Orocos KDL built from a DH table itself (issue 12, item 7: "for a DH file, a KDL chain built
// from the same DH table"): the oracle of the DH loader. The YAML is read here with yaml-cpp
// and a small expression reader of its own, and the frames and inertias are KDL's
// (KDL::Frame::DH, KDL::Frame::DH_Craig1989, KDL::RigidBodyInertia and KDL's frame
// transform of an inertia), so that nothing of robotune's DH loader takes part.
//
// KDL's conventions that the construction minds:
//  - a segment is (joint at its root) then f_tip; the joint turns about / slides along the
//    segment's root z (Joint::RotZ, Joint::TransZ), so segment pose(q) = Rz(q) · f_tip.
//  - a segment's RigidBodyInertia is expressed in the segment's tip frame, about its origin
//    (the constructor takes the mass, the centre of mass and the inertia about the centre of
//    mass in that frame's axes).
// Standard DH (T_i = Rz(θ_i + q_i) Tz(d_i) Tx(a_i) Rx(α_i)): segment i = RotZ then
// Frame::DH(a_i, α_i, d_i, θ_i); its tip frame is DH frame i, where the table gives link
// i's inertial, so the inertia goes in as written. Prismatic: TransZ, Tz(q) commutes with
// Rz(θ).
// Modified DH (T_i = Rx(α_i) Tx(a_i) Rz(θ_i + q_i) Tz(d_i)): the row's fixed part comes
// before joint i, which KDL's segment cannot hold, so segment 0 is fixed with f_tip = row 1,
// and segment i is joint i followed by row i+1 (the tool after the last joint). Link i's
// inertial is given in frame i, the root of segment i's f_tip, so it is carried into the
// tip frame with KDL's transform, I_tip = f_tip⁻¹ · I_i.
// `base` becomes a fixed first segment and `tool` a fixed last segment (standard) or the
// last f_tip (modified). Motors and friction are left out: KDL models neither.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <yaml-cpp/yaml.h>

namespace robotune::test {

//! A number or an expression of numbers and `pi` with + - * / and parentheses, as the DH
//! files write angles (`-pi/2`, `-160*pi/180`, `2*pi`).
class DhExpression {
 public:
  static double eval(const std::string& text) {
    DhExpression e(text);
    const double v = e.sum();
    e.skip();
    if (e.i_ != e.s_.size()) throw std::runtime_error("kdl_dh: cannot read the number '" + text + "'");
    return v;
  }

 private:
  explicit DhExpression(const std::string& s) : s_(s) {}
  void skip() {
    while (i_ < s_.size() && s_[i_] == ' ') ++i_;
  }
  double sum() {
    double v = product();
    for (skip(); i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-'); skip()) {
      const char op = s_[i_++];
      const double r = product();
      v = op == '+' ? v + r : v - r;
    }
    return v;
  }
  double product() {
    double v = unary();
    for (skip(); i_ < s_.size() && (s_[i_] == '*' || s_[i_] == '/'); skip()) {
      const char op = s_[i_++];
      const double r = unary();
      v = op == '*' ? v * r : v / r;
    }
    return v;
  }
  double unary() {
    skip();
    if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) {
      const bool neg = s_[i_++] == '-';
      const double v = unary();
      return neg ? -v : v;
    }
    if (i_ < s_.size() && s_[i_] == '(') {
      ++i_;
      const double v = sum();
      skip();
      if (i_ >= s_.size() || s_[i_] != ')') throw std::runtime_error("kdl_dh: missing ')' in '" + s_ + "'");
      ++i_;
      return v;
    }
    if (s_.compare(i_, 2, "pi") == 0) {
      i_ += 2;
      return 3.14159265358979323846;
    }
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) throw std::runtime_error("kdl_dh: cannot read the number '" + s_ + "'");
    i_ += static_cast<std::size_t>(end - begin);
    return v;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

//! The KDL chain of a DH table and the table's gravity.
struct KdlDhChain {
  KDL::Chain chain;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
};

namespace kdl_dh_detail {

inline double num(const YAML::Node& map, const char* key, double fallback = 0.0) {
  const YAML::Node n = map[key];
  return n && !n.IsNull() ? DhExpression::eval(n.as<std::string>()) : fallback;
}

inline std::vector<double> nums(const YAML::Node& map, const char* key, std::size_t size) {
  std::vector<double> v(size, 0.0);
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) return v;
  if (!n.IsSequence() || n.size() != size)
    throw std::runtime_error(std::string("kdl_dh: '") + key + "' must hold " + std::to_string(size) + " numbers");
  for (std::size_t i = 0; i < size; ++i) v[i] = DhExpression::eval(n[i].as<std::string>());
  return v;
}

//! {xyz, rpy} with KDL's roll-pitch-yaw (about the fixed x, then y, then z: URDF's).
inline KDL::Frame pose(const YAML::Node& map, const char* key) {
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) return KDL::Frame::Identity();
  const auto xyz = nums(n, "xyz", 3), rpy = nums(n, "rpy", 3);
  return KDL::Frame(KDL::Rotation::RPY(rpy[0], rpy[1], rpy[2]), KDL::Vector(xyz[0], xyz[1], xyz[2]));
}

}  // namespace kdl_dh_detail

//! The KDL chain of the DH table in `text` (a robots/*.yaml file's contents).
inline KdlDhChain kdl_chain_from_dh_text(const std::string& text) {
  using namespace kdl_dh_detail;
  const YAML::Node root = YAML::Load(text);
  const std::string convention = root["convention"].as<std::string>();
  if (convention != "standard" && convention != "modified")
    throw std::runtime_error("kdl_dh: convention must be standard or modified");
  const bool modified = convention == "modified";
  KdlDhChain out;
  if (root["gravity"]) {
    const auto g = nums(root, "gravity", 3);
    out.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  const KDL::Frame base = pose(root, "base"), tool = pose(root, "tool");
  const YAML::Node links = root["links"];

  struct Row {
    KDL::Joint joint;
    KDL::Frame dh;  // Frame::DH or Frame::DH_Craig1989 of the row
    KDL::RigidBodyInertia inertia;  // in DH frame i, about its origin
  };
  std::vector<Row> rows;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const YAML::Node L = links[i];
    const std::string type = L["joint"] ? L["joint"].as<std::string>() : "revolute";
    const std::string name = "joint" + std::to_string(i + 1);
    const KDL::Joint joint = type == "prismatic" ? KDL::Joint(name, KDL::Joint::TransZ)
                                                 : KDL::Joint(name, KDL::Joint::RotZ);
    const double a = num(L, "a"), alpha = num(L, "alpha"), d = num(L, "d"), theta = num(L, "theta");
    const auto c = nums(L, "com", 3);
    const auto I = nums(L, "inertia", 6);  // Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the com
    rows.push_back({joint,
                    modified ? KDL::Frame::DH_Craig1989(a, alpha, d, theta) : KDL::Frame::DH(a, alpha, d, theta),
                    KDL::RigidBodyInertia(num(L, "mass"), KDL::Vector(c[0], c[1], c[2]),
                                          KDL::RotationalInertia(I[0], I[1], I[2], I[3], I[4], I[5]))});
  }
  if (rows.empty()) throw std::runtime_error("kdl_dh: no links");

  KDL::Chain& chain = out.chain;
  if (!modified) {
    chain.addSegment(KDL::Segment("base", KDL::Joint("base_fixed", KDL::Joint::Fixed), base));
    for (std::size_t i = 0; i < rows.size(); ++i)
      chain.addSegment(KDL::Segment("link" + std::to_string(i + 1), rows[i].joint, rows[i].dh, rows[i].inertia));
    chain.addSegment(KDL::Segment("tool", KDL::Joint("tool_fixed", KDL::Joint::Fixed), tool));
  } else {
    chain.addSegment(KDL::Segment("base", KDL::Joint("base_fixed", KDL::Joint::Fixed), base * rows[0].dh));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const KDL::Frame f_tip = i + 1 < rows.size() ? rows[i + 1].dh : tool;
      chain.addSegment(KDL::Segment("link" + std::to_string(i + 1), rows[i].joint, f_tip,
                                    f_tip.Inverse() * rows[i].inertia));
    }
  }
  return out;
}

//! The KDL chain of the DH file at `path`.
inline KdlDhChain kdl_chain_from_dh_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("kdl_dh: cannot open " + path);
  std::stringstream s;
  s << in.rdbuf();
  return kdl_chain_from_dh_text(s.str());
}

}  // namespace robotune::test
