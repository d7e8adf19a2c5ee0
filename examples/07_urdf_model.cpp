// 07 — Load a URDF (robots/ur5.urdf by default, or the file given) and evaluate the
// dynamics of its chain at one state: tool pose, B(q), g(q), τ = B q̈ + C q̇ + g, and the
// forward dynamics back to q̈.
//   example_07_urdf_model [FILE.urdf [BASE TIP]]      (run from the source tree)
#include <iostream>

#include "robotune/error.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/urdf_loader.hpp"

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "robots/ur5.urdf";
  robotune::UrdfChainSelection links;
  if (argc > 3) links = {argv[2], argv[3]};
  try {
    const robotune::ChainDescription d = robotune::load_urdf(file, links);
    for (const std::string& w : d.warnings) std::cerr << "warning: " << w << "\n";
    // Any number of joints; SerialChain<double, 6> would give fixed-size storage for 6.
    const robotune::SerialChain<double, Eigen::Dynamic> chain(d);
    const int n = chain.dof();
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.1, 0.6);
    const Eigen::VectorXd qd = Eigen::VectorXd::Constant(n, 0.5);
    const Eigen::VectorXd qdd = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);

    const auto pose = chain.tool_pose(q);
    const Eigen::VectorXd tau = chain.inverse_dynamics(q, qd, qdd);
    std::cout << file << ": " << n << " joints from '" << d.base_link << "' to '" << d.tip_link << "'\n"
              << "q             = " << q.transpose() << "\n"
              << "tool position = " << pose.position.transpose() << "\n"
              << "B(q) =\n" << chain.inertia_matrix(q) << "\n"
              << "g(q)          = " << chain.gravity_torque(q).transpose() << "\n"
              << "tau           = " << tau.transpose() << "\n"
              << "qdd from tau  = " << chain.forward_dynamics(q, qd, tau).transpose() << "\n";
  } catch (const robotune::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
