#pragma once
// MPI in the CLI. A process runs under a launcher when mpirun or srun (with PMI or PMIx)
// started it: their environment says so. Only then is MPI initialised, so that a plain
// command starts as fast and prints nothing more; in a build without MPI
// (ROBOTUNE_WITH_MPI off) a launcher that started several processes is refused.

#include <functional>
#include <memory>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/tuning/benchmark.hpp"
#include "robotune/tuning/objective.hpp"

namespace robotune::cli {

//! This process's place among the processes the launcher started (rank 0 of 1 without one).
struct MpiWorld {
  int rank = 0, size = 1;
  bool launched = false;  //!< MPI was initialised: a launcher started this process (any size)
};

//! Initialises MPI in main when the process runs under a launcher; without a launcher it
//! does nothing.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  //! Ends MPI with the command's exit status: finalised after a success, aborted (every rank
  //! stops, mpirun exits with `status`) after a failure, so that no rank waits for one that
  //! left; rank 0, once it has released the others (run_bench_on_ranks, ScenarioRanks),
  //! finalises with any status (an interrupted benchmark exits 130 like one process).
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

//! Rank 0's side of a tuning cost over the ranks (`robotune tune` under mpirun): each
//! evaluation sends its point (or batch of points, or the empty point of the baseline) to
//! every rank, runs the scenarios (or pairs) i with i mod K = 0 here and gathers the terms of
//! the others (i mod K = rank), in order; the cost is then reduced from them as in one
//! process, so cost and gradient are bit-identical for any K. A rank that was stopped
//! (Ctrl-C) makes the evaluation throw Interrupted, one whose scenarios failed to run
//! rethrows its error. When the object ends, the other ranks are released (serve_scenarios
//! returns).
class ScenarioRanks {
 public:
  ScenarioRanks() = default;
  ~ScenarioRanks();
  ScenarioRanks(const ScenarioRanks&) = delete;
  ScenarioRanks& operator=(const ScenarioRanks&) = delete;
  //! The distributor for ChainPipelineIo, ChainTuningCostOptions (make_chain_tuning_cost) or
  //! the SCARA's TuningObjective.
  ScenarioDistributor distributor();
};

//! What a rank other than 0 computes of a tuning cost's evaluations: the terms of listed
//! scenarios at a point, with or without the gradient, of a cost of `scenarios` scenarios on
//! points of `dimension` coordinates (the same cost as rank 0's: built from the same problem).
struct ScenarioService {
  int dimension = 0;
  int scenarios = 0;
  std::function<std::vector<ScenarioTerm>(const Eigen::VectorXd& x, const std::vector<int>& indices, bool gradient)>
      terms;
};

//! The service of a robot file's tuning cost and of the SCARA's, each made without a baseline
//! of its own (ChainTuningCostOptions::baseline false, TuningObjective::terms_only): rank 0
//! sends the baseline's scenarios too (an empty point) and adds the failure penalty itself.
ScenarioService scenario_service(std::shared_ptr<const ChainTuningCost> cost);
ScenarioService scenario_service(std::shared_ptr<const TuningObjective> objective);

//! A rank other than 0: builds its service with `make_service` and computes its share of
//! every evaluation rank 0 sends, on evaluation_threads() threads, until rank 0's
//! ScenarioRanks ends. A service it cannot build answers every evaluation with that error
//! (rank 0 reports it, as its own when rank 0 failed alike), so it never leaves rank 0
//! waiting.
void serve_scenarios(const std::function<ScenarioService()>& make_service);
#endif

}  // namespace robotune::cli
