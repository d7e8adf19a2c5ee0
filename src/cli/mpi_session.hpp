#pragma once
// MPI in the CLI. A process runs under a launcher when mpirun or srun (with PMI or PMIx)
// started it: their environment says so. Only then is MPI initialised, so that a plain
// command starts as fast and prints nothing more; in a build without MPI
// (ROBOTUNE_WITH_MPI off) a launcher that started several processes is refused.

#include "robotune/tuning/benchmark.hpp"

namespace robotune::cli {

//! This process's place among the processes the launcher started (rank 0 of 1 without one).
struct MpiWorld {
  int rank = 0, size = 1;
};

//! Initialises MPI in main when the process runs under a launcher; without a launcher it
//! does nothing.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  //! Ends MPI with the command's exit status: finalised after a success, aborted (every rank
  //! stops, mpirun exits with `status`) after a failure, so that no rank waits for one that left.
  void finish(int status);
  ~MpiSession();  //!< finish(0) if finish was not called
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

//! The world MpiSession found.
const MpiWorld& mpi_world();

//! The processes a launcher started when this build cannot share work with them (no MPI): 1
//! when there is no launcher or the build has MPI.
int processes_without_mpi();

#if ROBOTUNE_WITH_MPI
//! The benchmark on every rank of the world (size >= 2): rank 0 hands the planned runs out
//! one at a time to whichever rank asks next, itself included (dynamic load balancing: runs
//! differ a lot in cost), and gathers the rows; its report is that of one run of the whole
//! benchmark (BenchRunner::finish), with wall times its own. Other ranks return an empty
//! report. A SCARA baseline that fails on any rank is rethrown on rank 0 as it would be in
//! one process. `progress` (rank 0) gets a line per finished run.
BenchReport run_bench_on_ranks(const BenchSettings& settings);
#endif

}  // namespace robotune::cli
