// 16 — The exact gradient of a robot file's tuning cost (issue 13 item 6): the cost the
// tuning minimizes, J(x) over the free gains x (log10 of K_P, K_D, ρ, ε shared by the joints),
// and ∂J/∂x from ceres::Jet through the closed loop, checked here against a central
// difference; then Ipopt (or NLopt's LD_SLSQP without Ipopt) tunes on it.
//   example_16_chain_gradient [PROBLEM.yaml]   (default: the UR5 problem, from the source tree)
#include <iostream>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/box_minimizer.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_pick_place.yaml");
    const auto cost = robotune::make_chain_tuning_cost(problem);
    const Eigen::VectorXd x = cost->start();
    Eigen::VectorXd g;
    const double j = cost->evaluate(x, &g);
    std::cout << "J = " << j << " at the problem's gains\n";
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      const double h = 1e-5;
      Eigen::VectorXd plus = x, minus = x;
      plus(k) += h;
      minus(k) -= h;
      std::cout << "  dJ/dx[" << cost->names()[static_cast<std::size_t>(k)] << "] = " << g(k)
                << " (central difference " << (cost->evaluate(plus) - cost->evaluate(minus)) / (2 * h) << ")\n";
    }
    problem.tuning.optimizer = robotune::is_gradient_algorithm("ipopt") ? "ipopt" : "LD_SLSQP";
    problem.tuning.max_evaluations = 15;
    robotune::ChainPipelineIo io;
    io.last_stage = robotune::ChainStage::kTune;
    io.all_stages = false;
    const robotune::ChainPipelineSummary s = robotune::run_chain_pipeline(problem, io);
    std::cout << s.tune_optimizer << ": cost " << s.tune_baseline_cost << " -> " << s.tune_tuned_cost << " in "
              << s.tune_gradient_evaluations << " gradient evaluations\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 16: " << e.what() << "\n";
    return 1;
  }
}
