#pragma once
//! Closed-form inverse kinematics of the SCARA (spec §3), keeping the solutions that lie
//! inside the joint limits.

#include <array>
#include <string>

#include "robotune/model/scara.hpp"

namespace robotune {

//! The joint solutions of one target pose.
struct IkResult {
  //! Number of valid solutions (0, 1 or 2), stored first in `solutions`.
  int count = 0;
  //! Joint solutions [θ1, θ2, d3, θ4] inside the joint limits.
  std::array<Vector<double, 4>, 2> solutions;
  //! Why there is no solution (empty when count > 0): which limit excludes the target.
  std::string message;

  bool ok() const { return count > 0; }
};

//! All elbow solutions of x = [px, py, pz, φ] within the joint limits widened by `tol`.
//! Solutions are ordered with the elbow θ2 ≤ 0 first.
IkResult inverse_kinematics(const ScaraModel<double>& model, const Vector<double, 4>& x,
                            double tol = 1e-9);

//! The solution nearest (in joint space) to `reference`; throws robotune::Error with the
//! limit that excludes the target when there is none.
Vector<double, 4> inverse_kinematics_near(const ScaraModel<double>& model,
                                          const Vector<double, 4>& x,
                                          const Vector<double, 4>& reference,
                                          double tol = 1e-9);

}  // namespace robotune
