#include "robotune/tuning/sweeps.hpp"

#include <algorithm>
#include <cmath>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"

namespace robotune {

std::vector<CostSweep> cost_sweeps(const TuningObjective& objective, const Eigen::VectorXd& x,
                                   int points) {
  if (points < 3) throw Error("sweeps: at least 3 points per gain");
  const GainSpace& space = objective.space();
  const Eigen::VectorXd lo = space.lower(), hi = space.upper();
  std::vector<CostSweep> out;
  for (int j = 0; j < space.size(); ++j) {
    const FreeParameter& p = space.parameters()[j];
    CostSweep s;
    s.gain = p.name;
    std::vector<double> coords;
    for (int k = 0; k < points; ++k) coords.push_back(lo(j) + (hi(j) - lo(j)) * k / (points - 1));
    coords.push_back(x(j));
    std::sort(coords.begin(), coords.end());
    for (double c : coords) {
      Eigen::VectorXd xs = x;
      xs(j) = c;
      const double value = p.log_scale ? std::pow(10.0, c) : c;
      const double cost = objective.evaluate_gains(space.to_gains(xs.data())).cost;
      s.values.push_back(value);
      s.costs.push_back(cost);
      if (c == x(j)) {
        s.optimum = value;
        s.optimum_cost = cost;
      }
    }
    out.push_back(s);
  }
  return out;
}

void write_sweeps_csv(const std::string& path, const std::vector<CostSweep>& sweeps) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "gain,value,cost,optimum\n";
    for (const CostSweep& s : sweeps)
      for (std::size_t k = 0; k < s.values.size(); ++k)
        out << s.gain << "," << s.values[k] << "," << s.costs[k] << ","
            << (s.values[k] == s.optimum ? 1 : 0) << "\n";
  });
}

}  // namespace robotune
