#pragma once
//! How many threads one evaluation of a tuning cost uses for its scenarios (the SCARA's
//! TuningObjective runs scenario s on thread s mod T; each writes only its own slot, so the
//! cost is the same for any T). Process-wide, read when an objective is made: the CLI's
//! --threads sets it.

namespace robotune {

//! 0 (the default): one thread per core (std::thread::hardware_concurrency); n >= 1: n.
void set_evaluation_threads(int threads);

//! The number of threads an objective made now uses (>= 1).
int evaluation_threads();

}  // namespace robotune
