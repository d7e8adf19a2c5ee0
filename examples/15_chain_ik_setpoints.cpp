// 15 — The ik setpoint source on any robot (issue 13 item 3): the joint setpoints from the
// numerical IK of the pose path instead of the second-order CLIK. On the UR5's pose task (six
// joints, six task rows) the IK's rates are the exact derivatives of its positions, so
// inverse dynamics on the exact model tracks either source to the integrator's accuracy.
//   example_15_chain_ik_setpoints [PROBLEM.yaml]   (default: the UR5 problem, from the source tree)
#include <algorithm>
#include <iostream>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_pick_place.yaml");
    robotune::ChainPipelineIo io;
    io.last_stage = robotune::ChainStage::kSimulate;
    io.all_stages = false;
    for (const robotune::SetpointSource source : {robotune::SetpointSource::kClik, robotune::SetpointSource::kIk}) {
      problem.controller.setpoints = source;
      const robotune::ChainPipelineSummary s = robotune::run_chain_pipeline(problem, io);
      for (const robotune::ChainCaseSummary& c : s.cases)
        if (c.name == "inverse_dynamics_exact")
          std::cout << "setpoints from " << robotune::choice_name(s.setpoints) << ": inverse dynamics on the exact model, max |q~| = "
                    << *std::max_element(c.max_abs_joint_error.begin(), c.max_abs_joint_error.end()) << " rad\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 15: " << e.what() << "\n";
    return 1;
  }
}
