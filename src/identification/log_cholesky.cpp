// The log-Cholesky coordinates of a body and its physical check (log_cholesky.hpp), out of
// line: the 4 × 4 eigen-solver they use costs seconds of compile time in every unit that
// includes the header.

#include "robotune/identification/log_cholesky.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace robotune {

Eigen::Matrix<double, 10, 1> parameters_to_log_cholesky(const Eigen::Matrix<double, 10, 1>& pi,
                                                        double floor) {
  Eigen::Matrix4d J = pseudo_inertia<double>(pi);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(J);
  const double lo = floor * (1.0 + eig.eigenvalues().cwiseAbs().maxCoeff());
  if (eig.eigenvalues().minCoeff() < lo)
    J = eig.eigenvectors() * eig.eigenvalues().cwiseMax(lo).asDiagonal() * eig.eigenvectors().transpose();
  // J = U Uᵀ with U upper triangular: P J P = L Lᵀ (P the exchange matrix), U = P L P.
  const Eigen::Matrix4d P = Eigen::Matrix4d::Identity().rowwise().reverse();
  const Eigen::Matrix4d L = Eigen::LLT<Eigen::Matrix4d>(P * J * P).matrixL();
  const Eigen::Matrix4d U = P * L * P;
  const double a = U(3, 3);
  Eigen::Matrix<double, 10, 1> theta;
  theta << std::log(a), std::log(U(0, 0) / a), std::log(U(1, 1) / a), std::log(U(2, 2) / a), U(0, 1) / a,
      U(1, 2) / a, U(0, 2) / a, U(0, 3) / a, U(1, 3) / a, U(2, 3) / a;
  return theta;
}

bool physical_link(const Eigen::Matrix<double, 10, 1>& pi, double tolerance) {
  if (!pi.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(pseudo_inertia<double>(pi), Eigen::EigenvaluesOnly);
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  return eig.eigenvalues().minCoeff() >= -tolerance * scale;
}

}  // namespace robotune
