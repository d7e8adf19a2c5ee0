#pragma once
//! Numerical base parameters of a serial chain (Gautier, "Numerical calculation of the
//! base inertial parameters of robots", J. Robotic Systems 1991): the regressor stacked over
//! random states, W = [Y(x_1); …; Y(x_K)], is factored by QR with column pivoting,
//! W P = Q [R11 R12; 0 R22]; the rank r is the number of |R_kk| > tolerance · |R_00|
//! (tolerance 1e-8 by default: on real arms the gap between identifiable and
//! non-identifiable diagonal entries is many orders of magnitude wider), the first r
//! pivoted columns are the base columns, and the others regroup into them through
//! K = R11⁻¹ R12: Y π = Y_b β with β = π_b + K π_d.

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

namespace robotune {

//! The base parameters of a chain: which full parameters are kept, the full → base map
//! and a readable name for each base parameter (the combination it stands for).
struct BaseParameterSet {
  int rank = 0;                       //!< number of base parameters
  double tolerance = 1e-8;            //!< relative tolerance on |R_kk| that gave the rank
  std::vector<int> columns;           //!< indices in π of the base columns (Y_b = Y(:, columns))
  Eigen::MatrixXd full_to_base;       //!< β = full_to_base · π  (rank × |π|)
  std::vector<std::string> names;     //!< e.g. "Izz2 + 0.25*m3 + Im2"
  int states = 0;                     //!< random states stacked

  Eigen::VectorXd base_values(const Eigen::VectorXd& pi) const { return full_to_base * pi; }
  //! Y_b, the base columns of a regressor.
  template <class Y>
  Eigen::MatrixXd base_regressor(const Y& full) const {
    Eigen::MatrixXd out(full.rows(), rank);
    for (int k = 0; k < rank; ++k) out.col(k) = full.col(columns[static_cast<std::size_t>(k)]);
    return out;
  }
};

//! Base parameters of `chain` (a SerialChain<double, N>) from `states` random states:
//! q uniform within the joint limits (±π where a limit is infinite), q̇ and q̈ uniform in
//! ±2 rad/s and ±5 rad/s², fixed seed.
template <class Chain>
BaseParameterSet compute_base_parameters(const Chain& chain, int states = 100, unsigned seed = 1,
                                       double tolerance = 1e-8) {
  const int n = chain.dof(), p = chain.num_parameters();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd W(static_cast<Eigen::Index>(states) * n, p);
  using V = typename Chain::JointVector;
  const auto& lim = chain.joint_limits();
  for (int s = 0; s < states; ++s) {
    V q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) {
      const double lo = std::isfinite(lim.lower[i]) ? lim.lower[i] : -3.14159265358979;
      const double hi = std::isfinite(lim.upper[i]) ? lim.upper[i] : 3.14159265358979;
      q(i) = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
      qd(i) = 2.0 * u(rng);
      qdd(i) = 5.0 * u(rng);
    }
    W.block(static_cast<Eigen::Index>(s) * n, 0, n, p) = chain.template regressor<double>(q, qd, qdd);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W);
  const Eigen::MatrixXd R = qr.matrixR().template triangularView<Eigen::Upper>();
  const double r00 = std::abs(R(0, 0));
  int r = 0;
  while (r < std::min<int>(static_cast<int>(W.rows()), p) && std::abs(R(r, r)) > tolerance * r00) ++r;
  BaseParameterSet out;
  out.rank = r;
  out.tolerance = tolerance;
  out.states = states;
  const auto& perm = qr.colsPermutation().indices();
  Eigen::MatrixXd K = R.topLeftCorner(r, r).template triangularView<Eigen::Upper>().solve(R.topRightCorner(r, p - r));
  out.full_to_base = Eigen::MatrixXd::Zero(r, p);
  const std::vector<std::string> names = chain.parameter_names();
  for (int k = 0; k < r; ++k) {
    out.columns.push_back(perm(k));
    out.full_to_base(k, perm(k)) = 1.0;
    std::ostringstream name;
    name << names[static_cast<std::size_t>(perm(k))];
    for (int d = 0; d < p - r; ++d) {
      const double c = K(k, d);
      out.full_to_base(k, perm(r + d)) = c;
      if (std::abs(c) < 1e-10) continue;  // round-off of exact zeros
      name << (c < 0 ? " - " : " + ");
      if (std::abs(std::abs(c) - 1.0) > 1e-10) name << std::abs(c) << "*";
      name << names[static_cast<std::size_t>(perm(r + d))];
    }
    out.names.push_back(name.str());
  }
  // Clean round-off in the map (entries that are exact zeros in exact arithmetic).
  out.full_to_base = out.full_to_base.unaryExpr([](double x) { return std::abs(x) < 1e-10 ? 0.0 : x; });
  return out;
}

}  // namespace robotune
