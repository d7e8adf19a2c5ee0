#pragma once
//! How many threads one evaluation of a tuning cost uses for its scenarios (the SCARA's
//! TuningObjective runs scenario s on thread s mod T; each writes only its own slot, so the
//! cost is the same for any T; a robot file's cost does the same through scenario_threads,
//! pipeline/chain_pipeline.hpp). Process-wide: the SCARA's objective reads it when it is
//! made, a robot file's cost at each evaluation; the CLI's --threads sets it.

namespace robotune {

//! 0 (the default): one thread per core (std::thread::hardware_concurrency); n >= 1: n.
void set_evaluation_threads(int threads);

//! The number of threads an objective made now uses (>= 1).
int evaluation_threads();

}  // namespace robotune
