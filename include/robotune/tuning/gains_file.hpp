#pragma once
//! Gains files: the tuned gains and what they were tuned on, so that
//! `robotune simulate --gains FILE` evaluates exactly what the tuner optimized.
//!
//!   problem: <seed>            # or the problem file's path
//!   controller: robust
//!   optimizer: LN_BOBYQA
//!   baseline_cost: …
//!   tuned_cost: …
//!   gains: {kp: [4], kd: [4], rho: …, eps: …, p_scale: …}

#include <string>

#include "robotune/control/controllers.hpp"

namespace robotune {

struct GainsFile {
  std::string problem = "<seed>";
  std::string controller = "robust";
  std::string optimizer;
  double baseline_cost = 0.0, tuned_cost = 0.0;
  ControllerGains<double, 4> gains;
};

GainsFile load_gains_file(const std::string& path);
//! Parses gains-file text; `path` names it in errors.
GainsFile parse_gains(const std::string& text, const std::string& path);
void write_gains_file(const std::string& path, const GainsFile& file);

}  // namespace robotune
