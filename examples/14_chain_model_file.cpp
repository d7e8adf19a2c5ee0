// 14 — Model files of any robot (issue 13 item 5): identify the UR5's plant (which carries a
// 3 kg part its nominal model does not know), write the identified model file, and run the
// controller on it by setting controller.model to that file, as `robotune identify` and
// `robotune simulate --model FILE` do.
//   example_14_chain_model_file [PROBLEM.yaml] [OUT_DIR]   (defaults: the UR5 problem, ./chain_model)
#include <filesystem>
#include <iostream>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_pick_place.yaml");
    const std::string out = argc > 2 ? argv[2] : "chain_model";
    std::filesystem::create_directories(out);
    robotune::ChainPipelineIo io;
    io.stage = [&](const std::string& name) { return out + "/" + name; };  // write straight into `out`
    io.last_stage = robotune::ChainStage::kIdentify;
    io.all_stages = false;
    io.identification_closed_loop = false;
    robotune::run_chain_pipeline(problem, io);
    const std::string model = out + "/identified.yaml";
    std::cout << "wrote " << model << "\n";

    io.stage = nullptr;  // nothing more to write
    io.last_stage = robotune::ChainStage::kSimulate;
    const robotune::ChainPipelineSummary nominal = robotune::run_chain_pipeline(problem, io);
    problem.controller.model = model;
    const robotune::ChainPipelineSummary identified = robotune::run_chain_pipeline(problem, io);
    for (std::size_t c = 0; c < nominal.cases.size(); ++c)
      std::cout << nominal.cases[c].name << ": cost " << nominal.cases[c].cost << " on the nominal model, "
                << identified.cases[c].cost << " on " << identified.controller_model << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 14: " << e.what() << "\n";
    return 1;
  }
}
