// 04 — Identify the seed plant (5 kg payload) from simulated, noisy data with Ceres, then
// run the robust controller of the seed scenario on the identified model.
#include <iostream>

#include "robotune/identification/identify.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/simulation/problem_simulation.hpp"

int main() {
  const robotune::Problem problem = robotune::seed_problem();
  const robotune::IdentificationReport id =
      robotune::identify(problem, problem.identification, /*data_path=*/"", /*closed_loop=*/false);
  std::cout << id.brief_report() << "\n";

  robotune::SimulationSetup setup = robotune::make_simulation_setup(problem);
  setup.controller = robotune::ControllerType::kRobust;
  setup.controller_model = id.model;  // B̂, n̂ from the estimated base parameters
  const auto run = robotune::run_simulation(setup, false);
  std::cout << "robust control on the identified model: " << run.brief_report() << "\n";
  return run.ok() ? 0 : 1;
}
