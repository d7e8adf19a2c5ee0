// 06 — Write the HTML report of the seed pipeline (figures through gnuplot) to ./report.
#include <iostream>

#include "robotune/problem/load_problem.hpp"
#include "robotune/report/report.hpp"

int main() {
  robotune::ReportSettings settings;
  settings.optimizers = {"LN_BOBYQA", "LD_LBFGS"};
  const robotune::ReportResult r = robotune::write_report(robotune::seed_problem(), "report", settings);
  std::cout << r.figures.size() << " figures, open " << r.index << "\n";
  return 0;
}
