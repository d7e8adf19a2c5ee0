// Inertial operations of the robot loaders (see robotune/robot/rigid_body.hpp).

#include <sstream>

#include <Eigen/Eigenvalues>

#include "robotune/robot/rigid_body.hpp"

namespace robotune {
namespace {

//! I + m (|d|² 1 − d dᵀ): an inertia about the centre of mass moved to a point at −d.
Eigen::Matrix3d shifted(const Eigen::Matrix3d& I, double m, const Eigen::Vector3d& d) {
  return I + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace

RigidBodyInertia merge_bodies(const RigidBodyInertia& a, const RigidBodyInertia& b,
                              const Eigen::Isometry3d& T_AB) {
  const Eigen::Matrix3d R = T_AB.linear();
  const Eigen::Vector3d cb = T_AB * b.com;
  const Eigen::Matrix3d Ib = R * b.inertia * R.transpose();
  RigidBodyInertia out;
  out.mass = a.mass + b.mass;
  if (out.mass > 0.0) {
    out.com = (a.mass * a.com + b.mass * cb) / out.mass;
  } else {
    out.com = a.com;
  }
  out.inertia = shifted(a.inertia, a.mass, a.com - out.com) + shifted(Ib, b.mass, cb - out.com);
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose()).eval();
  return out;
}

std::string physical_consistency_problem(const RigidBodyInertia& body) {
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(body.inertia).eigenvalues();
  const double scale = p.cwiseAbs().maxCoeff();
  std::ostringstream why;
  why.precision(6);
  if (body.mass <= 0.0) {
    if (scale > 0.0) why << "zero mass with a non-zero inertia (largest principal moment "
                         << scale << " kg m^2): not a physical body";
    return why.str();
  }
  // Triangle inequality on the principal moments (sorted ascending): p0 + p1 >= p2.
  const double tol = 1e-12 * scale;
  if (p(0) + p(1) < p(2) - tol) {
    why << "principal moments " << p(0) << ", " << p(1) << ", " << p(2)
        << " kg m^2 break the triangle inequality (" << p(0) << " + " << p(1) << " < " << p(2)
        << "): not a physical body";
    return why.str();
  }
  // Pseudo-inertia about the link origin: Ī = I_c + m (cᵀc 1 − c cᵀ), h = m c.
  const Eigen::Matrix3d Ibar = shifted(body.inertia, body.mass, body.com);
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  J.topLeftCorner<3, 3>() = 0.5 * Ibar.trace() * Eigen::Matrix3d::Identity() - Ibar;
  J.topRightCorner<3, 1>() = body.mass * body.com;
  J.bottomLeftCorner<1, 3>() = body.mass * body.com.transpose();
  J(3, 3) = body.mass;
  const double jmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(J).eigenvalues().minCoeff();
  if (jmin <= 0.0) {
    why << "pseudo-inertia not positive definite (smallest eigenvalue " << jmin
        << "): not a physical body";
  }
  return why.str();
}

}  // namespace robotune
