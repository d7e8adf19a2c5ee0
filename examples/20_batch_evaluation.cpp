// 20 — A batch of gain vectors evaluated at once (issue 16 item 1): ChainTuningCost::evaluate_batch
// spreads every (point, scenario) pair of the batch over the threads (or, in `mpirun -n K
// robotune tune`, the ranks) and reduces each point's terms in scenario order, so each cost
// is the one evaluate(x) gives, bit for bit. pagmo_pso_gen hands its generations to it.
//   example_20_batch_evaluation [PROBLEM.yaml]   (default: the ceiling UR5, from the source tree)
#include <chrono>
#include <iostream>
#include <vector>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/evaluation_threads.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_ceiling.yaml");
    problem.simulation.duration = 0.5;  // a short closed loop: this is a demonstration
    const auto cost = robotune::make_chain_tuning_cost(problem);
    // A "generation": eight points around the controller section's gains.
    std::vector<Eigen::VectorXd> points;
    for (int b = 0; b < 8; ++b) {
      Eigen::VectorXd x = cost->start();
      x(0) += 0.05 * (b - 4);
      x(x.size() - 1) += 0.1 * (b % 3 - 1);
      points.push_back(x);
    }
    using Clock = std::chrono::steady_clock;
    robotune::set_evaluation_threads(1);
    auto t0 = Clock::now();
    std::vector<double> one_by_one;
    for (const Eigen::VectorXd& x : points) one_by_one.push_back(cost->evaluate(x));
    const double serial_s = std::chrono::duration<double>(Clock::now() - t0).count();
    robotune::set_evaluation_threads(2);
    t0 = Clock::now();
    const std::vector<double> batch = cost->evaluate_batch(points);
    const double batch_s = std::chrono::duration<double>(Clock::now() - t0).count();
    robotune::set_evaluation_threads(0);
    std::cout.precision(17);
    bool same = batch.size() == one_by_one.size();
    for (std::size_t b = 0; same && b < batch.size(); ++b) {
      std::cout << "  point " << b << ": J = " << batch[b] << "\n";
      same = batch[b] == one_by_one[b];
    }
    std::cout.precision(3);
    std::cout << points.size() << " points x " << cost->scenarios() << " scenarios: one by one on 1 thread " << serial_s
              << " s, as one batch on 2 threads " << batch_s << " s; "
              << (same ? "identical" : "DIFFERENT") << "\n";
    return same ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "example 20: " << e.what() << "\n";
    return 1;
  }
}
