// 13 — The report of the main job on any robot (issue 13 item 7): run the pipeline on a
// robot file's problem, draw its figures for N joints (gnuplot) and write index.html, as
// `robotune report --problem FILE` does; print each figure's caption, computed from the run.
//   example_13_chain_report [PROBLEM.yaml] [OUT_DIR]   (defaults: the UR5 problem, ./chain_report)
#include <iostream>

#include "robotune/problem/load_problem.hpp"
#include "robotune/report/chain_report.hpp"

int main(int argc, char** argv) {
  try {
    const robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_pick_place.yaml");
    const std::string out = argc > 2 ? argv[2] : "chain_report";
    const robotune::ChainReportResult r = robotune::write_chain_report(
        problem, out, [](const std::string& what) { std::cerr << "example 13: " << what << "\n"; });
    for (const robotune::Figure& f : r.figures) std::cout << f.name << ": " << f.caption << "\n";
    std::cout << "wrote " << r.index << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 13: " << e.what() << "\n";
    return 1;
  }
}
