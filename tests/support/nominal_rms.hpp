#pragma once
// The nominal model's torque RMS on an identification's validation samples, computed apart
// from identify's own (the nominal model's inverse dynamics): as the base regressor times the
// nominal chain's base parameters, Y_b F π_nominal.

#include <Eigen/Core>

#include "robotune/identification/chain_identification.hpp"

namespace robotune::testing {

template <class Chain>
Eigen::VectorXd nominal_rms_by_base_regressor(const ChainIdentification<Chain>& r, const Chain& nominal) {
  const Eigen::VectorXd beta_nominal = r.base.full_to_base * Eigen::VectorXd(nominal.parameters());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(Chain::kDof);
  for (std::size_t k = 0; k < r.validation.size(); ++k) {
    const Eigen::MatrixXd Yb = r.base.base_regressor(
        nominal.template regressor<double>(r.validation.q[k], r.validation.qd[k], r.validation.qdd[k]));
    sum += (r.validation.tau[k] - Yb * beta_nominal).cwiseAbs2();
  }
  return (sum / static_cast<double>(r.validation.size())).cwiseSqrt();
}

}  // namespace robotune::testing
