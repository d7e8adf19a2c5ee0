// 10 — The whole pipeline on a URDF (issue 13): a problem written for robots/ur5.urdf
// (plan, CLIK on the pose task, the three control cases, identification, the closed loop
// on the identified model and a short tuning), run by the same library call as
// `robotune run --problem FILE`, and its summary printed.
//   example_10_urdf_pipeline [PROBLEM.yaml]      (run from the source tree)
#include <iostream>

#include "robotune/error.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

namespace {
// The problem as a file would hold it; paths are relative to `kSource`'s folder.
const char* kSource = "problems/example_10_ur5_urdf.yaml";
const char* kProblem = R"(
name: example_10_ur5_urdf
robot: {file: ../robots/ur5.urdf}
plant: {payload: 2.0, payload_com: [0, 0, 0.05]}
trajectory:
  task: pose
  q_start: [0, -1.2, 1.4, -1.77, -1.57, 0]
  anticipation: 0.1
  duration: 2.0
  waypoints:
    - {p: [-0.50, -0.15, 0.35], rpy: [pi, 0, pi/2], t: 0.0}
    - {p: [-0.45, 0.10, 0.30], rpy: [pi, 0, pi], t: 1.0}
    - {p: [-0.50, 0.20, 0.35], t: 1.6}
simulation: {duration: 2.0}
identification: {duration: 4.0, validation_duration: 2.0}
tuning: {controller: robust, max_evaluations: 15}
)";
}  // namespace

int main(int argc, char** argv) {
  try {
    const robotune::Problem problem =
        argc > 1 ? robotune::load_problem(argv[1]) : robotune::parse_problem(kProblem, kSource);
    robotune::ChainPipelineIo io;  // no files; progress on stderr
    io.progress = [](const std::string& what) { std::cerr << "example 10: " << what << "\n"; };
    const robotune::ChainPipelineSummary s = robotune::run_chain_pipeline(problem, io);
    std::cout << s.brief_report();
    // What a caller reads from the summary: the CLIK's accuracy and the tuning's gain.
    std::cout << "CLIK position error " << s.clik_max_position_error << " m; tuned cost / baseline "
              << s.tune_tuned_cost / s.tune_baseline_cost << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 10: " << e.what() << "\n";
    return 1;
  }
}
