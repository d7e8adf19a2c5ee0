#pragma once
//! How many threads one evaluation of a tuning cost uses for its scenarios: both the SCARA's
//! TuningObjective and a robot file's cost run them through scenario_threads
//! (tuning/scenario_terms.hpp: thread w computes the scenarios, or a batch's (point,
//! scenario) pairs, i with i mod T = w, each into its own slot), so the cost is the same for
//! any T. Process-wide: the SCARA's objective reads it when it is made, a robot file's cost
//! at each evaluation; the CLI's --threads sets it.

namespace robotune {

//! 0 (the default): one thread per core (std::thread::hardware_concurrency); n >= 1: n.
void set_evaluation_threads(int threads);

//! The number of threads an objective made now uses (>= 1).
int evaluation_threads();

}  // namespace robotune
