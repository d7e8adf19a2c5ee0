#pragma once
//! The log-Cholesky parametrization of a rigid body's ten inertial parameters (Rucker and
//! Wensing, "Smooth parameterization of rigid-body inertia", IEEE RA-L 7(2), 2022).
//!
//! A body's pseudo-inertia about its frame origin O,
//!
//!   J = ∫ [r; 1] [r; 1]ᵀ dm = [ Σ  h ; hᵀ  m ],   Σ = ½ tr(I_O) 1 − I_O,  h = m c,
//!
//! is positive definite exactly when the ten parameters (m, h, I_O) belong to a physical
//! body with a density that is not concentrated on a plane (m > 0, I_O ≻ 0 with the strict
//! triangle inequalities). Writing J = U Uᵀ with U upper triangular,
//!
//!   U = e^α [ e^d1  s12   s13   t1 ;
//!              0    e^d2  s23   t2 ;
//!              0     0    e^d3  t3 ;
//!              0     0     0    1  ],
//!
//! every θ = (α, d1, d2, d3, s12, s23, s13, t1, t2, t3) ∈ ℝ¹⁰ gives a physical body and every
//! physical body has exactly one θ. A least-squares fit over θ is therefore unconstrained
//! and cannot return a body that does not exist.
//!
//! π is ordered as SerialChain's link parameters: m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz,
//! Iyy, Iyz, Izz (inertia about the link frame origin).

#include <cmath>

#include <Eigen/Core>

namespace robotune {

//! The pseudo-inertia J (4 × 4) of the ten link parameters π.
template <typename T, typename Pi>
Eigen::Matrix<T, 4, 4> pseudo_inertia(const Pi& pi) {
  Eigen::Matrix<T, 3, 3> I;
  I << pi(4), pi(5), pi(6), pi(5), pi(7), pi(8), pi(6), pi(8), pi(9);
  Eigen::Matrix<T, 4, 4> J;
  J.template topLeftCorner<3, 3>() = T(0.5) * I.trace() * Eigen::Matrix<T, 3, 3>::Identity() - I;
  J.template topRightCorner<3, 1>() << pi(1), pi(2), pi(3);
  J.template bottomLeftCorner<1, 3>() << pi(1), pi(2), pi(3);
  J(3, 3) = pi(0);
  return J;
}

//! The ten link parameters π of the log-Cholesky coordinates θ (see the header's comment);
//! templated so that ceres::Jet gives its Jacobian.
template <typename T>
Eigen::Matrix<T, 10, 1> log_cholesky_to_parameters(const T* theta) {
  using std::exp;
  const T a = exp(theta[0]);
  Eigen::Matrix<T, 4, 4> U = Eigen::Matrix<T, 4, 4>::Zero();
  U(0, 0) = exp(theta[1]);
  U(1, 1) = exp(theta[2]);
  U(2, 2) = exp(theta[3]);
  U(0, 1) = theta[4];
  U(1, 2) = theta[5];
  U(0, 2) = theta[6];
  U(0, 3) = theta[7];
  U(1, 3) = theta[8];
  U(2, 3) = theta[9];
  U(3, 3) = T(1);
  U *= a;
  const Eigen::Matrix<T, 4, 4> J = U * U.transpose();
  const Eigen::Matrix<T, 3, 3> S = J.template topLeftCorner<3, 3>();
  const Eigen::Matrix<T, 3, 3> I = S.trace() * Eigen::Matrix<T, 3, 3>::Identity() - S;  // I_O = tr(Σ) 1 − Σ
  Eigen::Matrix<T, 10, 1> pi;
  pi << J(3, 3), J(0, 3), J(1, 3), J(2, 3), I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

//! The log-Cholesky coordinates θ of the link parameters π. A π that is not a physical body
//! with J ≻ 0 (a point mass, a massless link, an identified non-physical estimate) is first
//! moved to the nearest such body on J's eigenvalues: each below `floor` · (1 + max|λ|) is
//! raised to that, so that the start of a fit is defined for any π.
Eigen::Matrix<double, 10, 1> parameters_to_log_cholesky(const Eigen::Matrix<double, 10, 1>& pi,
                                                        double floor = 1e-6);

//! Whether the ten link parameters π are a physical body: J ⪰ 0, with a tolerance of
//! `tolerance` · max|λ(J)| for rounding (a point mass or a massless link is physical; a
//! negative mass, an inertia that breaks a triangle inequality or a centre of mass the
//! inertia cannot carry is not).
bool physical_link(const Eigen::Matrix<double, 10, 1>& pi, double tolerance = 1e-9);

}  // namespace robotune
