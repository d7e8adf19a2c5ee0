// robotune simulate: closed-loop runs, and the seed comparison of spec §8.

#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "chain_commands.hpp"
#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/step_count.hpp"
#include "robotune/simulation/problem_simulation.hpp"
#include "robotune/report/figures.hpp"
#include "robotune/simulation/seed_scenario.hpp"
#include "robotune/tuning/gains_file.hpp"
#include "robotune/tuning/objective.hpp"

namespace robotune::cli {

nlohmann::json metrics_json(const SimulationResult<double, 4>& r) {
  const auto& m = r.metrics;
  nlohmann::json j;
  j["status"] = simulation_status_name(r.status);
  j["message"] = r.message;
  j["end_time"] = r.end_time;
  j["max_abs_joint_error"] = to_json(m.max_abs_joint_error);
  j["rms_joint_error"] = to_json(m.rms_joint_error);
  j["max_abs_op_error"] = to_json(m.max_abs_op_error);
  j["peak_torque"] = to_json(m.peak_torque);
  j["rms_torque"] = to_json(m.rms_torque);
  j["saturation_time"] = m.saturation_time;
  j["chattering"] = to_json(m.chattering);
  j["cost"] = m.cost;
  j["cost_terms"] = {{"tracking", m.tracking_term},
                     {"effort", m.effort_term},
                     {"chattering", m.chattering_term}};
  if (r.limit_joint >= 0)
    j["joint_limit_excursion"] = {{"joint", r.limit_joint + 1},
                                  {"time", r.limit_time},
                                  {"excursion", r.limit_excursion}};
  return j;
}

namespace {

struct SimulateOptions {
  std::string controller, model, setpoints, kp, kd, gains, integrator, problem, out = "out";
  double rho = -1, eps = -1, dt = -1;
  bool json = false, plot = false;
};

// The problem with the command-line overrides applied to its sections.
Problem apply_overrides(Problem p, const SimulateOptions& o) {
  if (!o.controller.empty()) p.controller.type = parse_choice<ControllerType>(o.controller, "--controller");
  if (!o.model.empty()) p.controller.model = o.model;
  if (!o.setpoints.empty()) p.controller.setpoints = parse_choice<SetpointSource>(o.setpoints, "--setpoints");
  if (!o.kp.empty()) p.controller.kp = parse_vec4("--kp", o.kp, true);
  if (!o.kd.empty()) p.controller.kd = parse_vec4("--kd", o.kd, true);
  if ((p.controller.kp.array() <= 0).any() || (p.controller.kd.array() <= 0).any())
    throw Error("--kp and --kd must be > 0");
  if (o.rho >= 0) p.controller.rho = o.rho;
  if (o.eps >= 0) {
    if (o.eps == 0) throw Error("--eps must be > 0");
    p.controller.eps = o.eps;
  }
  if (!o.integrator.empty()) p.simulation.integrator = parse_choice<Integrator>(o.integrator, "--integrator");
  if (o.dt >= 0) {
    if (o.dt == 0) throw Error("--dt must be > 0");
    const double n = p.simulation.duration / o.dt;
    if (n > kMaxSteps)
      throw Error("--dt " + std::to_string(o.dt) + ": simulation.duration = " +
                  std::to_string(p.simulation.duration) + " s would take " + std::to_string(n) +
                  " steps; at most " + std::to_string(kMaxSteps) + " are allowed");
    if (std::abs(n - std::round(n)) > 1e-9 || std::round(n) < 1)
      throw Error("--dt " + std::to_string(o.dt) + ": simulation.duration = " +
                  std::to_string(p.simulation.duration) +
                  " s must be a whole multiple (at least 1) of the step given by --dt");
    p.simulation.step = o.dt;
  }
  return p;
}

void print_table(const std::vector<SeedCase>& cases) {
  std::cout << std::left << std::setw(28) << "case" << std::setw(12) << "status";
  for (int i = 1; i <= 4; ++i) std::cout << std::setw(13) << ("max|e" + std::to_string(i) + "|");
  std::cout << std::setw(13) << "cost" << "\n";
  for (const SeedCase& c : cases) {
    std::cout << std::setw(28) << c.name << std::setw(12)
              << simulation_status_name(c.result.status);
    for (int i = 0; i < 4; ++i)
      std::cout << std::setw(13) << std::setprecision(4)
                << c.result.metrics.max_abs_joint_error(i);
    std::cout << std::setw(13) << c.result.metrics.cost << "\n";
  }
  std::cout << "(max|e_i| in rad for joints 1, 2, 4 and m for joint 3; cost as defined in"
               " simulation/metrics.hpp)\n";
}

// simulate --gains: the tuner's own objective at the file's gains (same settings and
// scenarios), so that the printed cost is the tuned_cost.
int run_gains(const SimulateOptions& o) {
  const GainsFile gains = load_gains_file(o.gains);
  const std::string source = !o.problem.empty() ? o.problem
                             : gains.problem == "<seed>" ? std::string() : gains.problem;
  Problem problem = load_problem_option(source);
  // The gains were tuned on one problem: evaluating them on another is a mistake, whether
  // it comes from --problem or from a different file found under the recorded name.
  if (!gains.problem_hash.empty() && gains.problem_hash != problem.content_hash)
    throw Error(o.gains + ": the gains were tuned on a problem with hash " + gains.problem_hash +
                " (" + gains.problem + "), but " + problem.source + " has hash " +
                problem.content_hash + ": not the same problem (edited, or another file)");
  if (gains.problem_hash.empty())
    std::cerr << "robotune simulate: warning: " << o.gains
              << " has no problem_hash (written by an older robotune); cannot check that "
              << problem.source << " is the problem it was tuned on" << std::endl;
  problem.tuning.controller = gains.controller;
  const TuningObjective objective(problem);
  const TuningEvaluationResult r = objective.evaluate_gains(gains.gains);
  nlohmann::json j;
  j["cost"] = r.cost;
  j["tuned_cost"] = gains.tuned_cost;
  j["baseline_cost"] = objective.baseline_cost();
  j["scenario_costs"] = r.scenario_costs;
  j["peak_command_ratio"] = {r.peak_command_ratio(0), r.peak_command_ratio(1),
                             r.peak_command_ratio(2), r.peak_command_ratio(3)};
  j["failed_scenarios"] = r.failed;
  if (!r.note.empty()) j["note"] = r.note;
  j["controller"] = gains.controller;
  j["problem"] = problem.source;
  if (o.json) print_json(j);
  else
    std::cout << "cost " << std::setprecision(10) << r.cost << " over "
              << r.scenario_costs.size() << " scenario(s) (tuned_cost in the file: "
              << gains.tuned_cost << ", baseline " << objective.baseline_cost() << ")\n";
  if (!std::isfinite(r.cost)) {
    std::cerr << "robotune simulate: the cost is not finite (" << r.cost << ")"
              << (r.note.empty() ? "" : ": " + r.note) << std::endl;
    return kExitFailure;
  }
  return r.failed > 0 ? kExitFailure : kExitOk;
}

bool all_cases_ok(const ChainPipelineSummary& s) {
  for (const ChainCaseSummary& c : s.cases)
    if (c.status != "ok" || !std::isfinite(c.cost)) return false;
  return true;
}

// A robot file's problem: the main job's three control cases (inverse dynamics on the exact
// and on the nominal model, robust control on the nominal model), logs log_<case>.csv.
int run_chain_simulate(const SimulateOptions& o, Problem problem) {
  const std::string one = "a robot file's problem runs the main job's three cases; one controller on its own is not "
                          "there yet";
  reject_options("simulate", problem,
                 {{"--controller", !o.controller.empty(), one},
                  {"--model exact", o.model == "exact", "the three cases include inverse dynamics on the exact model "
                                                        "already; --model replaces the nominal model"},
                  {"--gains", !o.gains.empty(), "gains files hold the SCARA's four joints"},
                  {"--integrator", !o.integrator.empty(), "a robot file's problem is simulated with rk4"},
                  {"--dt", o.dt >= 0, "set simulation.step in the problem file"}});
  if (!o.model.empty()) problem.controller.model = o.model;  // nominal, or a model file: the *_nominal cases' model
  if (!o.setpoints.empty()) problem.controller.setpoints = parse_choice<SetpointSource>(o.setpoints, "--setpoints");
  const int n = problem.chain.dof;
  if (!o.kp.empty()) problem.chain.controller_kp = parse_joint_values("--kp", o.kp, n, false);
  if (!o.kd.empty()) problem.chain.controller_kd = parse_joint_values("--kd", o.kd, n, false);
  if (o.rho >= 0) problem.controller.rho = o.rho;
  if (o.eps >= 0) {
    if (o.eps == 0) throw Error("--eps must be > 0");
    problem.controller.eps = o.eps;
  }
  ChainCommandStages stages;
  stages.last = ChainStage::kSimulate;
  stages.plot = o.plot;
  const ChainCommandResult r = run_chain_command("simulate", problem, o.out, o.json, stages, all_cases_ok);
  const ChainPipelineSummary& s = r.summary;
  const bool ok = all_cases_ok(s);
  if (o.json) {
    nlohmann::json j = chain_summary_json(s)["simulate"];
    j["controller"] = chain_summary_json(s)["controller"];  // model, setpoints: beside the cases, as in `run`
    if (ok)
      for (const ChainCaseSummary& c : s.cases) j[c.name]["log"] = r.file("log_" + c.name + ".csv");
    if (o.plot && ok) j["figures"] = r.figures;
    print_json(j);
  } else {
    std::cout << s.brief_report() << (ok ? "wrote " + std::to_string(r.files.size()) + " files in " + o.out
                                         : std::string("nothing was written (a case failed)"))
              << "\n";
  }
  if (!ok) {
    std::cerr << "robotune simulate: a case failed; nothing was written" << std::endl;
    return kExitFailure;
  }
  return kExitOk;
}

int run_simulate(const SimulateOptions& o) {
  // With --gains and no --problem, the problem is the one the gains file names (run_gains).
  std::optional<Problem> base;
  if (o.gains.empty() || !o.problem.empty()) {
    base = load_problem_option(o.problem, true);
    if (base->robot.file) return run_chain_simulate(o, *base);
  }
  if (!o.gains.empty()) {
    if (!o.controller.empty() || !o.kp.empty() || !o.kd.empty() || o.rho >= 0 || o.eps >= 0)
      throw Error("--gains evaluates a gains file as tuned; it excludes --controller, --kp, "
                  "--kd, --rho and --eps");
    return run_gains(o);
  }
  const Problem problem = apply_overrides(*base, o);
  if (o.controller.empty()) {
    // The seed comparison of spec §8, with the command line's overrides.
    OutputFolder out(o.out, "simulate");  // writable and locked before the work
    const std::vector<SeedCase> cases = run_seed_scenario(problem, true);
    nlohmann::json j;
    std::string failed;
    for (const SeedCase& c : cases) {
      const std::string file = out.final_path("log_" + c.name + ".csv");
      write_log_csv(out.stage("log_" + c.name + ".csv"), c.result);
      j[c.name] = metrics_json(c.result);
      j[c.name]["log"] = file;
      // A joint-limit excursion the problem asks to record is not a failure (status ok).
      if (!c.result.ok() || !std::isfinite(c.result.metrics.cost))
        failed += (failed.empty() ? "" : ", ") + c.name + " (" +
                  simulation_status_name(c.result.status) + ")";
    }
    if (o.plot && failed.empty()) {
      std::vector<std::string> figures = figure_files(plot_control(out.staging_dir(), cases));
      for (std::string& f : figures) f = out.published(f);
      j["figures"] = figures;
    }
    if (failed.empty()) out.commit();
    else throw_if_stop_requested("robotune simulate (nothing was written)");
    if (o.json) print_json(j);
    else print_table(cases);
    if (!failed.empty()) {
      std::cerr << "robotune simulate: failed cases: " << failed << "; nothing was written"
                << std::endl;
      return kExitFailure;
    }
    return kExitOk;
  }
  OutputFolder out(o.out, "simulate");  // writable and locked before the work
  const SimulationSetup setup = make_simulation_setup(problem);
  const SimulationResult<double, 4> r = run_simulation(setup, true);
  const std::string file = out.final_path("log.csv");
  write_log_csv(out.stage("log.csv"), r);
  std::vector<std::string> figures;
  if (o.plot && r.ok()) {
    const std::vector<SeedCase> one{{std::string(controller_type_name(setup.controller)) + "_" +
                                         (setup.model_name == "nominal" || setup.model_name == "exact"
                                              ? setup.model_name : std::string("model_file")),
                                     r}};
    figures = figure_files(plot_control(out.staging_dir(), one));
    for (std::string& f : figures) f = out.published(f);
  }
  if (r.ok()) out.commit();
  else throw_if_stop_requested("robotune simulate (nothing was written)");
  if (o.json) {
    nlohmann::json j = metrics_json(r);
    if (o.plot) j["figures"] = figures;
    j["controller"] = controller_type_name(setup.controller);
    j["model"] = setup.model_name;
    j["setpoints"] = choice_name(setup.setpoint_source);
    j["integrator"] = choice_name(setup.integrator);
    j["log"] = file;
    print_json(j);
  } else {
    std::cout << r.brief_report() << "\n"
              << (r.ok() ? "wrote " + file : std::string("nothing was written (the run failed)"))
              << "\n";
  }
  return r.ok() ? kExitOk : kExitFailure;
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Closed-loop simulation of the plant (with its payload) under a controller; writes\n"
      "log.csv (t, q_d1..4, q1..4, e1..4, edot1..4, tau1..4, x_d1..4, x1..4) and prints the\n"
      "metrics. Without --controller, runs the seed comparison: inverse dynamics on the\n"
      "exact model, inverse dynamics on the nominal model, robust control on the nominal\n"
      "model, side by side (logs log_<case>.csv).");
  sub->add_option("--controller", o->controller, "pd-gravity, inverse-dynamics or robust")
      ->check(CLI::IsMember(choice_names<ControllerType>()));
  sub->add_option("--model", o->model,
                  "controller model: nominal, exact, or a model file (default: the problem's)");
  sub->add_option("--setpoints", o->setpoints, "clik (second-order CLIK) or ik (exact IK)")
      ->check(CLI::IsMember({"clik", "ik"}));
  sub->add_option("--kp", o->kp, "K_P: V or V1,..,Vn, one per joint [1/s^2]");
  sub->add_option("--kd", o->kd, "K_D: V or V1,..,Vn, one per joint [1/s]");
  sub->add_option("--rho", o->rho, "robust amplitude rho")->check(finite_number(0.0));
  sub->add_option("--eps", o->eps, "robust boundary layer epsilon (> 0)")
      ->check(finite_number(0.0, true));
  sub->add_option("--gains", o->gains,
                  "evaluate a gains file from robotune tune exactly as the tuner did (its "
                  "settings and scenarios); prints the same cost");
  sub->add_option("--integrator", o->integrator, "rk4 (fixed step) or dopri5 (adaptive)")
      ->check(CLI::IsMember(choice_names<Integrator>()));
  sub->add_option("--dt", o->dt, "integration (RK4) or output (dopri5) step [s] (> 0)")
      ->check(finite_number(0.0, true));
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print the metrics as JSON");
  sub->add_flag("--plot", o->plot, "also write the error and torque figures (PNG and SVG)");
  sub->callback([o] {
    const int rc = run_simulate(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
