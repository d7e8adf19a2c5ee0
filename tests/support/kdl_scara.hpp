#pragma once
// The seed SCARA as an Orocos KDL chain: an independent oracle for the kinematics and the
// rigid-body dynamics (KDL models no rotors and no friction, so compare with Im = Fm = 0).
// Build KDL-facing code without -march=native (Debian's KDL crashed with it).

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/segment.hpp>

#include "robotune/model/scara.hpp"

namespace robotune::testing {

//! Chain base → fixed offset d0 → R(z) link 1 → R(z) link 2 → P(−z) quill → R(z) link 4.
//! KDL's solvers express a segment's inertia in its tip frame (ChainIdSolver_RNE applies it
//! to the tip-frame twist), so the link centres of mass sit at l_i − a_i from the tip.
inline KDL::Chain make_kdl_scara(const ScaraParameters& p, double payload) {
  using KDL::Frame;
  using KDL::Joint;
  using KDL::RigidBodyInertia;
  using KDL::RotationalInertia;
  using KDL::Segment;
  using KDL::Vector;
  KDL::Chain chain;
  chain.addSegment(Segment("base", Joint(Joint::None), Frame(Vector(0, 0, p.d0))));
  chain.addSegment(Segment("link1", Joint("j1", Joint::RotZ), Frame(Vector(p.a1, 0, 0)),
                           RigidBodyInertia(p.ml1, Vector(p.l1 - p.a1, 0, 0),
                                            RotationalInertia(p.Il1, p.Il1, p.Il1))));
  chain.addSegment(Segment("link2", Joint("j2", Joint::RotZ), Frame(Vector(p.a2, 0, 0)),
                           RigidBodyInertia(p.ml2, Vector(p.l2 - p.a2, 0, 0),
                                            RotationalInertia(p.Il2, p.Il2, p.Il2))));
  chain.addSegment(Segment("link3",
                           Joint("j3", Vector(0, 0, 0), Vector(0, 0, -1), Joint::TransAxis),
                           Frame::Identity(), RigidBodyInertia(p.ml3, Vector::Zero())));
  chain.addSegment(Segment("link4", Joint("j4", Joint::RotZ), Frame::Identity(),
                           RigidBodyInertia(p.ml4 + payload, Vector::Zero(),
                                            RotationalInertia(p.Il4, p.Il4, p.Il4))));
  return chain;
}

//! The seed parameters with rotor inertias and friction removed (what KDL can model).
inline ScaraParameters without_rotors(ScaraParameters p) {
  p.Im = {0, 0, 0, 0};
  p.Fm = {0, 0, 0, 0};
  return p;
}

}  // namespace robotune::testing
