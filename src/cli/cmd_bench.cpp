// robotune bench: the gain-tuning benchmark over a suite of problems.

#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "mpi_session.hpp"
#include "threads_option.hpp"
#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/tuning/benchmark.hpp"

namespace robotune::cli {
namespace {

struct BenchOptions {
  std::string problems, optimizers, out = "out", shard;
  std::vector<std::string> merge;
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

// --shard I/K: 1 <= I <= K.
void parse_shard(const std::string& text, BenchSettings& settings) {
  const std::size_t slash = text.find('/');
  auto whole = [&](const std::string& part, int& out) {
    std::size_t used = 0;
    try {
      out = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    return !part.empty() && used == part.size();
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), settings.shard) ||
      !whole(text.substr(slash + 1), settings.shards) || settings.shards < 1 || settings.shard < 1 ||
      settings.shard > settings.shards)
    throw Error("--shard " + text + ": expected I/K with 1 <= I <= K (shard I of K, e.g. 2/8)");
}

// A --merge argument: a shard's output folder (its bench_shard.json) or the file itself.
std::string shard_file_of(const std::string& given) {
  std::error_code ec;
  return std::filesystem::is_directory(given, ec) ? join_path(given, "bench_shard.json") : given;
}

nlohmann::json summary_json(const BenchReport& report) {
  nlohmann::json j;
  j["runs"] = report.runs.size();
  int ok = 0;
  for (const BenchRun& r : report.runs) ok += r.success;
  j["successes"] = ok;
  j["best_known"] = nlohmann::json::object();
  for (const auto& [p, b] : report.best_known) j["best_known"][p] = b;
  j["wall_time_s"] = report.wall_time_s;
  j["interrupted"] = report.interrupted;
  j["complete"] = !report.interrupted;
  j["not_run"] = nlohmann::json::array();
  for (const BenchNotRun& n : report.not_run)
    j["not_run"].push_back({{"problem", n.problem}, {"optimizer", n.optimizer}, {"reason", n.reason}});
  return j;
}

// robotune bench --merge DIR...: the shards' runs joined into the outputs of one run.
int run_merge_command(const BenchOptions& o) {
  if (!o.shard.empty()) throw Error("--merge joins finished shards: drop --shard");
  if (!o.problems.empty() || !o.optimizers.empty() || o.max_evals != -1)
    throw Error("--merge takes the problems, optimizers, starts and budget from the shard files: drop "
                "--problems, --optimizers and --max-evals");
  std::vector<std::string> paths;
  for (const std::string& m : o.merge) paths.push_back(shard_file_of(m));
  const BenchReport report = merge_bench_shards(paths);
  OutputFolder out(o.out, "bench");
  std::vector<std::string> files = write_bench_outputs(out.staging_dir(), report, !o.no_figure);
  for (std::string& f : files) f = out.published(f);
  out.commit(true);
  nlohmann::json j = summary_json(report);
  j["merged_shards"] = paths;
  j["files"] = files;
  if (o.json) {
    print_json(j);
  } else {
    std::cout << "bench --merge: " << paths.size() << " shards, " << report.runs.size() << " runs ("
              << j["successes"].get<int>() << " within 1 % of the best known); wrote";
    for (const auto& f : files) std::cout << " " << f;
    std::cout << "\n";
  }
  if (report.interrupted)
    std::cerr << "robotune bench --merge: a shard was interrupted (" << report.interrupted_by << "): "
              << report.runs.size() << " of " << report.planned_runs << " runs; bench.md is marked INCOMPLETE"
              << std::endl;
  return kExitOk;
}

int run_bench_command(const BenchOptions& o) {
  if (!o.merge.empty()) {
    if (mpi_world().size > 1) throw Error("--merge joins shards in one process: run it without mpirun");
    return run_merge_command(o);
  }
  BenchSettings settings;
  if (!o.shard.empty()) parse_shard(o.shard, settings);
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
  const MpiWorld& world = mpi_world();
  if (world.size > 1) {
    if (!o.shard.empty()) throw Error("--shard is for job arrays: under mpirun the ranks share the whole benchmark");
#if ROBOTUNE_WITH_MPI
    if (world.rank != 0) {  // a worker: rank 0 writes and prints
      run_bench_on_ranks(settings);
      return kExitOk;
    }
#endif
  }
  OutputFolder out(o.out, "bench");  // writable and locked before the work
#if ROBOTUNE_WITH_MPI
  const BenchReport report = world.size > 1 ? run_bench_on_ranks(settings) : run_bench(settings);
#else
  const BenchReport report = run_bench(settings);
#endif
  std::vector<std::string> files;
  if (o.shard.empty()) {
    files = write_bench_outputs(out.staging_dir(), report, !o.no_figure);
  } else {  // a slice: its rows for --merge (success and the best known need every shard)
    files.push_back(join_path(out.staging_dir(), "bench_shard.json"));
    write_bench_shard(files.back(), settings, report);
  }
  for (std::string& f : files) f = out.published(f);
  out.commit(true);  // an interrupted bench keeps its table, marked INCOMPLETE in bench.md
  nlohmann::json j = summary_json(report);
  j["problems"] = settings.problems;
  j["optimizers"] = settings.optimizers;
  j["starts"] = settings.starts;
  j["files"] = files;
  j["ranks"] = world.size;
  if (!o.shard.empty()) {
    j["shard"] = settings.shard;
    j["shards"] = settings.shards;
    j.erase("successes");  // over all shards only: see bench --merge
    j.erase("best_known");
  }
  const int ok = j.value("successes", 0);
  if (o.json) {
    print_json(j);
  } else if (!o.shard.empty()) {
    std::cout << "bench: shard " << settings.shard << "/" << settings.shards << ": " << report.runs.size()
              << " runs in " << report.wall_time_s << " s; wrote";
    for (const auto& f : files) std::cout << " " << f;
    std::cout << " (join the shards with robotune bench --merge)\n";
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
      "bench_convergence.png/.svg; success = within 1 % of the best cost known.\n"
      "Under mpirun -n K (a build with MPI) the K ranks share the runs and rank 0 writes the same\n"
      "outputs; --shard I/K and --merge split it over a job array.");
  sub->add_option("--problems", o->problems,
                  "folder of problem files (default: ./problems, else the installed suite)");
  sub->add_option("--optimizers", o->optimizers, "comma-separated optimizers (default: all)");
  sub->add_option("--starts", o->starts, "starts per optimizer and problem")->capture_default_str();
  sub->add_option("--max-evals", o->max_evals, "simulation budget per run (default: the problem's)");
  sub->add_flag("--no-figure", o->no_figure, "skip the convergence figure (no gnuplot needed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_option("--shard", o->shard,
                  "I/K: run shard I of K only (the runs k with k mod K = I - 1, for a job array) and write\n"
                  "bench_shard.json; join the shards with --merge");
  sub->add_option("--merge", o->merge,
                  "join the shards in these folders (or bench_shard.json files) into bench.csv, bench.md\n"
                  "and the figure, as one run of the whole benchmark would write them")
      ->expected(1, -1);
  sub->add_flag("--json", o->json, "print a JSON summary");
  add_threads_option(sub);
  sub->callback([o] {
    const int rc = run_bench_command(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
