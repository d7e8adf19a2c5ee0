#pragma once
//! 1-D cost sweeps through a point: each free gain varied over its bounds (log-spaced on a
//! log scale) with the others held, to show that an optimum lies inside the bounds.

#include <string>
#include <vector>

#include "robotune/tuning/objective.hpp"

namespace robotune {

struct CostSweep {
  std::string gain;             //!< free parameter name
  double optimum = 0.0;         //!< its value at the sweep's centre
  double optimum_cost = 0.0;
  std::vector<double> values;   //!< gain values (not logs), increasing
  std::vector<double> costs;    //!< J at each
};

//! `points` values per free gain (the centre included), evaluated without counting.
std::vector<CostSweep> cost_sweeps(const TuningObjective& objective, const Eigen::VectorXd& x,
                                   int points);

//! sweep.csv: gain, value, cost, optimum (1 on the centre's row).
void write_sweeps_csv(const std::string& path, const std::vector<CostSweep>& sweeps);

}  // namespace robotune
