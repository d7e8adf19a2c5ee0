#pragma once
// DART reading a URDF (dart::utils::DartLoader, fixed base): the second peer of the chain
// benchmarks. DART's API is stateful: a state is set on the skeleton, then an algorithm
// runs on it; the setters are part of each timed call, as in any use of DART.

#include <iostream>
#include <stdexcept>
#include <string>

#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>
#include <urdf_parser/urdf_parser.h>

namespace robotune::bench {

inline dart::dynamics::SkeletonPtr dart_skeleton_from_urdf(const std::string& path) {
  dart::utils::DartLoader::Options options;
  options.mDefaultRootJointType = dart::utils::DartLoader::RootJointType::FIXED;
  dart::utils::DartLoader loader(options);
  dart::dynamics::SkeletonPtr skel = loader.parseSkeleton("file://" + path);
  if (!skel) throw std::runtime_error("DART could not read " + path);
  // DART gives a link without <inertial> a mass of 1 kg and a unit inertia; URDF (and KDL,
  // and robotune) read it as massless. Make those links massless in DART too.
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) throw std::runtime_error("urdfdom could not read " + path);
  // DART warns about each zero mass and moment on std::cerr; those are intended here.
  std::streambuf* const cerr_buffer = std::cerr.rdbuf(nullptr);
  for (const auto& kv : model->links_) {
    if (kv.second->inertial) continue;
    if (dart::dynamics::BodyNode* body = skel->getBodyNode(kv.first))
      body->setInertia(dart::dynamics::Inertia(0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()));
  }
  std::cerr.rdbuf(cerr_buffer);
  skel->setGravity(Eigen::Vector3d(0.0, 0.0, -9.81));
  return skel;
}

//! τ = M q̈ + h(q, q̇) through Skeleton::computeInverseDynamics (gravity on, no damping).
inline Eigen::VectorXd dart_inverse_dynamics(dart::dynamics::Skeleton& s, const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  s.setPositions(q);
  s.setVelocities(qd);
  s.setAccelerations(qdd);
  s.computeInverseDynamics(false, false, false);
  return s.getForces();
}

inline const Eigen::MatrixXd& dart_mass_matrix(dart::dynamics::Skeleton& s, const Eigen::VectorXd& q) {
  s.setPositions(q);
  return s.getMassMatrix();
}

//! q̈ from τ through Skeleton::computeForwardDynamics (articulated-body algorithm).
inline const Eigen::VectorXd dart_forward_dynamics(dart::dynamics::Skeleton& s, const Eigen::VectorXd& q,
                                                   const Eigen::VectorXd& qd, const Eigen::VectorXd& tau) {
  s.setPositions(q);
  s.setVelocities(qd);
  s.setForces(tau);
  s.computeForwardDynamics();
  return s.getAccelerations();
}

}  // namespace robotune::bench
