#pragma once
//! Rotations for 6-D tasks: the exponential and logarithm of SO(3), roll-pitch-yaw and unit
//! quaternions as problem files give them, and the quaternion orientation error of
//! Siciliano et al., *Robotics*, §3.7.3 (`../shared/spec/orientation-path.md`).
//!
//! Conventions: a rotation matrix R holds a frame's axes in the base frame; roll-pitch-yaw
//! (r, p, y) is R = R_z(y) R_y(p) R_x(r) (rotations about the fixed base axes x, then y, then
//! z; the URDF `rpy` convention); a quaternion is written [w, x, y, z] (scalar first).
//! Templated on the scalar (double and ceres::Jet) where CLIK needs derivatives.

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robotune {

//! S(v): the skew-symmetric matrix with S(v) x = v × x.
template <typename T>
Eigen::Matrix<T, 3, 3> skew(const Eigen::Matrix<T, 3, 1>& v) {
  Eigen::Matrix<T, 3, 3> S;
  S << T(0), -v(2), v(1), v(2), T(0), -v(0), -v(1), v(0), T(0);
  return S;
}

//! Exp(φ) = I + sin θ S(r̂) + (1 − cos θ) S(r̂)², θ = |φ|, r̂ = φ/θ (Rodrigues); a Taylor
//! series below θ = 1e-8, where the closed form loses its digits.
template <typename T>
Eigen::Matrix<T, 3, 3> rotation_exp(const Eigen::Matrix<T, 3, 1>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = phi.squaredNorm();
  const Eigen::Matrix<T, 3, 3> S = skew(phi);
  T a, b;  // sin θ / θ and (1 − cos θ) / θ²
  if (theta2 < T(1e-16)) {
    a = T(1) - theta2 / T(6);
    b = T(0.5) - theta2 / T(24);
  } else {
    const T theta = sqrt(theta2);
    a = sin(theta) / theta;
    b = (T(1) - cos(theta)) / theta2;
  }
  return Eigen::Matrix<T, 3, 3>::Identity() + a * S + b * S * S;
}

//! Log(R) = θ r̂ with θ ∈ [0, π] (through the unit quaternion, which stays accurate near
//! θ = π where the trace formula does not); the zero vector for the identity.
inline Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  return aa.angle() * aa.axis();
}

//! R = R_z(yaw) R_y(pitch) R_x(roll) [rad].
inline Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

//! R of the unit quaternion [w, x, y, z]; an empty string when it is one, else what is
//! wrong (a norm that differs from 1 by more than 1e-6: the quaternion is not normalized
//! silently, since a typo in one component would otherwise pass as another rotation).
inline std::string quaternion_problem(double w, double x, double y, double z) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!std::isfinite(n)) return "a quaternion component is not a finite number";
  if (std::abs(n - 1.0) > 1e-6)
    return "the quaternion [w, x, y, z] has norm " + std::to_string(n) + "; it must be a unit quaternion (|q| = 1 within 1e-6)";
  return {};
}
inline Eigen::Matrix3d rotation_from_quaternion(double w, double x, double y, double z) {
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

//! How far R is from a rotation: max |RᵀR − I| and det R − 1 (a problem file's matrix is
//! accepted within 1e-6 and then re-orthonormalized).
inline double rotation_defect(const Eigen::Matrix3d& R) {
  return std::max((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                  std::abs(R.determinant() - 1.0));
}

//! A unit quaternion {η, ε} (η the scalar part) as used by the orientation error.
template <typename T>
struct UnitQuaternion {
  T eta;
  Eigen::Matrix<T, 3, 1> eps;
};

//! The unit quaternion of R with η ≥ 0 (Siciliano eq. 2.30–2.31 through Eigen's robust
//! conversion), templated for Jet.
template <typename T>
UnitQuaternion<T> unit_quaternion(const Eigen::Matrix<T, 3, 3>& R) {
  const Eigen::Quaternion<T> q(R);
  UnitQuaternion<T> u{q.w(), q.vec()};
  if (u.eta < T(0)) {
    u.eta = -u.eta;
    u.eps = -u.eps;
  }
  return u;
}

//! Keeps q on the hemisphere of `previous` along a path: flips its sign when
//! η η_prev + ε · ε_prev < 0 (both signs describe the same rotation; the error below needs
//! them consistent).
template <typename T>
void continue_hemisphere(UnitQuaternion<T>& q, const UnitQuaternion<T>& previous) {
  if (q.eta * previous.eta + q.eps.dot(previous.eps) < T(0)) {
    q.eta = -q.eta;
    q.eps = -q.eps;
  }
}

//! e_O = η ε_d − η_d ε − S(ε_d) ε (Siciliano §3.7.3): the vector part of Q_d Q⁻¹, so that
//! for R_d = Exp(δ â) R it equals sin(δ/2) â exactly; zero when the orientations agree.
template <typename T>
Eigen::Matrix<T, 3, 1> orientation_error(const UnitQuaternion<T>& desired, const UnitQuaternion<T>& actual) {
  return actual.eta * desired.eps - desired.eta * actual.eps - desired.eps.cross(actual.eps);
}

}  // namespace robotune
