// 18 — pagmo2's population methods beside NLopt's global ones (issue 16 item 6): the UR5's
// robust controller tuned for the worst of 8 sampled payloads (problems/ur5_ceiling.yaml)
// by pagmo_cmaes, pagmo_sade and NLopt's GN_CRS2_LM with the same budget of evaluations,
// from the same start. The population's size and the generations the budget holds come
// from pagmo_population_size.
//   example_18_population_tuning [PROBLEM.yaml]   (default: the ceiling UR5, from the source tree)
#include <algorithm>
#include <iostream>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/box_minimizer.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_ceiling.yaml");
    problem.tuning.max_evaluations = 40;
    robotune::ChainPipelineIo io;
    io.last_stage = robotune::ChainStage::kTune;
    io.all_stages = false;
    for (const char* method : {"pagmo_cmaes", "pagmo_sade", "GN_CRS2_LM"}) {
      const std::vector<std::string> built = robotune::derivative_free_algorithms();
      if (std::find(built.begin(), built.end(), method) == built.end()) {
        std::cout << method << ": not built in\n";
        continue;
      }
      problem.tuning.optimizer = method;
      const robotune::ChainPipelineSummary s = robotune::run_chain_pipeline(problem, io);
      std::cout << method << ": worst-case cost " << s.tune_baseline_cost << " -> " << s.tune_tuned_cost << " ("
                << s.tune_tuned_cost / s.tune_baseline_cost << "x) in " << s.tune_history.size() << " evaluations";
      if (std::string(method).rfind("pagmo_", 0) == 0)
        std::cout << ", a population of "
                  << robotune::pagmo_population_size(method, static_cast<long>(s.tune_gain_names.size()),
                                                     problem.tuning.max_evaluations);
      std::cout << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 18: " << e.what() << "\n";
    return 1;
  }
}
