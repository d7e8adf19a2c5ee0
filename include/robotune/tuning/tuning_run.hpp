#pragma once
//! Outputs of a tuning run.

#include <string>

#include "robotune/tuning/optimizer.hpp"

namespace robotune {

//! history.csv: evaluation, cost, best_cost, gradient, then one column per free gain
//! (the gain's value, not its log).
void write_history_csv(const std::string& path, const GainSpace& space, const TuningResult& result);

}  // namespace robotune
