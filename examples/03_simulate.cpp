// 03 — Run the seed scenario (spec §8) through the library and print its metrics.
#include <iostream>

#include "robotune/problem/load_problem.hpp"
#include "robotune/simulation/seed_scenario.hpp"

int main() {
  const robotune::Problem problem = robotune::seed_problem();
  for (const robotune::SeedCase& c : robotune::run_seed_scenario(problem, /*record_log=*/false))
    std::cout << c.name << ": " << c.result.brief_report() << "\n";
  return 0;
}
