#pragma once
//! The number of steps of length `step` in `duration`, checked: both finite, step > 0,
//! duration ≥ 0, and at most kMaxSteps (runs store a sample per step).

#include <cmath>
#include <sstream>

#include "robotune/error.hpp"

namespace robotune {

constexpr double kMaxSteps = 1e6;

inline int step_count(double duration, double step, const char* what) {
  if (!std::isfinite(duration) || !std::isfinite(step) || !(step > 0.0) || duration < 0.0 ||
      duration / step > kMaxSteps) {
    std::ostringstream s;
    s << what << ": a duration of " << duration << " s at a step of " << step
      << " s is not a run of 0 to " << kMaxSteps << " steps";
    throw Error(s.str());
  }
  return static_cast<int>(std::lround(duration / step));
}

}  // namespace robotune
