// robotune tune: gain tuning with NLopt or Ipopt; Ctrl-C stops cleanly with the best so far.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "chain_commands.hpp"
#include "common.hpp"
#include "mpi_session.hpp"
#include "threads_option.hpp"
#include "robotune/error.hpp"
#include "robotune/tuning/box_minimizer.hpp"
#include "robotune/tuning/free_gain_list.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/report/figures.hpp"
#include "robotune/tuning/gains_file.hpp"
#include "robotune/tuning/sweeps.hpp"
#include "robotune/tuning/optimizer.hpp"
#include "robotune/tuning/tuning_run.hpp"

namespace robotune::cli {
namespace {

struct TuneOptions {
  std::string optimizer, free, problem, out = "out";
  int max_evals = -1;  // -1: the problem's
  int seed = -1;
  bool json = false, constraints = false, plot = false, progress = false, evaluate = false;
  int sweep = 0;
};

nlohmann::json gains_json(const ControllerGains<double, 4>& g) {
  return {{"kp", to_json(g.kp)}, {"kd", to_json(g.kd)}, {"rho", g.rho}, {"eps", g.eps},
          {"p_scale", g.p_scale}};
}

// --evaluate: the tuning cost J and its exact gradient ∂J/∂x at the start (the controller
// section's gains), in the optimizer's coordinates (log10 of the gains on a log scale);
// nothing is optimized or written. Doubles print with 17 digits (exact round trip).
int print_cost(const TuneOptions& o, double cost, const Eigen::VectorXd& gradient, const std::vector<std::string>& free,
               int scenarios, double wall_time_s) {
  nlohmann::json j;
  j["cost"] = cost;
  j["gradient"] = std::vector<double>(gradient.data(), gradient.data() + gradient.size());
  j["free"] = free;
  j["scenarios"] = scenarios;
  j["ranks"] = mpi_world().size;
  j["wall_time_s"] = wall_time_s;
  if (o.json) {
    print_json(j);
  } else {
    std::cout << std::setprecision(17) << "cost " << cost << " over " << scenarios << " scenario(s)\n";
    for (std::size_t k = 0; k < free.size(); ++k)
      std::cout << "  dJ/d" << free[k] << " = " << gradient(static_cast<Eigen::Index>(k)) << "\n";
  }
  return kExitOk;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

#if ROBOTUNE_WITH_MPI
// Under a launcher: a rank other than 0 serves the scenario terms of the service `make` builds
// until rank 0 is done (true: the command is over); rank 0 gets the distributor of its
// evaluations, over the ranks that `ranks` keeps until the tuning ends. Without a launcher:
// nothing (false).
bool serve_or_distribute(const std::function<ScenarioService()>& make, std::optional<ScenarioRanks>& ranks,
                         ScenarioDistributor& distributor) {
  if (!mpi_world().launched) return false;
  if (mpi_world().rank != 0) {
    serve_scenarios(make);
    return true;
  }
  ranks.emplace();
  distributor = ranks->distributor();
  return false;
}
#endif

// A robot file's problem: the main job's tuning (plan, CLIK, then NLopt on the tuning
// section's cost; neither the three cases nor the identification run). Under mpirun every
// rank builds the same tuning cost, the others without a baseline; rank 0 runs the optimizer
// and each evaluation's scenarios, the baseline's included, are shared over all ranks
// (mpi_session.hpp), the others serve until it ends.
int run_chain_tune(const TuneOptions& o, Problem problem) {
  reject_options("tune", problem,
                 {{"--constraints", o.constraints, "a robot file's tuning takes the effort limits as a penalty"},
                  {"--sweep", o.sweep > 0, "cost sweeps are the SCARA's so far"},
                  {"--progress", o.progress, "a robot file's tuning reports its stages only"}});
  // Without NLopt built in: the chain tuner says so before any work (tuning/box_minimizer.hpp).
  if (!problem.has_tuning_section)
    throw Error("tune: " + problem.source + " has no tuning section (see problems/ur5_pick_place.yaml)");
  if (!o.free.empty())
    problem.tuning.free = parse_free_list(o.free, problem.tuning.free, problem.tuning.controller, problem.chain.dof);
  if (!o.optimizer.empty()) problem.tuning.optimizer = o.optimizer;
  if (o.max_evals > 0) problem.tuning.max_evaluations = o.max_evals;
  if (o.seed >= 0) problem.tuning.seed = static_cast<unsigned>(o.seed);
  if (!o.evaluate) check_box_algorithm(problem.tuning.optimizer, problem.source + ": ");
  ScenarioDistributor distributor;
#if ROBOTUNE_WITH_MPI
  std::optional<ScenarioRanks> ranks;
  const auto terms_only = [&problem] {
    ChainTuningCostOptions options;
    options.baseline = false;  // rank 0 spreads the baseline's scenarios too
    return scenario_service(make_chain_tuning_cost(problem, options));
  };
  if (serve_or_distribute(terms_only, ranks, distributor)) return kExitOk;
#endif
  if (o.evaluate) {
    const auto start = std::chrono::steady_clock::now();
    ChainTuningCostOptions options;
    options.distributor = distributor;
    const std::unique_ptr<ChainTuningCost> cost = make_chain_tuning_cost(problem, options);
    Eigen::VectorXd gradient;
    const double j = cost->evaluate(cost->start(), &gradient);
    return print_cost(o, j, gradient, cost->names(), cost->scenarios(), seconds_since(start));
  }
  ChainCommandStages stages;
  stages.last = ChainStage::kTune;
  stages.plot = o.plot;
  stages.scenario_distributor = distributor;
  const ChainCommandResult r = run_chain_command("tune", problem, o.out, o.json, stages);
  const ChainPipelineSummary& s = r.summary;
  const std::string history = r.file("history.csv");
  if (o.json) {
    nlohmann::json j = chain_summary_json(s)["tune"];
    j["robot"] = chain_summary_json(s)["robot"];
    j["improvement"] = s.tune_baseline_cost > 0 ? s.tune_tuned_cost / s.tune_baseline_cost : 1.0;
    j["failed_evaluations"] = s.tune_failed;
    j["free"] = s.tune_gain_names;
    j["history_file"] = history;
    if (o.plot) j["figures"] = r.figures;
    print_json(j);
  } else {
    std::cout << s.brief_report() << "wrote " << history << "\n";
  }
  if (s.tune_status == TuningStatus::kInterrupted) {
    std::cerr << "robotune tune: interrupted by " << stop_signal_name() << " after " << s.tune_history.size()
              << " evaluations; kept the best gains found so far (cost " << s.tune_tuned_cost << ")" << std::endl;
    return kExitInterrupted;
  }
  return kExitOk;
}

int run_tune(const TuneOptions& o) {
  if (o.evaluate && (o.plot || o.sweep > 0 || o.constraints || o.progress))
    throw Error("tune --evaluate: prints the cost at the start; --plot, --sweep, --constraints and --progress "
                "belong to a tuning run");
  Problem problem = load_problem_option(o.problem, true);
  if (problem.robot.file) return run_chain_tune(o, problem);
  if (!o.free.empty())
    problem.tuning.free = parse_free_list(o.free, problem.tuning.free, problem.tuning.controller);
  // Under mpirun rank 0 runs the optimizer (and the cost sweeps) and every evaluation's
  // scenarios are shared over all ranks; the others only compute scenario terms until it ends.
  const std::string name = o.optimizer.empty() ? problem.tuning.optimizer : o.optimizer;
  std::unique_ptr<Optimizer> optimizer;
  if (!o.evaluate) optimizer = make_optimizer(name);  // an unknown name fails on every rank alike
  ScenarioDistributor distributor;
#if ROBOTUNE_WITH_MPI
  std::optional<ScenarioRanks> ranks;
  const auto terms_only = [&problem] {
    return scenario_service(std::shared_ptr<const TuningObjective>(TuningObjective::terms_only(problem)));
  };
  if (serve_or_distribute(terms_only, ranks, distributor)) return kExitOk;
#endif
  if (o.evaluate) {
    const auto start = std::chrono::steady_clock::now();
    TuningObjective objective(problem, distributor);
    const GainSpace& space = objective.space();
    const TuningEvaluationResult r = objective.evaluate_with_gradient(space.to_x(space.baseline()));
    std::vector<std::string> free;
    for (const FreeParameter& p : space.parameters()) free.push_back(p.name);
    return print_cost(o, r.cost, r.gradient, free, objective.scenario_count(), seconds_since(start));
  }
  TuningSettings settings;
  settings.max_evaluations = o.max_evals > 0 ? o.max_evals : problem.tuning.max_evaluations;
  settings.seed = o.seed >= 0 ? static_cast<unsigned>(o.seed) : problem.tuning.seed;
  settings.constraints = o.constraints || problem.tuning.constraint == TuningConstraint::kInequality;
  OutputFolder out(o.out, "tune");  // writable and locked before any simulation

  // The stop handlers are installed in main(), before this point: a signal during the
  // baseline simulations below ends the run with status 130 and writes nothing.
  TuningObjective objective(problem, distributor);
  // --progress: one line per evaluation, also when stderr is not a terminal; on a
  // terminal the line is rewritten in place.
  const bool terminal = stderr_is_terminal();
  if (o.progress || terminal)
    objective.on_evaluation = [&](const TuningEvaluationResult&) {
      std::cerr << (o.progress ? "" : "\r") << "robotune tune: " << name << " simulation "
                << objective.simulations() << "/" << settings.max_evaluations << ", best cost "
                << std::setprecision(5) << objective.best_cost() << (o.progress ? "\n" : "   ")
                << std::flush;
    };
  const TuningResult result = optimizer->minimize(objective, settings);
  if (terminal && !o.progress) std::cerr << "\n";
  const bool interrupted = result.status == TuningStatus::kInterrupted || stop_requested();
  if (!std::isfinite(result.best_cost))
    throw NumericalFailure("tune: no evaluation gave a finite cost (best cost " +
                           std::to_string(result.best_cost) + "); nothing was written");

  const std::string gains_path = out.final_path("gains.yaml");
  const std::string history_path = out.final_path("history.csv");
  GainsFile file;
  file.problem = problem_reference(problem.source, gains_path);
  file.problem_hash = problem.content_hash;
  file.controller = problem.tuning.controller;
  file.optimizer = name;
  file.baseline_cost = result.baseline_cost;
  file.tuned_cost = result.best_cost;
  file.gains = result.best_gains;

  nlohmann::json j;
  std::vector<CostSweep> sweeps;
  if ((o.sweep > 0 || o.plot) && !interrupted) {
    sweeps = cost_sweeps(objective, result.best_x, o.sweep > 0 ? o.sweep : 15);
    if (stop_requested()) sweeps.clear();  // cut short: not written
  }
  write_gains_file(out.stage("gains.yaml"), file);
  write_history_csv(out.stage("history.csv"), objective.space(), result);
  if (!sweeps.empty()) {
    write_sweeps_csv(out.stage("sweep.csv"), sweeps);
    j["sweep_file"] = out.final_path("sweep.csv");
    if (o.plot) {
      std::vector<Figure> all = plot_tuning(out.staging_dir(), {result});
      for (Figure& f : plot_sweeps(out.staging_dir(), sweeps)) all.push_back(f);
      std::vector<std::string> figures = figure_files(all);
      for (std::string& f : figures) f = out.published(f);
      j["figures"] = figures;
    }
  }
  out.commit(true);  // an interrupted tune keeps the best gains found so far
  if (interrupted)
    std::cerr << "robotune tune: interrupted by " << stop_signal_name() << " after "
              << result.simulations << " simulations; kept the best gains so far (cost "
              << std::setprecision(10) << result.best_cost << ") in " << gains_path << std::endl;
  j["optimizer"] = name;
  j["status"] = choice_name(interrupted ? TuningStatus::kInterrupted : result.status);
  j["message"] = result.message;
  j["baseline_cost"] = result.baseline_cost;
  j["tuned_cost"] = result.best_cost;
  j["improvement"] = result.baseline_cost > 0 ? result.best_cost / result.baseline_cost : 1.0;
  j["simulations"] = result.simulations;
  j["gradient_evaluations"] = result.gradient_evaluations;
  j["failed_evaluations"] = result.failed_evaluations;
  if (!result.failure_note.empty()) j["failure_note"] = result.failure_note;
  j["wall_time_s"] = result.wall_time_s;
  j["gains"] = gains_json(result.best_gains);
  j["free"] = nlohmann::json::array();
  for (const FreeParameter& p : objective.space().parameters()) j["free"].push_back(p.name);
  j["scenarios"] = objective.scenario_count();
  j["gains_file"] = gains_path;
  j["history_file"] = history_path;
  if (o.json) {
    print_json(j);
  } else {
    std::cout << result.brief_report() << "\n"
              << "gains: kp = [" << result.best_gains.kp.transpose() << "], kd = ["
              << result.best_gains.kd.transpose() << "], rho = " << result.best_gains.rho
              << ", eps = " << result.best_gains.eps << "\nwrote " << gains_path << " and "
              << history_path << "\n";
  }
  if (interrupted) return kExitInterrupted;
  return kExitOk;
}

}  // namespace

void register_tune(CLI::App& app) {
  auto o = std::make_shared<TuneOptions>();
  std::string names;
  for (const auto& n : optimizer_names()) names += (names.empty() ? "" : ", ") + n;
  CLI::App* sub = app.add_subcommand(
      "tune",
      "Tune the controller gains against the problem's tuning cost (its tuning section:\n"
      "free gains and bounds, scenario set, evaluation settings). Writes gains.yaml (for\n"
      "simulate --gains) and history.csv; prints baseline_cost, tuned_cost, simulations,\n"
      "gradient_evaluations, wall_time_s, status and the gains. Ctrl-C stops cleanly and\n"
      "still writes the best gains found so far (exit 130).");
  sub->add_option("--optimizer", o->optimizer, "one of: " + names + " (default: the problem's)");
  sub->add_option("--free", o->free,
                  "free gains, e.g. kp,kd,rho,eps (kp/kd: one per joint; kp_shared, kp1..kpN, "
                  "p_scale also)");
  sub->add_option("--max-evals", o->max_evals, "simulation budget (default: the problem's)")
      ->check(CLI::Range(1, 1000000000));
  sub->add_option("--seed", o->seed, "seed of the global optimizers' randomness")
      ->check(CLI::Range(0, 1000000000));
  sub->add_flag("--progress", o->progress,
                "print one progress line per simulation on stderr (also when it is not a "
                "terminal)");
  sub->add_flag("--constraints", o->constraints,
                "take peak |u| <= tau_max as inequalities where the solver can (else a penalty)");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->add_flag("--evaluate", o->evaluate,
                "print the tuning cost and its exact gradient at the controller section's gains (JSON: cost, "
                "gradient, free, scenarios, ranks); optimize and write nothing. Under mpirun the "
                "scenarios are shared over the ranks");
  add_threads_option(sub);
  sub->add_option("--sweep", o->sweep,
                  "write sweep.csv: N-point 1-D cost sweeps through the tuned gains")
      ->check(CLI::Range(3, 1000));
  sub->add_flag("--plot", o->plot,
                "also write the convergence and sweep figures (PNG and SVG; sweeps of 15 points)");
  sub->callback([o] {
    const int rc = run_tune(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
