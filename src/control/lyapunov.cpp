#include "robotune/control/lyapunov.hpp"

#include <Eigen/LU>

#include "robotune/error.hpp"

namespace robotune {

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& H, const Eigen::MatrixXd& P) {
  const Eigen::Index n = H.rows();
  if (H.cols() != n || P.rows() != n || P.cols() != n)
    throw Error("solve_lyapunov: H and P must be square and of the same size");
  // vec(Hᵀ Q) = (I ⊗ Hᵀ) vec Q and vec(Q H) = (Hᵀ ⊗ I) vec Q (column-major vec).
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  const Eigen::MatrixXd Ht = H.transpose();
  for (Eigen::Index b = 0; b < n; ++b) {
    K.block(b * n, b * n, n, n) += Ht;  // I ⊗ Hᵀ
    for (Eigen::Index a = 0; a < n; ++a)
      K.block(b * n, a * n, n, n) += Ht(b, a) * Eigen::MatrixXd::Identity(n, n);  // Hᵀ ⊗ I
  }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(P.data(), n * n);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  if (!lu.isInvertible())
    throw Error("solve_lyapunov: H has eigenvalues λi + λj = 0; the equation has no unique solution");
  const Eigen::VectorXd q = lu.solve(rhs);
  Eigen::MatrixXd Q = Eigen::Map<const Eigen::MatrixXd>(q.data(), n, n);
  return 0.5 * (Q + Q.transpose());
}

double lyapunov_residual(const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& P) {
  return (H.transpose() * Q + Q * H + P).norm();
}

}  // namespace robotune
