#pragma once
//! The CLIK of a problem: its operational path, started at rest from the inverse
//! kinematics of the path's first point.

#include <string>

#include "robotune/clik/clik.hpp"
#include "robotune/problem/problem.hpp"

namespace robotune {

//! Runs the CLIK with `settings` along the problem's path over its trajectory duration,
//! sampled every trajectory.sample_step.
ClikResult<4> run_problem_clik(const Problem& problem, const ClikSettings<4>& settings);

//! The start configuration: IK of the path's first point (the first solution).
Vec4 clik_start(const Problem& problem);

//! Writes clik.csv: t, q1..q4, qd1..qd4, qdd1..qdd4, e1..e4.
void write_clik_csv(const std::string& path, const ClikResult<4>& result);

}  // namespace robotune
