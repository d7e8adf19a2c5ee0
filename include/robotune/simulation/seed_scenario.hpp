#pragma once
//! The seed scenario of spec §8: the plant carries the payload; three cases side by side:
//! inverse dynamics on the exact model, inverse dynamics on the nominal model, and robust
//! control on the nominal model, all with the problem's gains and setpoints.

#include <string>
#include <vector>

#include "robotune/simulation/problem_simulation.hpp"

namespace robotune {

struct SeedCase {
  std::string name;  //!< inverse_dynamics_exact, inverse_dynamics_nominal, robust_nominal
  SimulationResult<double, 4> result;
};

std::vector<SeedCase> run_seed_scenario(const Problem& problem, bool record_log);

}  // namespace robotune
