// 21 — The SCARA's tuning objective over "ranks" (issue 16 item 5): an evaluation splits into
// one term per scenario (cost, peak commands and, with the gradient, their derivatives); a
// distributor has some of them computed by a second objective of the same problem, made
// with TuningObjective::terms_only as another MPI rank makes it (no baseline of its own),
// and the cost, its exact gradient and the peak-command ratios are those of one process, bit
// for bit (`mpirun -n 2 robotune tune --problem problems/tune_robust_payloads_mean.yaml`
// does it with real ranks).
//   example_21_scara_scenario_terms [PROBLEM.yaml]   (default: the seed over three payloads)
#include <iostream>
#include <memory>

#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/objective.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::seed_problem();
    if (argc > 1) {
      problem = robotune::load_problem(argv[1]);
    } else {
      problem.simulation.duration = 1.0;
      problem.tuning.scenarios = {{0.0, 1.0, 1}, {2.5, 1.0, 2}, {5.0, 1.1, 3}};
    }
    robotune::TuningObjective here(problem);
    const Eigen::VectorXd x = here.space().to_x(here.space().baseline());
    const robotune::TuningEvaluationResult one = here.evaluate_with_gradient(x);

    // "Rank 1" computes the odd scenarios, rank 0 (the runner it is given) the even ones.
    const std::unique_ptr<robotune::TuningObjective> rank1 = robotune::TuningObjective::terms_only(problem);
    robotune::TuningObjective spread(problem);
    spread.set_scenario_distributor([&](const Eigen::VectorXd& point, bool gradient, int scenarios,
                                        const robotune::ScenarioRunner& rank0) {
      std::vector<int> even, odd;
      for (int i = 0; i < scenarios; ++i) (i % 2 ? odd : even).push_back(i);
      const std::vector<robotune::ScenarioTerm> a = rank0(even), b = rank1->scenario_terms(point, odd, gradient);
      std::vector<robotune::ScenarioTerm> all(static_cast<std::size_t>(scenarios));
      for (std::size_t k = 0; k < even.size(); ++k) all[static_cast<std::size_t>(even[k])] = a[k];
      for (std::size_t k = 0; k < odd.size(); ++k) all[static_cast<std::size_t>(odd[k])] = b[k];
      return all;
    });
    const robotune::TuningEvaluationResult two = spread.evaluate_with_gradient(x);
    const bool same = one.cost == two.cost && one.gradient == two.gradient &&
                      one.peak_command_ratio == two.peak_command_ratio &&
                      one.peak_command_gradient == two.peak_command_gradient;
    std::cout.precision(17);
    std::cout << here.scenario_count() << " scenarios, " << here.space().size() << " free gains\n"
              << "  one process:  J = " << one.cost << ", peak ratios " << one.peak_command_ratio.transpose() << "\n"
              << "  two \"ranks\":  J = " << two.cost << ", peak ratios " << two.peak_command_ratio.transpose() << "\n"
              << (same ? "identical" : "DIFFERENT") << " (cost, gradient, peak ratios and their gradient)\n";
    return same ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "example 21: " << e.what() << "\n";
    return 1;
  }
}
