// 12 — Generated tuning scenario sets (issue 13 item 6): a grid over the payload and the
// link mass scale with two noise seeds each, and 256 seeded random draws, as a problem's
// `tuning.scenario_set` would generate them for the tuner.
//   example_12_scenario_set
#include <iostream>

#include "robotune/problem/scenario_set.hpp"

int main() {
  robotune::ScenarioSetSpec grid;
  grid.payload = {0.0, 6.0};       // [kg]
  grid.mass_scale = {0.9, 1.1};
  grid.points = 3;
  grid.noise_seeds = 2;
  const auto g = robotune::generate_scenarios(grid);
  std::cout << "grid: " << g.size() << " scenarios\n";
  for (const robotune::Scenario& s : g)
    std::cout << "  payload " << s.payload << " kg, mass scale " << s.mass_scale << ", noise seed " << s.noise_seed << "\n";
  robotune::ScenarioSetSpec random = grid;
  random.sampling = robotune::ScenarioSampling::kRandom;
  random.samples = 256;
  random.seed = 7;
  random.noise_seeds = 0;  // every sample its own noise
  const auto r = robotune::generate_scenarios(random);
  double mean = 0.0;
  for (const robotune::Scenario& s : r) mean += s.payload / static_cast<double>(r.size());
  std::cout << "random: " << r.size() << " scenarios, mean payload " << mean << " kg (the range's middle is 3)\n";
  return 0;
}
