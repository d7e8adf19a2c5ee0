// The checks of a body's mass properties (rigid_body_inertia.hpp), out of line: the
// eigen-solvers they use cost seconds of compile time in every unit that includes the header.

#include "robotune/model/rigid_body_inertia.hpp"

#include <Eigen/Eigenvalues>

namespace robotune {

std::string inertia_error(const RigidBodyInertia& b) {
  if (!(b.mass >= 0.0) || !std::isfinite(b.mass)) return "mass " + std::to_string(b.mass) + " kg is negative or not finite";
  if (!b.com.allFinite()) return "centre of mass is not finite";
  if (!b.inertia.allFinite()) return "inertia tensor is not finite";
  const double scale = std::max(1.0, b.inertia.cwiseAbs().maxCoeff());
  if ((b.inertia - b.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return "inertia tensor is not symmetric";
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia).eigenvalues()(0);
  if (lmin < -1e-9 * scale) return "inertia tensor is not positive semi-definite (smallest eigenvalue " + std::to_string(lmin) + " kg m^2)";
  return "";
}

std::string inertia_warning(const RigidBodyInertia& b) {
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia).eigenvalues();
  const double scale = std::max(1e-12, p.cwiseAbs().maxCoeff());
  for (int i = 0; i < 3; ++i) {
    if (p(i) > p((i + 1) % 3) + p((i + 2) % 3) + 1e-9 * scale) {
      return "principal moments violate the triangle inequality (" + std::to_string(p(i)) + " > " +
             std::to_string(p((i + 1) % 3)) + " + " + std::to_string(p((i + 2) % 3)) + ")";
    }
  }
  const double jmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(pseudo_inertia(b)).eigenvalues()(0);
  if (!(jmin > 0.0)) return "pseudo-inertia is not positive definite (smallest eigenvalue " + std::to_string(jmin) + ")";
  return "";
}

}  // namespace robotune
