#pragma once
//! The gain-tuning benchmark: every problem of a suite (problem files with a tuning
//! section) × every optimizer × several starts (start 0: the baseline gains; start s ≥ 1:
//! a point drawn uniformly in the box of optimizer coordinates from the seed s).
//! A run succeeds when its final cost is within 1 % of the best cost known for its
//! problem (the best of the whole benchmark).

#include <functional>
#include <string>
#include <vector>

#include "robotune/tuning/optimizer.hpp"

namespace robotune {

struct BenchSettings {
  std::vector<std::string> problems;    //!< problem files
  std::vector<std::string> optimizers;  //!< names for make_optimizer
  int starts = 2;
  int max_evaluations = 0;              //!< 0: each problem's own budget
  std::function<void(const std::string&)> progress;  //!< one line per finished run
};

struct BenchRun {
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
  std::size_t planned_runs = 0;    //!< problems × optimizers × starts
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

//! The runs the benchmark plans: per problem, the optimizers that run on it × starts.
std::size_t bench_planned_runs(const BenchSettings& settings);

BenchReport run_bench(const BenchSettings& settings);

//! Writes bench.csv (problem, optimizer, start, final_cost, simulations,
//! gradient_evaluations, wall_time_s, success, then baseline_cost, status, message), bench.md, and
//! the convergence figure bench_convergence.png/.svg (best cost so far, relative to the
//! best known, against simulations, start 0 of every optimizer, one panel per problem).
std::vector<std::string> write_bench_outputs(const std::string& dir, const BenchReport& report,
                                             bool figure);

}  // namespace robotune
