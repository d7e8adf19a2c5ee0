#pragma once
//! The gain-tuning benchmark: every problem of a suite (problem files with a tuning
//! section) × every optimizer × several starts (start 0: the baseline gains; start s ≥ 1:
//! a point drawn uniformly in the box of optimizer coordinates from the seed s).
//! A run succeeds when its final cost is within 1 % of the best cost known for its
//! problem (the best of the whole benchmark).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "robotune/tuning/optimizer.hpp"

namespace robotune {

struct BenchSettings {
  std::vector<std::string> problems;    //!< problem files
  std::vector<std::string> optimizers;  //!< names for make_optimizer
  int starts = 2;
  int max_evaluations = 0;              //!< 0: each problem's own budget
  //! A deterministic slice of the benchmark (a job array's task): shard `shard` of `shards`
  //! runs the planned runs whose index k (0-based, in the order of the whole benchmark:
  //! problem, optimizer, start) has k mod shards = shard − 1. 1 of 1: every run.
  int shard = 1, shards = 1;
  std::function<void(const std::string&)> progress;  //!< one line per finished run
};

struct BenchRun {
  std::size_t index = 0;  //!< its place among the whole benchmark's planned runs
  std::string problem, optimizer;
  int start = 0;
  double baseline_cost = 0.0, final_cost = 0.0;
  int simulations = 0, gradient_evaluations = 0;
  double wall_time_s = 0.0;
  bool success = false;
  TuningStatus status = TuningStatus::kSuccess;
  std::string message;  //!< the solver's or the cost's words where the run failed
  std::vector<HistoryEntry> history;
};

//! An optimizer the benchmark could not run on a problem, and why.
struct BenchNotRun {
  std::string problem, optimizer, reason;
};

struct BenchReport {
  std::vector<BenchRun> runs;
  std::vector<BenchNotRun> not_run;  //!< e.g. a robot file's problem that fails
  std::vector<std::pair<std::string, double>> best_known;  //!< per problem
  double wall_time_s = 0.0;
  bool interrupted = false;        //!< a stop request (SIGINT, SIGTERM) cut the run short
  std::string interrupted_by;      //!< "SIGINT", "SIGTERM"
  std::size_t planned_runs = 0;    //!< problems × optimizers × starts (of this shard)
  int shard = 1, shards = 1;       //!< the slice these runs are (1 of 1: the whole benchmark)
};

//! The problem files of `dir` that have a tuning section, sorted by name: the SCARA's and
//! those whose robot is a file. A robot file's problem is tuned by the main job's tuning
//! stage (run_chain_pipeline), with the derivative-free and the gradient-based optimizers
//! (the exact gradient: ChainTuningCost). Its `simulations` column counts cost evaluations
//! (each runs every scenario), as the SCARA's does.
std::vector<std::string> bench_suite(const std::string& dir);

//! Whether `optimizer` runs on `problem` in the benchmark: every optimizer on the SCARA's
//! problems; on a robot file's, those of its tuning (box_minimizer.hpp: derivative-free and
//! gradient-based).
bool bench_runs_optimizer(const Problem& problem, const std::string& optimizer);

//! One run the benchmark plans: its index in the order of the whole benchmark (problem,
//! optimizer, start), the problem's place in BenchSettings::problems, the optimizer, the start.
struct BenchPlannedRun {
  std::size_t index = 0, problem = 0;
  std::string optimizer;
  int start = 0;
  bool robot_file = false;  //!< a robot file's problem (its runs cost most: the main job's tuning)
};

//! What one planned run gave: its row; or its problem's failure (a robot file's problem
//! that fails fails for every optimizer and start: reported once); or nothing, when a stop
//! request cut it short before it had a row.
struct BenchOutcome {
  enum Kind { kRun, kProblemFailed, kStopped } kind = kStopped;
  BenchRun run;          //!< kRun: success is set by BenchRunner::finish
  BenchNotRun not_run;   //!< kProblemFailed
};

//! Runs the benchmark's planned runs one at a time, in any order and any subset (a shard, the
//! runs an MPI rank is handed), with the same result for each run as in one run of the whole
//! benchmark: a SCARA problem's objective (its baseline simulations) is built on its first run
//! here and kept; every run starts from its own seed.
class BenchRunner {
 public:
  explicit BenchRunner(const BenchSettings& settings);  //!< loads every problem
  ~BenchRunner();
  BenchRunner(const BenchRunner&) = delete;
  BenchRunner& operator=(const BenchRunner&) = delete;

  //! Every run of the whole benchmark (all shards), in order.
  const std::vector<BenchPlannedRun>& plan() const;
  //! The optimizers that do not run on a problem (a robot file's), one entry each.
  std::vector<BenchNotRun> skipped() const;
  //! Runs plan()[index]. Throws what a SCARA problem's baseline throws (it stops the benchmark).
  BenchOutcome run(std::size_t index);
  //! The progress line of an outcome ("problem optimizer start s: status, cost c in n simulations").
  std::string progress_line(const BenchOutcome& outcome) const;
  //! Orders the report's runs and entries as one run of the whole benchmark, and sets the best
  //! known costs and each run's success over its runs.
  void finish(BenchReport& report) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Adds an outcome to a report: its row, or its problem's failure once (an entry already
//! listed is not repeated).
void add_outcome(BenchOutcome outcome, BenchReport& report);

//! Throws Error when `report` has no run and was not interrupted, with the reasons of its
//! not-run entries (`who`: the command, `problems`: how many the suite has).
void check_bench_ran(const BenchReport& report, std::size_t problems, const std::string& who);

//! An outcome as text (JSON with every number as computed) and back, for messages between
//! processes; `where` names the source in errors.
std::string bench_outcome_text(const BenchOutcome& outcome);
BenchOutcome bench_outcome_from_text(const std::string& text, const std::string& where);

//! The runs the benchmark plans: per problem, the optimizers that run on it × starts (those
//! of settings.shard only).
std::size_t bench_planned_runs(const BenchSettings& settings);

//! Runs the benchmark (settings.shard of settings.shards). Its rows are in the order of the
//! planned runs; success compares each final cost with the best of the runs made (for a
//! shard: of its own; merge_bench_shards compares over all shards).
BenchReport run_bench(const BenchSettings& settings);

//! Writes a shard's runs, with their histories and the settings that planned them, to
//! `path` (JSON, every number as it was computed: the shard file of `robotune bench --shard`).
void write_bench_shard(const std::string& path, const BenchSettings& settings, const BenchReport& report);

//! The benchmark that the shard files `paths` (write_bench_shard: every shard of the same
//! benchmark, once) make together: the runs in the order of one run of the whole benchmark,
//! the best known cost and the success of every run over all of them. Its outputs
//! (write_bench_outputs) equal those of one run except the wall times. The wall time is the
//! longest shard's; a shard stopped by a signal makes the merge interrupted. Throws Error
//! naming the file for a file that is missing or not a shard file, shards of different
//! benchmarks, a shard given twice, or a missing shard.
BenchReport merge_bench_shards(const std::vector<std::string>& paths);

//! Writes bench.csv (problem, optimizer, start, final_cost, simulations,
//! gradient_evaluations, wall_time_s, success, then baseline_cost, status, message), bench.md, and
//! the convergence figure bench_convergence.png/.svg (best cost so far, relative to the
//! best known, against simulations, start 0 of every optimizer, one panel per problem).
std::vector<std::string> write_bench_outputs(const std::string& dir, const BenchReport& report,
                                             bool figure);

}  // namespace robotune
