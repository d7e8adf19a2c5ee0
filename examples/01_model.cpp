// 01 — Load the seed problem and evaluate the SCARA model at one state.
#include <iostream>

#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/problem/load_problem.hpp"

int main() {
  const robotune::Problem problem = robotune::seed_problem();
  const robotune::ScaraModel<double> model = robotune::plant_model(problem);

  // The first waypoint of the seed path, through the closed-form inverse kinematics.
  const robotune::Vec4 x0(0.0, -0.8, 0.0, 0.0);
  const robotune::IkResult ik = robotune::inverse_kinematics(model, x0);
  if (!ik.ok()) {
    std::cerr << ik.message << "\n";
    return 1;
  }
  const robotune::Vec4 q = ik.solutions[0];
  const robotune::Vec4 qd(0.1, -0.2, 0.05, 0.3);
  const robotune::Vec4 qdd = robotune::Vec4::Zero();

  std::cout << "q    = " << q.transpose() << "\n"
            << "k(q) = " << model.forward_kinematics(q).transpose() << "\n"
            << "B(q) =\n" << model.inertia_matrix(q) << "\n"
            << "n    = " << model.nonlinear_terms(q, qd).transpose() << "\n"
            << "tau  = " << model.inverse_dynamics(q, qd, qdd).transpose() << "\n";
  return 0;
}
