// An outside project that uses robotune through find_package(robotune).
#include <iostream>

#include "robotune/problem/load_problem.hpp"

int main() {
  const robotune::Problem problem = robotune::seed_problem();
  const auto model = robotune::plant_model(problem);
  const auto B = model.inertia_matrix(robotune::Vec4(0.1, -0.5, 0.5, 0.0));
  std::cout << "b33 = " << B(2, 2) << "\n";  // m34 + kr3² Im3 = 15 + 25 = 40
  return 0;
}
