#pragma once
//! Joint position, velocity and force/torque limits of a robot.

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace robotune {

namespace detail {
template <int N>
struct LimitStorage {
  using type = std::array<double, N>;
  static type make(int /*n*/, double v) {
    type a;
    a.fill(v);
    return a;
  }
};
template <>
struct LimitStorage<Eigen::Dynamic> {
  using type = std::vector<double>;
  static type make(int n, double v) { return type(static_cast<std::size_t>(n), v); }
};
}  // namespace detail

//! N fixed, or Eigen::Dynamic (then sized by the constructor's n).
template <int N>
struct JointLimits {
  using Storage = typename detail::LimitStorage<N>::type;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  //! Lower joint limits [rad or m].
  Storage lower;
  //! Upper joint limits [rad or m].
  Storage upper;
  //! Force/torque limits |τ_i| ≤ effort_i [N m or N].
  Storage effort;
  //! Velocity limits |q̇_i| ≤ velocity_i [rad/s or m/s] (added for issue 12; infinite when unknown).
  Storage velocity;

  JointLimits() : JointLimits(N > 0 ? N : 0) {}
  explicit JointLimits(int n)
      : lower(detail::LimitStorage<N>::make(n, -kInf)),
        upper(detail::LimitStorage<N>::make(n, kInf)),
        effort(detail::LimitStorage<N>::make(n, kInf)),
        velocity(detail::LimitStorage<N>::make(n, kInf)) {}

  int size() const { return static_cast<int>(lower.size()); }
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
