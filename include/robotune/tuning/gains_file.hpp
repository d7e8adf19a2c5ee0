#pragma once
//! Gains files: the tuned gains and what they were tuned on, so that
//! `robotune simulate --gains FILE` evaluates exactly what the tuner optimized.
//!
//!   problem: <seed>            # or the problem file: absolute, or relative to this file
//!   problem_hash: 0123abcd…    # Problem::content_hash of what was tuned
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
  ControllerType controller = ControllerType::kRobust;
  std::string optimizer;
  double baseline_cost = 0.0, tuned_cost = 0.0;
  ControllerGains<double, 4> gains;
  std::string problem_hash;  //!< Problem::content_hash; empty in files written before it existed
};

//! Loads a gains file; `problem` is resolved against the gains file's folder.
GainsFile load_gains_file(const std::string& path);
//! `problem_path` as a gains file at `gains_path` names it: relative to the gains file's
//! folder (absolute when no relative path exists); "<seed>" unchanged.
std::string problem_reference(const std::string& problem_path, const std::string& gains_path);
//! Parses gains-file text; `path` names it in errors.
GainsFile parse_gains(const std::string& text, const std::string& path);
//! Writes the file through a YAML emitter (every string quoted as YAML needs); `file.problem`
//! is written as given (see problem_reference).
void write_gains_file(const std::string& path, const GainsFile& file);

}  // namespace robotune
