// 02 — Plan the seed via-point path and run the second-order CLIK through the library.
#include <iostream>

#include "robotune/clik/problem_clik.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/problem/settings.hpp"
#include "robotune/trajectory/plan.hpp"

int main() {
  const robotune::Problem problem = robotune::seed_problem();

  const robotune::PlanReport plan = robotune::plan_problem(problem);
  std::cout << plan.brief_report() << "\n";

  robotune::ClikSettings<4> settings = robotune::clik_settings(problem.clik);  // K_P 2500, K_D 100
  const robotune::ClikResult<4> clik = robotune::run_problem_clik(problem, settings);
  std::cout << clik.brief_report() << "\n";
  const auto& last = clik.samples.back();
  std::cout << "q(" << last.t << " s) = " << last.q.transpose() << "\n";
  return clik.limits_violated ? 1 : 0;
}
