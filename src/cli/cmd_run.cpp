// robotune run: the seed pipeline end to end (plan, CLIK, the three control cases,
// identification, and the closed loop on the identified model), with a short summary.

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "chain_commands.hpp"
#include "common.hpp"
#include "threads_option.hpp"
#include "robotune/clik/problem_clik.hpp"
#include "robotune/identification/identify.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/settings.hpp"
#include "robotune/simulation/seed_scenario.hpp"
#include "robotune/trajectory/plan.hpp"
#include "robotune/tuning/gains_file.hpp"
#include "robotune/tuning/optimizer.hpp"
#include "robotune/tuning/tuning_run.hpp"

namespace robotune::cli {

nlohmann::json metrics_json(const SimulationResult<double, 4>& r);

namespace {

struct RunOptions {
  std::string problem, out = "out";
  bool json = false;
};

// The main job on a robot file: the library's run_chain_pipeline, its files in --out.
int run_chain(const RunOptions& o, const Problem& problem) {
  ChainCommandStages stages;
  stages.all_stages = true;
  const ChainPipelineSummary s = run_chain_command("run", problem, o.out, o.json, stages).summary;
  if (o.json) {
    nlohmann::json j = chain_summary_json(s);
    j["wall_time_s"] = s.wall_time_s;
    j["out"] = o.out;
    print_json(j);
  } else {
    std::cout << "robotune run on " << problem.source << " (outputs in " << o.out << "/)\n"
              << s.brief_report() << "done in " << std::setprecision(4) << s.wall_time_s << " s\n";
  }
  if (s.tuned && s.tune_status == TuningStatus::kInterrupted) {
    std::cerr << "robotune run: the tuning was interrupted by " << stop_signal_name()
              << "; the summary holds the best gains found so far" << std::endl;
    return kExitInterrupted;
  }
  return kExitOk;
}

int run_pipeline(const RunOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const Problem problem = load_problem_option(o.problem, true);
  if (problem.robot.file) return run_chain(o, problem);
  OutputFolder out(o.out, "run");  // writable and locked before the work; all or nothing
  const bool progress = stderr_is_terminal() && !o.json;
  auto step = [&](const std::string& what) {
    if (progress) std::cerr << "robotune run: " << what << "..." << std::endl;
  };
  nlohmann::json summary;
  summary["problem"] = problem.source;

  step("planning the via-point path");
  const PlanReport plan = plan_problem(problem);
  write_plan_csv(out.stage("plan.csv"), plan);
  summary["plan"]["arrival_time"] = plan.arrival_time;
  for (const auto& c : plan.closest) summary["plan"]["closest_approach"].push_back(c.distance);

  step("second-order CLIK");
  const ClikResult<4> clik = run_problem_clik(problem, clik_settings(problem.clik));
  write_clik_csv(out.stage("clik.csv"), clik);
  summary["clik"]["max_abs_error"] = to_json(clik.max_abs_error);
  summary["clik"]["joint_limits_violated"] = clik.limits_violated;

  step("simulating the three control cases");
  const std::vector<SeedCase> cases = run_seed_scenario(problem, true);
  for (const SeedCase& c : cases) {
    write_log_csv(out.stage("log_" + c.name + ".csv"), c.result);
    summary["simulate"][c.name] = metrics_json(c.result);
  }

  step("identifying the plant with Ceres");
  const IdentificationReport id = identify(problem, problem.identification, "", true);
  write_data_csv(out.stage("data.csv"), id.data);
  write_model_file(out.stage("identified.yaml"), id.model, &id.estimate.std_dev,
                   "identified by robotune run");
  summary["identify"]["max_relative_error"] = id.relative_error.cwiseAbs().maxCoeff();
  summary["identify"]["validation_rms_torque"] = to_json(id.validation_rms_torque);
  for (const auto& c : id.closed_loop)
    summary["identify"]["closed_loop"][c.controller] = {
        {"cost_identified", c.identified}, {"cost_nominal", c.nominal}, {"cost_exact", c.exact}};
  step(problem.has_tuning_section ? "tuning the " + std::string(choice_name(problem.tuning.controller)) + " controller"
                                   : std::string("no tuning section: tuning skipped"));
  TuningResult tuned;
  if (problem.has_tuning_section) {
    TuningObjective objective(problem);
    TuningSettings ts;
    ts.max_evaluations = problem.tuning.max_evaluations;
    ts.seed = problem.tuning.seed;
    ts.constraints = problem.tuning.constraint == TuningConstraint::kInequality;
    tuned = make_optimizer(problem.tuning.optimizer)->minimize(objective, ts);
    GainsFile gains{problem_reference(problem.source, out.final_path("gains.yaml")),
                    problem.tuning.controller, problem.tuning.optimizer, tuned.baseline_cost,
                    tuned.best_cost, tuned.best_gains, problem.content_hash};
    write_gains_file(out.stage("gains.yaml"), gains);
    write_history_csv(out.stage("history.csv"), objective.space(), tuned);
    summary["tune"] = {{"optimizer", tuned.optimizer},    {"status", choice_name(tuned.status)}, {"message", tuned.message},
                       {"baseline_cost", tuned.baseline_cost}, {"tuned_cost", tuned.best_cost},
                       {"simulations", tuned.simulations}, {"wall_time_s", tuned.wall_time_s}};
  }
  out.commit();  // throws Interrupted (nothing written) after a stop request
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary["wall_time_s"] = seconds;
  summary["out"] = o.out;

  if (o.json) {
    print_json(summary);
    return kExitOk;
  }
  std::cout << std::setprecision(4)
            << "robotune run on " << problem.source << " (outputs in " << o.out << "/)\n"
            << "  plan      " << plan.brief_report() << "\n"
            << "  clik      max |e| = " << clik.max_abs_error.maxCoeff()
            << (clik.limits_violated ? ", JOINT LIMITS VIOLATED" : ", within the joint limits")
            << "\n";
  for (const SeedCase& c : cases)
    std::cout << "  simulate  " << std::left << std::setw(26) << c.name << " max |q~| = ["
              << c.result.metrics.max_abs_joint_error.transpose() << "], cost "
              << c.result.metrics.cost << "\n";
  double well = 0.0;
  std::string poor;
  for (int i = 0; i < ScaraModel<double>::kNumBaseParameters; ++i) {
    const auto& pe = id.estimate.poorly_excited;
    if (std::find(pe.begin(), pe.end(), i) != pe.end())
      poor += std::string(poor.empty() ? "" : ", ") + ScaraModel<double>::kBaseParameterNames[i];
    else
      well = std::max(well, std::abs(id.relative_error(i)));
  }
  std::cout << "  identify  " << id.samples << " samples, relative error <= " << well
            << " on the well-excited parameters (poorly excited: " << (poor.empty() ? "none" : poor)
            << "), validation torque RMS [" << id.validation_rms_torque.transpose() << "]\n";
  for (const auto& c : id.closed_loop)
    std::cout << "  identify  " << std::setw(16) << c.controller << " cost on identified "
              << c.identified << ", nominal " << c.nominal << ", exact " << c.exact << "\n";
  if (problem.has_tuning_section)
    std::cout << "  tune      " << tuned.brief_report() << "\n";
  std::cout << "done in " << seconds << " s\n";
  return kExitOk;
}

}  // namespace

void register_run(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "The seed pipeline end to end: plan, CLIK, the three control cases of the seed\n"
      "scenario, identification and the closed loop on the identified model, and the tuning\n"
      "of the robust controller; writes every CSV, model and gains file to --out and prints\n"
      "a short summary.");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print the summary as JSON");
  add_threads_option(sub);
  sub->callback([o] {
    const int rc = run_pipeline(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
