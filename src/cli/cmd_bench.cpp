// robotune bench: the gain-tuning benchmark over a suite of problems.

#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/tuning/benchmark.hpp"

namespace robotune::cli {
namespace {

struct BenchOptions {
  std::string problems, optimizers, out = "out";
  int starts = 2, max_evals = -1;  // -1: each problem's budget
  bool json = false, no_figure = false;
};

// --problems, or ./problems, or the installed suite, or the source tree's.
std::string default_problems_dir(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  for (const char* dir : {"problems", ROBOTUNE_INSTALLED_PROBLEMS_DIR, ROBOTUNE_SOURCE_PROBLEMS_DIR})
    if (std::filesystem::is_directory(dir, ec)) return dir;
  return "problems";
}

int run_bench_command(const BenchOptions& o) {
  BenchSettings settings;
  settings.problems = bench_suite(default_problems_dir(o.problems));
  settings.optimizers =
      o.optimizers.empty() ? optimizer_names() : split_option_list("--optimizers", o.optimizers);
  for (const std::string& name : settings.optimizers) make_optimizer(name);  // validate first
  settings.starts = o.starts;
  settings.max_evaluations = o.max_evals == -1 ? 0 : o.max_evals;
  if (o.starts < 1) throw Error("--starts must be >= 1");
  if (o.max_evals != -1 && o.max_evals < 1) throw Error("--max-evals must be >= 1");
  const std::size_t total = bench_planned_runs(settings);
  std::size_t done = 0;
  const bool progress = stderr_is_terminal();
  settings.progress = [&](const std::string& line) {
    ++done;
    if (progress) std::cerr << "[" << done << "/" << total << "] " << line << std::endl;
  };
  OutputFolder out(o.out, "bench");  // writable and locked before the work
  const BenchReport report = run_bench(settings);
  std::vector<std::string> files = write_bench_outputs(out.staging_dir(), report, !o.no_figure);
  for (std::string& f : files) f = out.published(f);
  out.commit(true);  // an interrupted bench keeps its table, marked INCOMPLETE in bench.md
  nlohmann::json j;
  j["problems"] = settings.problems;
  j["optimizers"] = settings.optimizers;
  j["starts"] = settings.starts;
  j["runs"] = report.runs.size();
  int ok = 0;
  for (const BenchRun& r : report.runs) ok += r.success;
  j["successes"] = ok;
  j["best_known"] = nlohmann::json::object();
  for (const auto& [p, b] : report.best_known) j["best_known"][p] = b;
  j["wall_time_s"] = report.wall_time_s;
  j["files"] = files;
  j["interrupted"] = report.interrupted;
  j["not_run"] = nlohmann::json::array();
  for (const BenchNotRun& n : report.not_run)
    j["not_run"].push_back({{"problem", n.problem}, {"optimizer", n.optimizer}, {"reason", n.reason}});
  if (o.json) {
    print_json(j);
  } else {
    std::cout << "bench: " << report.runs.size() << " runs (" << ok << " within 1 % of the best "
              << "known) in " << report.wall_time_s << " s; wrote";
    for (const auto& f : files) std::cout << " " << f;
    std::cout << "\n";
  }
  if (report.interrupted) {
    std::cerr << "robotune bench: interrupted by " << report.interrupted_by << " after "
              << report.runs.size() << " of " << report.planned_runs
              << " runs; bench.md is marked INCOMPLETE" << std::endl;
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void register_bench(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand(
      "bench",
      "The gain-tuning benchmark: every problem file with a tuning section in --problems,\n"
      "every optimizer, several starts\n"
      "(start 0 from the baseline gains, others random in the bounds). Writes bench.csv (problem, optimizer, start, final_cost, simulations,\n"
      "gradient_evaluations, wall_time_s, success, ...), bench.md and the convergence figure\n"
      "bench_convergence.png/.svg; success = within 1 % of the best cost known.");
  sub->add_option("--problems", o->problems,
                  "folder of problem files (default: ./problems, else the installed suite)");
  sub->add_option("--optimizers", o->optimizers, "comma-separated optimizers (default: all)");
  sub->add_option("--starts", o->starts, "starts per optimizer and problem")->capture_default_str();
  sub->add_option("--max-evals", o->max_evals, "simulation budget per run (default: the problem's)");
  sub->add_flag("--no-figure", o->no_figure, "skip the convergence figure (no gnuplot needed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->callback([o] {
    const int rc = run_bench_command(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
