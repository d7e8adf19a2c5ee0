#pragma once
// Internal to the library: a Ceres iteration callback that ends a solve at a stop request
// (SIGINT, SIGTERM; robotune/io/interrupt.hpp), so that identification's fits answer one
// signal within an iteration instead of running to convergence first.

#include <string>

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include "robotune/io/interrupt.hpp"

namespace robotune::identification_detail {

class StopOnRequest final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return stop_requested() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }
};

//! Throws Interrupted("<what> interrupted by SIGINT") when StopOnRequest ended the solve.
inline void throw_if_stopped(const ceres::Solver::Summary& summary, const std::string& what) {
  if (summary.termination_type == ceres::USER_FAILURE && stop_requested())
    throw Interrupted(what + " interrupted by " + stop_signal_name());
}

}  // namespace robotune::identification_detail
