#include "robotune/tuning/tuning_run.hpp"

#include <cmath>

#include "robotune/io/csv.hpp"

namespace robotune {

void write_history_csv(const std::string& path, const GainSpace& space, const TuningResult& result) {
  std::vector<std::string> header{"evaluation", "cost", "best_cost", "gradient"};
  for (const FreeParameter& p : space.parameters()) header.push_back(p.name);
  write_csv(path, header, [&](CsvWriter& w) {
    for (const HistoryEntry& h : result.history) {
      w << h.evaluation << h.cost << h.best_cost << (h.gradient ? 1.0 : 0.0);
      for (int j = 0; j < space.size(); ++j)
        w << (space.parameters()[j].log_scale ? std::pow(10.0, h.x(j)) : h.x(j));
      w.end_row();
    }
  });
}

}  // namespace robotune
