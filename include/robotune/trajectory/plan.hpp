#pragma once
//! The planned operational-space path of a problem, sampled for output and summarized:
//! when it arrives and how close it passes to each waypoint.

#include <string>
#include <vector>

#include "robotune/problem/problem.hpp"
#include "robotune/trajectory/via_point_path.hpp"

namespace robotune {

struct PlanReport {
  std::vector<double> times;                 //!< sample times 0, h, …, duration [s]
  std::vector<PathSample<4>> samples;        //!< x, ẋ, ẍ in [px, py, pz, φ]
  double arrival_time = 0.0;                 //!< when the last waypoint is reached [s]
  std::vector<Vec4> waypoints;               //!< the waypoints [px, py, pz, φ]
  std::vector<ClosestApproach> closest;      //!< closest approach (position) to each

  std::string brief_report() const;
};

//! Plans the problem's trajectory (operational; a joint path is mapped through k(q)).
PlanReport plan_problem(const Problem& problem);

//! Writes plan.csv: t, px, py, pz, phi, vx, vy, vz, vphi, ax, ay, az, aphi.
void write_plan_csv(const std::string& path, const PlanReport& plan);

}  // namespace robotune
