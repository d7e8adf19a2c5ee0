// 11 — A ceiling-mounted arm (issue 13 item 12): `robot.mount` places the base in the world
// and `robot.gravity` is written in the world frame. The UR5 hung upside down from a
// ceiling 2 m up: its tool pose is the upright arm's seen through the mount, and gravity
// pulls the other way on every joint.
//   example_11_mounted_arm      (run from the source tree)
#include <iostream>

#include "robotune/error.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"

int main() {
  try {
    const char* robot = "robot:\n  file: ../robots/ur5.yaml\n";
    const robotune::Problem upright = robotune::parse_problem(robot, "problems/example_11.yaml");
    const robotune::Problem hanging = robotune::parse_problem(
        std::string(robot) + "  mount: {xyz: [0, 0, 2.0], rpy: [pi, 0, 0]}\n  gravity: [0, 0, -9.81]\n",
        "problems/example_11.yaml");
    using Chain = robotune::SerialChain<double, Eigen::Dynamic>;
    const Chain a(upright.robot.file->chain), b(hanging.robot.file->chain);
    const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0, -1.2, 1.4, -1.77, -1.57, 0).finished();
    std::cout << "tool position upright [" << a.tool_pose(q).position.transpose() << "] m, hanging ["
              << b.tool_pose(q).position.transpose() << "] m\n"
              << "gravity torque upright [" << a.gravity_torque(q).transpose() << "] N m\n"
              << "gravity torque hanging [" << b.gravity_torque(q).transpose() << "] N m\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 11: " << e.what() << "\n";
    return 1;
  }
}
