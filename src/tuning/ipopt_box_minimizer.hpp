#pragma once
// Ipopt on a box (box_minimizer.cpp's "ipopt"); defined in ipopt_box_minimizer.cpp, which is
// compiled only with ROBOTUNE_WITH_IPOPT.

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/tuning/box_minimizer.hpp"

namespace robotune {

#if ROBOTUNE_WITH_IPOPT
}  // namespace robotune
namespace Ipopt {
class IpoptApplication;
}
namespace robotune {

//! The options robotune runs Ipopt with, on the SCARA's tuning and on a box: silent, an
//! L-BFGS Hessian, adaptive μ, `relative_tolerance` (acceptable at 1e-4) and at most
//! max(1, max_iterations) iterations.
void set_tuning_options(Ipopt::IpoptApplication& app, double relative_tolerance, int max_iterations);

//! The TuningStatus of an Ipopt::ApplicationReturnStatus: success, acceptable,
//! max_evaluations (User_Requested_Stop: the budget), max_iterations, converged (the search
//! direction became too small), infeasible, restoration_failed, step_error, invalid_number,
//! else failure.
TuningStatus ipopt_status(int status);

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
