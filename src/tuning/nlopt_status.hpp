#pragma once
// NLopt's result codes as TuningStatus, shared by the SCARA's NLopt optimizer and the box
// minimizer of the chains' tuning so that both say the same for the same stop.

#include <nlopt.hpp>

#include "robotune/tuning/tuning_status.hpp"

namespace robotune {

inline TuningStatus nlopt_status(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return TuningStatus::kSuccess;
    case nlopt::STOPVAL_REACHED: return TuningStatus::kStopValueReached;
    case nlopt::FTOL_REACHED: return TuningStatus::kConverged;
    case nlopt::XTOL_REACHED: return TuningStatus::kConverged;
    case nlopt::MAXEVAL_REACHED: return TuningStatus::kMaxEvaluations;
    case nlopt::MAXTIME_REACHED: return TuningStatus::kMaxTime;
    case nlopt::FORCED_STOP: return TuningStatus::kForcedStop;
    default: return TuningStatus::kFailure;
  }
}

}  // namespace robotune
