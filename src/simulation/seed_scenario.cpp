#include "robotune/simulation/seed_scenario.hpp"

namespace robotune {

std::vector<SeedCase> run_seed_scenario(const Problem& problem, bool record_log) {
  const SimulationSetup base = make_simulation_setup(problem);  // setpoints built once
  struct Case {
    const char* name;
    ControllerType type;
    const char* model;
  };
  std::vector<SeedCase> out;
  for (const Case& c : {Case{"inverse_dynamics_exact", ControllerType::kInverseDynamics, "exact"},
                        Case{"inverse_dynamics_nominal", ControllerType::kInverseDynamics, "nominal"},
                        Case{"robust_nominal", ControllerType::kRobust, "nominal"}}) {
    SimulationSetup setup = base;
    setup.controller = c.type;
    setup.model_name = c.model;
    setup.controller_model = controller_model(problem, c.model);
    out.push_back({c.name, run_simulation(setup, record_log)});
  }
  return out;
}

}  // namespace robotune
