// 19 — A tuning cost's scenarios computed anywhere (issue 16 item 5): the cost of a robot
// file's problem over a scenario set is reduced from one term per scenario in scenario
// order, so a distributor that has the terms computed elsewhere — here in reverse order and
// in groups, as three MPI ranks would (`mpirun -n 3 robotune tune` does it with real ranks)
// — gives the cost and the exact gradient of one process's loop, bit for bit.
//   example_19_scenario_distributor [PROBLEM.yaml]   (default: the ceiling UR5, from the source tree)
#include <iostream>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/evaluation_threads.hpp"

int main(int argc, char** argv) {
  try {
    const robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_ceiling.yaml");
    const auto cost = robotune::make_chain_tuning_cost(problem);
    Eigen::VectorXd g_loop, g_groups;
    robotune::set_evaluation_threads(1);  // no distributor, one thread: the plain loop over the scenarios
    const double j_loop = cost->evaluate(cost->start(), &g_loop);
    const int groups = 3;
    cost->set_scenario_distributor([groups](const Eigen::VectorXd&, bool, int scenarios,
                                            const robotune::ScenarioRunner& here) {
      std::vector<robotune::ScenarioTerm> all(static_cast<std::size_t>(scenarios));
      for (int r = groups - 1; r >= 0; --r) {  // "rank" r runs r, r + 3, …
        std::vector<int> mine;
        for (int i = r; i < scenarios; i += groups) mine.push_back(i);
        const std::vector<robotune::ScenarioTerm> terms = here(mine);
        for (std::size_t k = 0; k < mine.size(); ++k) all[static_cast<std::size_t>(mine[k])] = terms[k];
      }
      return all;
    });
    const double j_groups = cost->evaluate(cost->start(), &g_groups);
    std::cout.precision(17);
    std::cout << cost->scenarios() << " scenarios, " << (cost->worst_case() ? "worst case" : "mean") << "\n"
              << "  one loop:        J = " << j_loop << ", dJ/dx = " << g_loop.transpose() << "\n"
              << "  three groups:    J = " << j_groups << ", dJ/dx = " << g_groups.transpose() << "\n"
              << (j_loop == j_groups && g_loop == g_groups ? "identical" : "DIFFERENT") << "\n";
    return j_loop == j_groups && g_loop == g_groups ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "example 19: " << e.what() << "\n";
    return 1;
  }
}
