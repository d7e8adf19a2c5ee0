#pragma once
//! Joint position and force/torque limits of a robot.

#include <array>
#include <limits>

namespace robotune {

template <int N>
struct JointLimits {
  //! Lower joint limits [rad or m].
  std::array<double, N> lower;
  //! Upper joint limits [rad or m].
  std::array<double, N> upper;
  //! Force/torque limits |τ_i| ≤ effort_i [N m or N].
  std::array<double, N> effort;

  JointLimits() {
    lower.fill(-std::numeric_limits<double>::infinity());
    upper.fill(std::numeric_limits<double>::infinity());
    effort.fill(std::numeric_limits<double>::infinity());
  }

  //! True when value v of joint i lies in [lower, upper] widened by tol.
  bool contains(int i, double v, double tol = 0.0) const {
    return v >= lower[i] - tol && v <= upper[i] + tol;
  }
  //! Distance of v to the nearer limit of joint i (negative when outside).
  double margin(int i, double v) const {
    const double a = v - lower[i], b = upper[i] - v;
    return a < b ? a : b;
  }
};

}  // namespace robotune
