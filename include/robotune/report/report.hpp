#pragma once
//! The HTML report of a whole run: the seed pipeline (plan, CLIK, the three control cases,
//! identification, tuning with several optimizers and the 1-D sweeps), its figures, and an
//! index.html that shows every figure with a caption and the run's metrics.

#include <functional>
#include <string>
#include <vector>

#include "robotune/problem/problem.hpp"
#include "robotune/report/figures.hpp"

namespace robotune {

struct ReportSettings {
  std::vector<std::string> optimizers{"LN_BOBYQA", "LN_COBYLA", "LD_LBFGS", "ipopt"};
  int sweep_points = 21;
  std::function<void(const std::string&)> progress;
};

struct ReportResult {
  std::vector<Figure> figures;
  std::string index;  //!< path of index.html
};

ReportResult write_report(const Problem& problem, const std::string& dir,
                          const ReportSettings& settings);

}  // namespace robotune
