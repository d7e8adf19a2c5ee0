#pragma once
// Ipopt on a box (box_minimizer.cpp's "ipopt"); defined in ipopt_box_minimizer.cpp, which is
// compiled only with ROBOTUNE_WITH_IPOPT.

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/tuning/box_minimizer.hpp"

namespace robotune {

#if ROBOTUNE_WITH_IPOPT
//! Interior point with an L-BFGS Hessian on f (and its gradient) over [lower, upper] from x0;
//! stops at settings.max_evaluations calls of f or when f throws Interrupted (rethrown).
BoxMinimizerResult minimize_in_box_ipopt(const BoxGradientObjective& f, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper, const Eigen::VectorXd& x0,
                                         const BoxMinimizerSettings& settings);
#else
inline BoxMinimizerResult minimize_in_box_ipopt(const BoxGradientObjective&, const Eigen::VectorXd&,
                                                const Eigen::VectorXd&, const Eigen::VectorXd&,
                                                const BoxMinimizerSettings&) {
  throw Error("tuning.optimizer = ipopt: this robotune was built without Ipopt (ROBOTUNE_WITH_IPOPT=OFF)");
}
#endif

}  // namespace robotune
