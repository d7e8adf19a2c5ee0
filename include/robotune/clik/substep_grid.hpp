#pragma once
//! The substeps of an RK4 grid split at a path's breakpoints (where ẍ_d jumps), and the
//! instants RK4's stages evaluate the path at; shared by the CLIK, the setpoint tables and
//! the chain CLIK so that all of them visit the same instants.

#include <cstddef>
#include <vector>

namespace robotune {

//! The instants an RK4 integrator over [0, steps·h] visits: the grid steps [k h, (k+1) h],
//! each split at the breakpoints inside it. `visit(k, t, dt)` is called for every substep of
//! grid step k in order.
template <class Visit>
void for_each_substep(const std::vector<double>& breakpoints, int steps, double h,
                      Visit&& visit) {
  std::size_t next = 0;
  for (int k = 0; k < steps; ++k) {
    double ta = k * h;
    const double tb = (k + 1) * h;
    while (next < breakpoints.size() && breakpoints[next] <= ta + 1e-9 * h) ++next;
    for (;;) {
      const bool split = next < breakpoints.size() && breakpoints[next] < tb - 1e-9 * h;
      const double te = split ? breakpoints[next] : tb;
      visit(k, ta, te - ta);
      if (!split) break;
      ta = te;
      ++next;
    }
  }
}

//! The time at which RK4 stage s (0..3) of the substep [t, t + h] evaluates the path:
//! t, t + h/2, t + h/2, t + h, moved inside the substep by 1e-9 h at its ends so that a
//! path evaluated there takes the one-sided limit of the piece the substep lies on.
inline double rk4_stage_time(double t, double h, int s) {
  static constexpr double kOffset[4] = {1e-9, 0.5, 0.5, 1.0 - 1e-9};
  return t + kOffset[s] * h;
}

}  // namespace robotune
