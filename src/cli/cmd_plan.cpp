// robotune plan / robotune clik: the via-point path and its closed-loop inverse kinematics.

#include <iostream>
#include <memory>

#include "chain_commands.hpp"
#include "common.hpp"
#include "robotune/clik/problem_clik.hpp"
#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/problem/settings.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/report/figures.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/plan.hpp"

namespace robotune::cli {
namespace {

struct PlanOptions {
  std::string problem, out = "out";
  bool json = false, plot = false;
};

// A robot file's problem: the main job's plan stage (plan.csv with the tool pose's
// columns, or the joint path's).
void run_chain_plan(const PlanOptions& o, const Problem& problem) {
  ChainCommandStages stages;
  stages.last = ChainStage::kPlan;
  stages.plot = o.plot;
  const ChainCommandResult r = run_chain_command("plan", problem, o.out, o.json, stages);
  const ChainPipelineSummary& s = r.summary;
  if (o.json) {
    nlohmann::json j;
    j["file"] = r.file("plan.csv");
    j["robot"] = chain_summary_json(s)["robot"];
    j["samples"] = step_count(problem.trajectory.duration, problem.trajectory.sample_step, "plan") + 1;
    j["arrival_time"] = s.arrival_time;
    j["closest_approach"] = s.closest_approach;
    if (o.plot) j["figures"] = r.figures;
    print_json(j);
  } else {
    std::cout << s.brief_report() << "wrote " << r.file("plan.csv") << "\n";
  }
}

void run_plan(const PlanOptions& o) {
  const Problem problem = load_problem_option(o.problem, true);
  if (problem.robot.file) return run_chain_plan(o, problem);
  OutputFolder out(o.out, "plan");  // writable and locked before the work
  const PlanReport plan = plan_problem(problem);
  const std::string file = out.final_path("plan.csv");
  write_plan_csv(out.stage("plan.csv"), plan);
  std::vector<std::string> figures;
  if (o.plot) {
    figures = figure_files(plot_plan(out.staging_dir(), plan));
    for (std::string& f : figures) f = out.published(f);
  }
  out.commit();
  if (o.json) {
    nlohmann::json j;
    j["file"] = file;
    j["samples"] = plan.samples.size();
    j["arrival_time"] = plan.arrival_time;
    j["closest_approach"] = nlohmann::json::array();
    j["closest_approach_time"] = nlohmann::json::array();
    for (const auto& c : plan.closest) {
      j["closest_approach"].push_back(c.distance);
      j["closest_approach_time"].push_back(c.time);
    }
    if (o.plot) j["figures"] = figures;
    print_json(j);
  } else {
    std::cout << plan.brief_report() << "\nwrote " << file << "\n";
  }
}

struct ClikOptions {
  std::string problem, out = "out", method;
  int order = 0;
  bool json = false, plot = false;
};

// A robot file's problem: the main job's CLIK stage on the task (clik.csv with q, q̇, q̈ per
// joint, the tool pose and its errors), with the null-space motion's effect on the margins.
void run_chain_clik(const ClikOptions& o, Problem problem) {
  reject_options("clik", problem,
                 {{"--method", !o.method.empty() && parse_choice<ClikMethod>(o.method, "--method") == ClikMethod::kTranspose,
                   "a robot file's CLIK uses the damped pseudo-inverse"}});
  if (problem.trajectory.space == PathSpace::kJoint)
    throw Error("clik: " + problem.source + ": trajectory.space = joint: a joint-space path has no CLIK");
  if (o.order != 0) problem.clik.order = o.order;
  ChainCommandStages stages;
  stages.last = ChainStage::kClik;
  stages.plot = o.plot;
  const ChainCommandResult r = run_chain_command("clik", problem, o.out, o.json, stages);
  const ChainPipelineSummary& s = r.summary;
  const std::string file = r.file("clik.csv");
  if (o.json) {
    nlohmann::json j = chain_summary_json(s)["clik"];
    j["file"] = file;
    j["robot"] = chain_summary_json(s)["robot"];
    j["order"] = s.clik_order;
    j["method"] = choice_name(ClikMethod::kInverse);
    j["samples"] = s.clik_samples;
    j["finite"] = true;
    if (o.plot) j["figures"] = r.figures;
    print_json(j);
  } else {
    std::cout << s.brief_report() << "wrote " << file << "\n";
  }
}

void run_clik_command(const ClikOptions& o) {
  const Problem problem = load_problem_option(o.problem, true);
  if (problem.robot.file) return run_chain_clik(o, problem);
  ClikSettings<4> settings = clik_settings(problem.clik);
  if (o.order != 0) settings.order = o.order;
  if (!o.method.empty()) settings.method = parse_choice<ClikMethod>(o.method, "--method");
  OutputFolder out(o.out, "clik");  // writable and locked before the work
  const ClikResult<4> result = run_problem_clik(problem, settings);
  const std::string file = out.final_path("clik.csv");
  std::vector<std::string> figures;
  if (result.finite) {  // a diverged CLIK is a failure: the previous outputs stay
    write_clik_csv(out.stage("clik.csv"), result);
    if (o.plot) {
      figures = figure_files(plot_clik(out.staging_dir(), result));
      for (std::string& f : figures) f = out.published(f);
    }
    out.commit();
  }
  if (o.json) {
    nlohmann::json j;
    j["file"] = file;
    j["order"] = settings.order;
    j["method"] = choice_name(settings.method);
    j["samples"] = result.samples.size();
    j["max_abs_error"] = to_json(result.max_abs_error);
    j["joint_limit_margins"] = to_json(result.min_margin);
    j["joint_limits_violated"] = result.limits_violated;
    j["damped_steps"] = result.damped_steps;
    j["finite"] = result.finite;
    if (o.plot) j["figures"] = figures;
    print_json(j);
  } else {
    std::cout << result.brief_report() << "\n"
              << (result.finite ? "wrote " + file : std::string("nothing was written")) << "\n";
  }
  if (!result.finite) {
    std::cerr << "robotune clik: the CLIK diverged (non-finite state after "
              << result.samples.size() << " samples); nothing was written" << std::endl;
    throw CLI::RuntimeError(kExitFailure);
  }
}

}  // namespace

void register_plan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Plan the trapezoidal via-point path and write plan.csv (t, px, py, pz, phi, vx, vy, vz,\n"
      "vphi, ax, ay, az, aphi) at the problem's sample step; report arrival_time and the\n"
      "closest_approach to each waypoint.");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->add_flag("--plot", o->plot, "also write the path figures (PNG and SVG, through gnuplot)");
  sub->callback([o] { run_plan(*o); });
}

void register_clik(CLI::App& app) {
  auto o = std::make_shared<ClikOptions>();
  CLI::App* sub = app.add_subcommand(
      "clik",
      "Closed-loop inverse kinematics along the path; write clik.csv (t, q1..q4, qd1..qd4,\n"
      "qdd1..qdd4, e1..e4) and report max_abs_error and the joint-limit margins.");
  sub->add_option("--order", o->order, "1 or 2 (default: the problem's clik.order)")
      ->check(CLI::IsMember({1, 2}));
  sub->add_option("--method", o->method,
                  "first-order method: inverse or transpose (default: the problem's)")
      ->check(CLI::IsMember(choice_names<ClikMethod>()));
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->add_flag("--plot", o->plot, "also write the CLIK figures (PNG and SVG, through gnuplot)");
  sub->callback([o] { run_clik_command(*o); });
}

}  // namespace robotune::cli
