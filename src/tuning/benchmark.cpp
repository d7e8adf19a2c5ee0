#include "robotune/tuning/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/io/gnuplot.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/box_minimizer.hpp"

namespace robotune {

std::vector<std::string> bench_suite(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir + ": not a folder of problem files");
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".yaml") continue;
    if (load_problem(entry.path().string()).has_tuning_section) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error(dir + ": no problem file with a tuning section");
  return out;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string problem_name(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

// The seed of start s >= 1 of a problem (random_point_in_box).
unsigned start_seed(const Problem& problem, int s) { return 1000u * problem.tuning.seed + static_cast<unsigned>(s); }

// The runs of one robot-file problem: the main job's tuning stage (run_chain_pipeline up to
// kTune, without the three cases and identification) for every optimizer and start. Returns false when a stop request cut it short.
bool run_chain_problem(const Problem& problem, const std::string& path, const BenchSettings& settings,
                       BenchReport& report) {
  for (const std::string& name : settings.optimizers) {
    if (!bench_runs_optimizer(problem, name)) {
      report.not_run.push_back({problem_name(path), name, "not an optimizer of a robot file's tuning"});
      continue;
    }
    for (int s = 0; s < settings.starts; ++s) {
      Problem p = problem;
      p.tuning.optimizer = name;
      if (settings.max_evaluations > 0) p.tuning.max_evaluations = settings.max_evaluations;
      p.tuning.seed = problem.tuning.seed + static_cast<unsigned>(s);
      ChainPipelineIo io;
      io.last_stage = ChainStage::kTune;
      io.all_stages = false;
      io.tune_start_seed = s > 0 ? start_seed(problem, s) : 0u;
      BenchRun run;
      run.problem = problem_name(path);
      run.optimizer = name;
      run.start = s;
      try {
        const ChainPipelineSummary sum = run_chain_pipeline(p, io);
        run.baseline_cost = sum.tune_baseline_cost;
        run.status = sum.tune_status;
        run.message = sum.tune_message;
        run.wall_time_s = sum.tune_wall_time_s;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < sum.tune_history.size(); ++k) {
          best = std::min(best, sum.tune_history[k]);
          HistoryEntry h;
          h.evaluation = static_cast<int>(k + 1);
          h.cost = sum.tune_history[k];
          h.best_cost = best;
          run.history.push_back(h);
        }
        run.final_cost = run.history.empty() ? run.baseline_cost : best;
        run.simulations = static_cast<int>(sum.tune_history.size());
        run.gradient_evaluations = sum.tune_gradient_evaluations;
      } catch (const Interrupted&) {
        return false;  // a stopped chain run has no summary: it is not a row
      } catch (const std::exception& e) {
        // The problem itself fails (a baseline that does not run, a joint count this build
        // lacks, a model file that does not load): the same for every optimizer and start,
        // so it is reported once and the benchmark goes on with the other problems.
        report.not_run.push_back({problem_name(path), "every optimizer", std::string("the problem fails: ") + e.what()});
        if (settings.progress) settings.progress(problem_name(path) + ": not run: " + e.what());
        return true;
      }
      report.runs.push_back(run);
      if (settings.progress) {
        std::ostringstream line;
        line << run.problem << " " << run.optimizer << " start " << s << ": " << choice_name(run.status)
             << (run.message.empty() ? "" : " (" + run.message + ")") << ", cost "
             << run.final_cost << " in " << run.simulations << " evaluations";
        settings.progress(line.str());
      }
      if (tuning_stop_requested()) return false;
    }
  }
  return true;
}

}  // namespace

bool bench_runs_optimizer(const Problem& problem, const std::string& optimizer) {
  if (!problem.robot.file) return true;
  const std::vector<std::string> derivative_free = derivative_free_algorithms();
  return std::find(derivative_free.begin(), derivative_free.end(), optimizer) != derivative_free.end() ||
         is_gradient_algorithm(optimizer);
}

std::size_t bench_planned_runs(const BenchSettings& settings) {
  std::size_t total = 0;
  for (const std::string& path : settings.problems) {
    const Problem problem = load_problem(path);
    for (const std::string& name : settings.optimizers)
      if (bench_runs_optimizer(problem, name)) total += static_cast<std::size_t>(settings.starts);
  }
  return total;
}

BenchReport run_bench(const BenchSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  if (settings.starts < 1) throw Error("bench: --starts must be >= 1");
  std::vector<std::unique_ptr<Optimizer>> optimizers;
  for (const std::string& name : settings.optimizers) optimizers.push_back(make_optimizer(name));
  BenchReport report;
  report.planned_runs = bench_planned_runs(settings);
  for (const std::string& path : settings.problems) {
    const Problem problem = load_problem(path);
    if (tuning_stop_requested()) break;
    if (problem.robot.file) {
      if (!run_chain_problem(problem, path, settings, report)) break;
      continue;
    }
    std::unique_ptr<TuningObjective> objective_ptr;
    try {
      objective_ptr = std::make_unique<TuningObjective>(problem);
    } catch (const Interrupted&) {
      break;  // stopped during the baseline simulations
    }
    TuningObjective& objective = *objective_ptr;
    const GainSpace& space = objective.space();
    for (const auto& optimizer : optimizers) {
      for (int s = 0; s < settings.starts; ++s) {
        TuningSettings ts;
        ts.max_evaluations =
            settings.max_evaluations > 0 ? settings.max_evaluations : problem.tuning.max_evaluations;
        ts.seed = problem.tuning.seed + static_cast<unsigned>(s);
        ts.constraints = problem.tuning.constraint == TuningConstraint::kInequality;
        if (s > 0) ts.x0 = random_point_in_box(space.lower(), space.upper(), start_seed(problem, s));
        const TuningResult r = optimizer->minimize(objective, ts);
        BenchRun run;
        run.problem = problem_name(path);
        run.optimizer = optimizer->name();
        run.start = s;
        run.baseline_cost = r.baseline_cost;
        run.final_cost = r.history.empty() ? r.baseline_cost
                                           : std::min_element(r.history.begin(), r.history.end(),
                                                              [](const HistoryEntry& a, const HistoryEntry& b) {
                                                                return a.cost < b.cost;
                                                              })->cost;
        run.simulations = r.simulations;
        run.gradient_evaluations = r.gradient_evaluations;
        run.wall_time_s = r.wall_time_s;
        run.status = r.status;
        run.message = r.message;
        run.history = r.history;
        report.runs.push_back(run);
        if (settings.progress) {
          std::ostringstream line;
          line << run.problem << " " << run.optimizer << " start " << s << ": " << choice_name(r.status)
               << (r.message.empty() ? "" : " (" + r.message + ")")
               << ", cost " << run.final_cost << " in " << run.simulations << " simulations";
          settings.progress(line.str());
        }
        if (r.status == TuningStatus::kInterrupted) break;
      }
      if (tuning_stop_requested()) break;
    }
    if (tuning_stop_requested()) break;
  }
  std::map<std::string, double> best;  // over the runs with a finite cost
  for (const BenchRun& r : report.runs) {
    if (!std::isfinite(r.final_cost)) continue;
    auto it = best.find(r.problem);
    if (it == best.end() || r.final_cost < it->second) best[r.problem] = r.final_cost;
  }
  // A run cut short by the stop request is not a success, whatever its cost so far; nor is a
  // run without a finite cost.
  for (BenchRun& r : report.runs) {
    const auto it = best.find(r.problem);
    r.success = r.status != TuningStatus::kInterrupted && std::isfinite(r.final_cost) && it != best.end() &&
                r.final_cost <= 1.01 * it->second;
  }
  report.interrupted = tuning_stop_requested();
  if (report.interrupted) report.interrupted_by = stop_signal_name();
  if (report.runs.empty() && !report.interrupted) {
    std::string why;
    for (const BenchNotRun& n : report.not_run) why += "\n  " + n.problem + ": " + n.optimizer + ": " + n.reason;
    throw Error("bench: no optimizer ran on any of the " + std::to_string(settings.problems.size()) +
                " problems:" + why);
  }
  for (const auto& kv : best) report.best_known.push_back(kv);
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::vector<std::string> write_bench_outputs(const std::string& dir, const BenchReport& report,
                                             bool figure) {
  std::vector<std::string> files;
  const std::string csv = join_path(dir, "bench.csv");
  write_file_atomically(csv, [&](std::ostream& out) {
    out << "problem,optimizer,start,final_cost,simulations,gradient_evaluations,wall_time_s,"
           "success,baseline_cost,status,message\n";
    for (const BenchRun& r : report.runs)
      out << csv_field(r.problem) << "," << csv_field(r.optimizer) << "," << r.start << ","
          << r.final_cost << "," << r.simulations << "," << r.gradient_evaluations << ","
          << r.wall_time_s << "," << (r.success ? 1 : 0) << "," << r.baseline_cost << ","
          << csv_field(choice_name(r.status)) << "," << csv_field(r.message) << "\n";
  });
  files.push_back(csv);

  const std::string md = join_path(dir, "bench.md");
  write_file_atomically(md, [&](std::ostream& out) {
    out.precision(4);
    out << "# Gain-tuning benchmark\n\n";
    if (report.interrupted)
      out << "**INCOMPLETE: interrupted by " << report.interrupted_by << " after "
          << report.runs.size() << " of " << report.planned_runs
          << " runs; a run cut short by the interruption is not counted as a success, and "
             "the best known costs are those of the runs that were made.**\n\n";
    out
        << "Each optimizer from each start; success = final cost within 1 % of the best cost "
           "known for the problem (the best of this benchmark). Costs are relative to the "
           "best known; times are medians over the starts.\n\n";
    for (const auto& [problem, best] : report.best_known) {
      out << "## " << problem << "\n\nbest known cost " << best << "\n\n"
          << "| optimizer | best / known | median / known | success | median simulations | "
             "median gradients | median wall time [s] |\n|---|---|---|---|---|---|---|\n";
      std::map<std::string, std::vector<const BenchRun*>> by;
      std::vector<std::string> order;
      for (const BenchRun& r : report.runs) {
        if (r.problem != problem) continue;
        if (!by.count(r.optimizer)) order.push_back(r.optimizer);
        by[r.optimizer].push_back(&r);
      }
      for (const std::string& o : order) {
        std::vector<double> cost, sims, grads, time;
        int ok = 0;
        for (const BenchRun* r : by[o]) {
          cost.push_back(r->final_cost / best);
          sims.push_back(r->simulations);
          grads.push_back(r->gradient_evaluations);
          time.push_back(r->wall_time_s);
          ok += r->success;
        }
        out << "| " << o << " | " << *std::min_element(cost.begin(), cost.end()) << " | "
            << median(cost) << " | " << ok << "/" << by[o].size() << " | " << median(sims)
            << " | " << median(grads) << " | " << median(time) << " |\n";
      }
      out << "\n";
    }
    if (!report.not_run.empty()) {
      // One line per problem and reason: "- ur5: ipopt, LD_LBFGS (why)".
      out << "## Not run\n\n";
      std::vector<std::pair<std::string, std::string>> keys;  // (problem, reason), in order
      std::map<std::pair<std::string, std::string>, std::string> optimizers;
      for (const BenchNotRun& n : report.not_run) {
        const auto key = std::make_pair(n.problem, n.reason);
        std::string& list = optimizers[key];
        if (list.empty()) keys.push_back(key);
        list += (list.empty() ? "" : ", ") + n.optimizer;
      }
      for (const auto& key : keys) out << "- " << key.first << ": " << optimizers[key] << " (" << key.second << ")\n";
      out << "\n";
    }
    out << "Total wall time " << report.wall_time_s << " s.\n";
  });
  files.push_back(md);

  if (figure) {
    const std::string data_dir = join_path(dir, "bench_data");
    ensure_directory(data_dir);
    std::map<std::string, double> best(report.best_known.begin(), report.best_known.end());
    std::ostringstream body;
    const int panels = static_cast<int>(report.best_known.size());
    const int cols = panels > 1 ? 2 : 1, rows = (panels + cols - 1) / cols;
    body << "set termoption noenhanced\n"
         << "set multiplot layout " << rows << "," << cols
         << " title 'Gain tuning: best cost so far (start 0)'\n"
         << "set logscale y\nset logscale x\nset grid\nset key top right font ',7' samplen 2\n"
         << "set format y '%.3g'\nset ytics (1, 1.1, 1.25, 1.5, 2, 3, 5, 10, 20, 50, 100)\n"
         << "set xlabel 'simulations'\nset ylabel 'best cost / best known'\n";
    for (const auto& [problem, b] : report.best_known) {
      std::ostringstream plot;
      int curves = 0;
      double top = 1.0;
      for (const BenchRun& r : report.runs)
        if (r.problem == problem && r.start == 0 && !r.history.empty())
          top = std::max(top, r.history.front().best_cost / b);
      for (const BenchRun& r : report.runs) {
        if (r.problem != problem || r.start != 0) continue;
        const std::string file = join_path(data_dir, problem + "_" + r.optimizer + ".dat");
        write_file_atomically(file, [&](std::ostream& out) {
          out << "# simulation best_cost/best_known\n";
          for (const HistoryEntry& h : r.history)
            out << h.evaluation << " " << h.best_cost / b << "\n";
        });
        plot << (curves ? ", " : "plot ") << gnuplot_quote(file) << " using 1:2 with steps lw 1.5"
             << gnuplot_line_style(curves) << " title " << gnuplot_quote(r.optimizer);
        ++curves;
      }
      body << "set title " << gnuplot_quote(problem) << "\nset yrange [0.98:" << 1.05 * top << "]\n"
           << (curves ? plot.str() : "plot 1 notitle")
           << "\n";
    }
    body << "unset multiplot\n";
    for (const std::string& f : render_figure(dir, "bench_convergence", body.str(), 1200, 420 * rows))
      files.push_back(f);
  }
  return files;
}

}  // namespace robotune
