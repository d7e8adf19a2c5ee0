// robotune tune: gain tuning with NLopt or Ipopt; Ctrl-C stops cleanly with the best so far.

#include <csignal>
#include <iomanip>
#include <iostream>
#include <memory>

#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/csv.hpp"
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
  bool json = false, constraints = false, plot = false;
  int sweep = 0;
};

extern "C" void on_sigint(int) { request_tuning_stop(); }

nlohmann::json gains_json(const ControllerGains<double, 4>& g) {
  return {{"kp", to_json(g.kp)}, {"kd", to_json(g.kd)}, {"rho", g.rho}, {"eps", g.eps},
          {"p_scale", g.p_scale}};
}

int run_tune(const TuneOptions& o) {
  Problem problem = load_problem_option(o.problem);
  if (!o.free.empty())
    problem.tuning.free = parse_free_list(o.free, problem.tuning.free, problem.tuning.controller);
  if (o.max_evals != -1 && o.max_evals < 1) throw Error("--max-evals must be >= 1");
  TuningSettings settings;
  settings.max_evaluations = o.max_evals > 0 ? o.max_evals : problem.tuning.max_evaluations;
  settings.seed = o.seed >= 0 ? static_cast<unsigned>(o.seed) : problem.tuning.seed;
  settings.constraints = o.constraints || problem.tuning.constraint == "inequality";
  const std::string name = o.optimizer.empty() ? problem.tuning.optimizer : o.optimizer;
  std::unique_ptr<Optimizer> optimizer = make_optimizer(name);

  TuningObjective objective(problem);
  const bool progress = stderr_is_terminal();
  if (progress)
    objective.on_evaluation = [&](const TuningEvaluationResult&) {
      std::cerr << "\rrobotune tune: " << name << " simulation " << objective.simulations() << "/"
                << settings.max_evaluations << ", best cost " << std::setprecision(5)
                << objective.best_cost() << "   " << std::flush;
    };
  clear_tuning_stop();
  auto previous = std::signal(SIGINT, on_sigint);
  const TuningResult result = optimizer->minimize(objective, settings);
  std::signal(SIGINT, previous);
  if (progress) std::cerr << "\n";

  ensure_directory(o.out);
  const std::string gains_path = join_path(o.out, "gains.yaml");
  const std::string history_path = join_path(o.out, "history.csv");
  GainsFile file;
  file.problem = problem.source;
  file.controller = problem.tuning.controller;
  file.optimizer = name;
  file.baseline_cost = result.baseline_cost;
  file.tuned_cost = result.best_cost;
  file.gains = result.best_gains;
  write_gains_file(gains_path, file);
  write_history_csv(history_path, objective.space(), result);

  nlohmann::json j;
  if (o.sweep > 0 || o.plot) {
    const std::vector<CostSweep> sweeps = cost_sweeps(objective, result.best_x, o.sweep > 0 ? o.sweep : 15);
    const std::string sweep_path = join_path(o.out, "sweep.csv");
    write_sweeps_csv(sweep_path, sweeps);
    j["sweep_file"] = sweep_path;
    if (o.plot) {
      std::vector<std::string> figures;
      std::vector<Figure> all = plot_tuning(o.out, {result});
      for (Figure& f : plot_sweeps(o.out, sweeps)) all.push_back(f);
      figures = figure_files(all);
      j["figures"] = figures;
    }
  }
  j["optimizer"] = name;
  j["status"] = result.status;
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
  if (result.status == "interrupted") return kExitInterrupted;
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
                  "free gains, e.g. kp,kd,rho,eps (kp/kd: one per joint; kp_shared, kp1.., "
                  "p_scale also)");
  sub->add_option("--max-evals", o->max_evals, "simulation budget (default: the problem's)");
  sub->add_option("--seed", o->seed, "seed of the global optimizers' randomness");
  sub->add_flag("--constraints", o->constraints,
                "take peak |u| <= tau_max as inequalities where the solver can (else a penalty)");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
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
