// 05 — Tune the seed robust controller (K_P, K_D per joint, rho, eps) with NLopt's BOBYQA
// through the library, then evaluate the tuned gains again.
#include <iostream>

#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/optimizer.hpp"

int main() {
  const robotune::Problem problem = robotune::seed_problem();  // its tuning section
  robotune::TuningObjective objective(problem);
  robotune::TuningSettings settings;
  settings.max_evaluations = 300;
  const auto optimizer = robotune::make_optimizer("LN_BOBYQA");
  const robotune::TuningResult result = optimizer->minimize(objective, settings);
  std::cout << result.brief_report() << "\n"
            << "kp = [" << result.best_gains.kp.transpose() << "]\n"
            << "kd = [" << result.best_gains.kd.transpose() << "]\n"
            << "rho = " << result.best_gains.rho << ", eps = " << result.best_gains.eps << "\n";
  // The tuned gains reproduce their cost: the objective is deterministic.
  const double again = objective.evaluate_gains(result.best_gains).cost;
  std::cout << "cost again: " << again << "\n";
  return again == result.best_cost ? 0 : 1;
}
