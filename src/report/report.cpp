#include "robotune/report/report.hpp"

#include <algorithm>
#include <sstream>

#include "robotune/clik/problem_clik.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/problem/settings.hpp"
#include "html.hpp"

namespace robotune {
namespace {

using report_html::num;
using report_html::row;

std::string vec(const Vector<double, 4>& v) {
  return num(v(0)) + ", " + num(v(1)) + ", " + num(v(2)) + ", " + num(v(3));
}

}  // namespace

ReportResult write_report(const Problem& problem, const std::string& dir,
                          const ReportSettings& settings) {
  auto say = [&](const std::string& s) {
    if (settings.progress) settings.progress(s);
  };
  // Compute everything first: a failure leaves no half-written report.
  say("planning and CLIK");
  const PlanReport plan = plan_problem(problem);
  const ClikResult<4> clik = run_problem_clik(problem, clik_settings(problem.clik));
  say("simulating the three control cases");
  const std::vector<SeedCase> cases = run_seed_scenario(problem, true);
  say("identifying the plant");
  const IdentificationReport id = identify(problem, problem.identification, "", true);
  std::vector<TuningResult> tuned;
  std::vector<CostSweep> sweeps;
  if (problem.has_tuning_section) {
    TuningObjective objective(problem);
    for (const std::string& name : settings.optimizers) {
      say("tuning with " + name);
      TuningSettings ts;
      ts.max_evaluations = problem.tuning.max_evaluations;
      ts.seed = problem.tuning.seed;
      ts.constraints = problem.tuning.constraint == TuningConstraint::kInequality;
      tuned.push_back(make_optimizer(name)->minimize(objective, ts));
    }
    const auto best = std::min_element(tuned.begin(), tuned.end(), [](const auto& a, const auto& b) {
      return a.best_cost < b.best_cost;
    });
    say("1-D cost sweeps through the optimum");
    sweeps = cost_sweeps(objective, best->best_x, settings.sweep_points);
  }

  say("rendering the figures");
  ensure_directory(dir);
  ReportResult result;
  auto add = [&](std::vector<Figure> f) {
    result.figures.insert(result.figures.end(), f.begin(), f.end());
  };
  add(plot_plan(dir, plan));
  add(plot_clik(dir, clik));
  add(plot_control(dir, cases));
  add(plot_identification(dir, id, id.validation));
  if (!tuned.empty()) {
    add(plot_tuning(dir, tuned));
    add(plot_sweeps(dir, sweeps));
  }

  std::ostringstream h;
  h << report_html::head(problem.name, problem.source);

  h << "<h2>Trajectory and CLIK</h2>\n<table>\n"
    << row({"arrival time [s]", "closest approach to the waypoints [m]", "CLIK max |e|",
            "CLIK min joint-limit margin"}, true)
    << row({num(plan.arrival_time),
            [&] { std::string s; for (const auto& c : plan.closest) s += num(c.distance) + " "; return s; }(),
            vec(clik.max_abs_error), vec(clik.min_margin)})
    << "</table>\n";

  h << "<h2>Control (seed scenario)</h2>\n<table>\n"
    << row({"case", "status", "max |q̃| per joint", "rms |q̃|", "peak |τ|", "chattering", "cost"}, true);
  for (const SeedCase& c : cases) {
    const auto& m = c.result.metrics;
    h << row({c.name, simulation_status_name(c.result.status), vec(m.max_abs_joint_error),
              vec(m.rms_joint_error), vec(m.peak_torque), vec(m.chattering), num(m.cost)});
  }
  h << "</table>\n";

  h << "<h2>Identification</h2>\n<p>" << id.samples << " samples; " << report_html::escape(id.estimate.brief_report())
    << "; validation torque RMS [" << vec(id.validation_rms_torque) << "].</p>\n<table>\n"
    << row({"parameter", "estimate", "std dev", "truth", "relative error"}, true);
  for (int i = 0; i < ScaraModel<double>::kNumBaseParameters; ++i)
    h << row({ScaraModel<double>::kBaseParameterNames[i], num(id.estimate.pi(i), 6),
              num(id.estimate.std_dev(i), 3), id.generated ? num(id.truth(i), 6) : "",
              id.generated ? num(id.relative_error(i), 3) : ""});
  h << "</table>\n<table>\n" << row({"controller", "cost identified", "cost nominal", "cost exact"}, true);
  for (const auto& c : id.closed_loop)
    h << row({c.controller, num(c.identified), num(c.nominal), num(c.exact)});
  h << "</table>\n";

  if (!tuned.empty()) {
    h << "<h2>Tuning</h2>\n<table>\n"
      << row({"optimizer", "status", "baseline cost", "tuned cost", "simulations", "gradients",
              "wall time [s]"}, true);
    for (const TuningResult& r : tuned)
      h << row({r.optimizer, choice_name(r.status), num(r.baseline_cost), num(r.best_cost),
                std::to_string(r.simulations), std::to_string(r.gradient_evaluations),
                num(r.wall_time_s, 3)});
    h << "</table>\n";
  }

  h << report_html::figures_and_tail(result.figures);
  result.index = join_path(dir, "index.html");
  write_file_atomically(result.index, [&](std::ostream& out) { out << h.str(); });
  return result;
}

}  // namespace robotune
