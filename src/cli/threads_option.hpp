#pragma once
// --threads N on the commands that evaluate tuning costs in parallel (tune, run, bench).

#include <CLI/CLI.hpp>

namespace robotune::cli {

//! Adds --threads N (N >= 1) to `sub`: the threads of one evaluation of a tuning cost (its
//! scenarios, tuning/evaluation_threads.hpp); one per core when not given.
void add_threads_option(CLI::App* sub);

}  // namespace robotune::cli
