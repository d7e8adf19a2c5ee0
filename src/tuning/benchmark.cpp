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
#include "robotune/io/input_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/box_minimizer.hpp"

#include <nlohmann/json.hpp>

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

// Whether the planned run `index` is one of settings.shard's.
bool in_shard(const BenchSettings& settings, std::size_t index) {
  return index % static_cast<std::size_t>(settings.shards) == static_cast<std::size_t>(settings.shard - 1);
}

void check_shard(const BenchSettings& settings) {
  if (settings.shards < 1 || settings.shard < 1 || settings.shard > settings.shards)
    throw Error("bench: shard " + std::to_string(settings.shard) + "/" + std::to_string(settings.shards) +
                ": expected I/K with 1 <= I <= K");
}

// The best final cost per problem over `report`'s runs, and each run's success against it.
void rank_runs(BenchReport& report) {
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
  report.best_known.assign(best.begin(), best.end());
}

// Sorts the not-run entries as one run lists them: by problem in the suite (`names`), the
// skipped optimizers before the failure.
void sort_not_run(BenchReport& report, const std::vector<std::string>& names) {
  auto key = [&](const BenchNotRun& n) {
    std::size_t i = 0;
    while (i < names.size() && names[i] != n.problem) ++i;
    return std::make_pair(i, n.optimizer == "every optimizer");
  };
  std::stable_sort(report.not_run.begin(), report.not_run.end(),
                   [&](const BenchNotRun& a, const BenchNotRun& b) { return key(a) < key(b); });
}

// The seed of start s >= 1 of a problem (random_point_in_box).
unsigned start_seed(const Problem& problem, int s) { return 1000u * problem.tuning.seed + static_cast<unsigned>(s); }

// A run of a robot-file problem: the main job's tuning stage (run_chain_pipeline up to
// kTune, without the three cases and identification). Throws what the problem throws.
BenchRun run_chain_start(const Problem& problem, const BenchSettings& settings, const std::string& name, int s) {
  Problem p = problem;
  p.tuning.optimizer = name;
  if (settings.max_evaluations > 0) p.tuning.max_evaluations = settings.max_evaluations;
  p.tuning.seed = problem.tuning.seed + static_cast<unsigned>(s);
  ChainPipelineIo io;
  io.last_stage = ChainStage::kTune;
  io.all_stages = false;
  io.tune_start_seed = s > 0 ? start_seed(problem, s) : 0u;
  const ChainPipelineSummary sum = run_chain_pipeline(p, io);
  BenchRun run;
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
  return run;
}

// A run of a SCARA problem on its objective.
BenchRun run_scara_start(const Problem& problem, const BenchSettings& settings, TuningObjective& objective,
                         Optimizer& optimizer, int s) {
  TuningSettings ts;
  ts.max_evaluations = settings.max_evaluations > 0 ? settings.max_evaluations : problem.tuning.max_evaluations;
  ts.seed = problem.tuning.seed + static_cast<unsigned>(s);
  ts.constraints = problem.tuning.constraint == TuningConstraint::kInequality;
  const GainSpace& space = objective.space();
  if (s > 0) ts.x0 = random_point_in_box(space.lower(), space.upper(), start_seed(problem, s));
  const TuningResult r = optimizer.minimize(objective, ts);
  BenchRun run;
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
  return run;
}

}  // namespace

void check_bench_ran(const BenchReport& report, std::size_t problems, const std::string& who) {
  if (!report.runs.empty() || report.interrupted) return;
  std::string why;
  for (const BenchNotRun& n : report.not_run) why += "\n  " + n.problem + ": " + n.optimizer + ": " + n.reason;
  throw Error(who + ": no optimizer ran on any of the " + std::to_string(problems) + " problems:" + why);
}

bool bench_runs_optimizer(const Problem& problem, const std::string& optimizer) {
  if (!problem.robot.file) return true;
  const std::vector<std::string> derivative_free = derivative_free_algorithms();
  return std::find(derivative_free.begin(), derivative_free.end(), optimizer) != derivative_free.end() ||
         is_gradient_algorithm(optimizer);
}

struct BenchRunner::Impl {
  BenchSettings settings;
  std::vector<Problem> problems;
  std::vector<BenchPlannedRun> plan;
  std::map<std::string, std::unique_ptr<Optimizer>> optimizers;
  std::map<std::size_t, std::unique_ptr<TuningObjective>> objectives;  // per SCARA problem
  std::map<std::size_t, BenchNotRun> failed;                            // per problem that fails
};

BenchRunner::BenchRunner(const BenchSettings& settings) : impl_(std::make_unique<Impl>()) {
  if (settings.starts < 1) throw Error("bench: --starts must be >= 1");
  check_shard(settings);
  Impl& m = *impl_;
  m.settings = settings;
  for (const std::string& name : settings.optimizers) m.optimizers.emplace(name, make_optimizer(name));
  for (std::size_t i = 0; i < settings.problems.size(); ++i) {
    m.problems.push_back(load_problem(settings.problems[i]));
    for (const std::string& name : settings.optimizers)
      if (bench_runs_optimizer(m.problems.back(), name))
        for (int s = 0; s < settings.starts; ++s)
          m.plan.push_back({m.plan.size(), i, name, s, m.problems.back().robot.file.has_value()});
  }
}

BenchRunner::~BenchRunner() = default;

const std::vector<BenchPlannedRun>& BenchRunner::plan() const { return impl_->plan; }

std::vector<BenchNotRun> BenchRunner::skipped() const {
  std::vector<BenchNotRun> out;
  for (std::size_t i = 0; i < impl_->problems.size(); ++i)
    for (const std::string& name : impl_->settings.optimizers)
      if (!bench_runs_optimizer(impl_->problems[i], name))
        out.push_back({problem_name(impl_->settings.problems[i]), name, "not an optimizer of a robot file's tuning"});
  return out;
}

BenchOutcome BenchRunner::run(std::size_t index) {
  Impl& m = *impl_;
  const BenchPlannedRun& planned = m.plan.at(index);
  const Problem& problem = m.problems[planned.problem];
  const std::string name = problem_name(m.settings.problems[planned.problem]);
  BenchOutcome out;
  const auto failed = m.failed.find(planned.problem);
  if (failed != m.failed.end()) {  // reported once, with its first run
    out.kind = BenchOutcome::kProblemFailed;
    out.not_run = failed->second;
    return out;
  }
  try {
    if (problem.robot.file) {
      out.run = run_chain_start(problem, m.settings, planned.optimizer, planned.start);
    } else {
      auto& objective = m.objectives[planned.problem];
      if (!objective) objective = std::make_unique<TuningObjective>(problem);  // its baseline simulations
      out.run = run_scara_start(problem, m.settings, *objective, *m.optimizers.at(planned.optimizer), planned.start);
    }
  } catch (const Interrupted&) {
    out.kind = BenchOutcome::kStopped;  // a stopped chain run, or a stopped baseline: no row
    return out;
  } catch (const std::exception& e) {
    if (!problem.robot.file) throw;  // a SCARA baseline that fails stops the benchmark, as before
    // The problem itself fails (a baseline that does not run, a joint count this build lacks,
    // a model file that does not load): the same for every optimizer and start, so it is
    // reported once and the benchmark goes on with the other problems.
    out.kind = BenchOutcome::kProblemFailed;
    out.not_run = {name, "every optimizer", std::string("the problem fails: ") + e.what()};
    m.failed.emplace(planned.problem, out.not_run);
    return out;
  }
  out.kind = BenchOutcome::kRun;
  out.run.index = index;
  out.run.problem = name;
  out.run.optimizer = planned.optimizer;
  out.run.start = planned.start;
  return out;
}

std::string BenchRunner::progress_line(const BenchOutcome& o) const {
  std::ostringstream line;
  if (o.kind == BenchOutcome::kProblemFailed) {
    line << o.not_run.problem << ": not run: " << o.not_run.reason;
  } else {
    const BenchRun& r = o.run;
    const bool chain = impl_->problems[impl_->plan.at(r.index).problem].robot.file.has_value();
    line << r.problem << " " << r.optimizer << " start " << r.start << ": " << choice_name(r.status)
         << (r.message.empty() ? "" : " (" + r.message + ")") << ", cost " << r.final_cost << " in "
         << r.simulations << (chain ? " evaluations" : " simulations");
  }
  return line.str();
}

void add_outcome(BenchOutcome outcome, BenchReport& report) {
  if (outcome.kind == BenchOutcome::kRun) {
    report.runs.push_back(std::move(outcome.run));
    return;
  }
  if (outcome.kind != BenchOutcome::kProblemFailed) return;
  const BenchNotRun& n = outcome.not_run;
  for (const BenchNotRun& m : report.not_run)
    if (m.problem == n.problem && m.optimizer == n.optimizer && m.reason == n.reason) return;
  report.not_run.push_back(n);
}

void BenchRunner::finish(BenchReport& report) const {
  std::sort(report.runs.begin(), report.runs.end(),
            [](const BenchRun& a, const BenchRun& b) { return a.index < b.index; });
  std::vector<std::string> names;
  for (const std::string& p : impl_->settings.problems) names.push_back(problem_name(p));
  sort_not_run(report, names);
  rank_runs(report);
}

std::size_t bench_planned_runs(const BenchSettings& settings) {
  check_shard(settings);
  std::size_t all = 0, mine = 0;
  for (const std::string& path : settings.problems) {
    const Problem problem = load_problem(path);
    for (const std::string& name : settings.optimizers)
      if (bench_runs_optimizer(problem, name)) all += static_cast<std::size_t>(settings.starts);
  }
  for (std::size_t k = 0; k < all; ++k) mine += in_shard(settings, k);
  return mine;
}

BenchReport run_bench(const BenchSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  BenchRunner runner(settings);
  BenchReport report;
  report.shard = settings.shard;
  report.shards = settings.shards;
  report.not_run = runner.skipped();
  for (const BenchPlannedRun& p : runner.plan()) {
    if (!in_shard(settings, p.index)) continue;
    ++report.planned_runs;
  }
  for (const BenchPlannedRun& p : runner.plan()) {
    if (!in_shard(settings, p.index)) continue;
    if (tuning_stop_requested()) break;
    BenchOutcome o = runner.run(p.index);
    if (o.kind == BenchOutcome::kStopped) break;
    const bool first_failure = o.kind == BenchOutcome::kProblemFailed &&
                               std::none_of(report.not_run.begin(), report.not_run.end(), [&](const BenchNotRun& n) {
                                 return n.problem == o.not_run.problem && n.optimizer == o.not_run.optimizer;
                               });
    if (settings.progress && (o.kind == BenchOutcome::kRun || first_failure)) settings.progress(runner.progress_line(o));
    const bool interrupted = o.kind == BenchOutcome::kRun && o.run.status == TuningStatus::kInterrupted;
    add_outcome(std::move(o), report);
    if (interrupted) break;
  }
  runner.finish(report);
  report.interrupted = tuning_stop_requested();
  if (report.interrupted) report.interrupted_by = stop_signal_name();
  // A shard may own no run, or only runs of a failing problem: merge_bench_shards checks the whole.
  if (settings.shards == 1) check_bench_ran(report, settings.problems.size(), "bench");
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

namespace {

constexpr const char* kShardFormat = "robotune bench shard";
constexpr int kShardVersion = 1;

// A double as JSON: finite numbers as numbers (nlohmann writes them to round trip), the
// others as "inf", "-inf" or "nan" (JSON has no such numbers).
nlohmann::json number_json(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double number_of(const nlohmann::json& j, const std::string& where) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string t = j.get<std::string>();
    if (t == "inf") return std::numeric_limits<double>::infinity();
    if (t == "-inf") return -std::numeric_limits<double>::infinity();
    if (t == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw Error(where + ": expected a number, got " + j.dump());
}

// The settings that make two shards parts of the same benchmark.
nlohmann::json plan_json(const BenchSettings& settings) {
  std::vector<std::string> problems;
  for (const std::string& p : settings.problems) problems.push_back(problem_name(p));
  return {{"problems", problems},
          {"optimizers", settings.optimizers},
          {"starts", settings.starts},
          {"max_evaluations", settings.max_evaluations},
          {"shards", settings.shards}};
}

}  // namespace

namespace {

nlohmann::json run_json(const BenchRun& r) {
  nlohmann::json history = nlohmann::json::array();
  for (const HistoryEntry& h : r.history)
    history.push_back({h.evaluation, number_json(h.cost), number_json(h.best_cost), h.gradient});
  return {{"index", r.index},
          {"problem", r.problem},
          {"optimizer", r.optimizer},
          {"start", r.start},
          {"baseline_cost", number_json(r.baseline_cost)},
          {"final_cost", number_json(r.final_cost)},
          {"simulations", r.simulations},
          {"gradient_evaluations", r.gradient_evaluations},
          {"wall_time_s", r.wall_time_s},
          {"status", choice_name(r.status)},
          {"message", r.message},
          {"history", history}};
}

BenchRun run_from_json(const nlohmann::json& r, const std::string& where_file) {
  BenchRun run;
  const std::string where = where_file + ": run " + r.at("index").dump();
  run.index = r.at("index").get<std::size_t>();
  run.problem = r.at("problem").get<std::string>();
  run.optimizer = r.at("optimizer").get<std::string>();
  run.start = r.at("start").get<int>();
  run.baseline_cost = number_of(r.at("baseline_cost"), where + " baseline_cost");
  run.final_cost = number_of(r.at("final_cost"), where + " final_cost");
  run.simulations = r.at("simulations").get<int>();
  run.gradient_evaluations = r.at("gradient_evaluations").get<int>();
  run.wall_time_s = r.at("wall_time_s").get<double>();
  run.status = parse_choice<TuningStatus>(r.at("status").get<std::string>(), where + " status");
  run.message = r.at("message").get<std::string>();
  for (const auto& h : r.at("history")) {
    HistoryEntry e;
    e.evaluation = h.at(0).get<int>();
    e.cost = number_of(h.at(1), where + " history");
    e.best_cost = number_of(h.at(2), where + " history");
    e.gradient = h.at(3).get<bool>();
    run.history.push_back(e);
  }
  return run;
}

nlohmann::json not_run_json(const BenchNotRun& n) {
  return {{"problem", n.problem}, {"optimizer", n.optimizer}, {"reason", n.reason}};
}

BenchNotRun not_run_from_json(const nlohmann::json& n) {
  return {n.at("problem").get<std::string>(), n.at("optimizer").get<std::string>(), n.at("reason").get<std::string>()};
}

}  // namespace

std::string bench_outcome_text(const BenchOutcome& outcome) {
  static const char* const kinds[] = {"run", "problem_failed", "stopped"};
  nlohmann::json j{{"kind", kinds[outcome.kind]}};
  if (outcome.kind == BenchOutcome::kRun) j["run"] = run_json(outcome.run);
  if (outcome.kind == BenchOutcome::kProblemFailed) j["not_run"] = not_run_json(outcome.not_run);
  return j.dump();
}

BenchOutcome bench_outcome_from_text(const std::string& text, const std::string& where) {
  BenchOutcome out;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    const std::string kind = j.at("kind").get<std::string>();
    if (kind == "run") {
      out.kind = BenchOutcome::kRun;
      out.run = run_from_json(j.at("run"), where);
    } else if (kind == "problem_failed") {
      out.kind = BenchOutcome::kProblemFailed;
      out.not_run = not_run_from_json(j.at("not_run"));
    } else if (kind == "stopped") {
      out.kind = BenchOutcome::kStopped;
    } else {
      throw Error(where + ": unknown outcome '" + kind + "'");
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + ": not a benchmark outcome: " + e.what());
  }
  return out;
}

void write_bench_shard(const std::string& path, const BenchSettings& settings, const BenchReport& report) {
  nlohmann::json j;
  j["format"] = kShardFormat;
  j["version"] = kShardVersion;
  j["shard"] = settings.shard;
  j["plan"] = plan_json(settings);
  j["planned_runs"] = report.planned_runs;
  j["wall_time_s"] = report.wall_time_s;
  j["interrupted"] = report.interrupted;
  j["interrupted_by"] = report.interrupted_by;
  j["runs"] = nlohmann::json::array();
  for (const BenchRun& r : report.runs) j["runs"].push_back(run_json(r));
  j["not_run"] = nlohmann::json::array();
  for (const BenchNotRun& n : report.not_run) j["not_run"].push_back(not_run_json(n));
  const std::string text = j.dump(1);
  write_file_atomically(path, [&](std::ostream& out) { out << text << "\n"; });
}

BenchReport merge_bench_shards(const std::vector<std::string>& paths) {
  if (paths.empty()) throw Error("bench --merge: no shard to merge");
  BenchReport merged;
  nlohmann::json plan;
  std::string plan_file;
  std::map<int, std::string> seen;  // shard → its file
  std::vector<std::string> problems;
  for (const std::string& path : paths) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_input_file(path, "bench shard file"));
    } catch (const nlohmann::json::exception& e) {
      throw Error(path + ": not a bench shard file (robotune bench --shard I/K writes one): " + e.what());
    }
    try {
      if (!j.is_object() || j.value("format", "") != kShardFormat)
        throw Error(path + ": not a bench shard file (robotune bench --shard I/K writes one)");
      if (j.at("version").get<int>() != kShardVersion)
        throw Error(path + ": shard file version " + j.at("version").dump() + ", this robotune reads version " +
                    std::to_string(kShardVersion));
      const int shard = j.at("shard").get<int>();
      if (plan_file.empty()) {
        plan = j.at("plan");
        plan_file = path;
        for (const auto& p : plan.at("problems")) problems.push_back(p.get<std::string>());
      } else {
        for (const auto& [key, value] : plan.items())
          if (j.at("plan").value(key, nlohmann::json()) != value)
            throw Error(path + ": not a shard of the same benchmark as " + plan_file + ": " + key + " " +
                        j.at("plan").value(key, nlohmann::json()).dump() + " against " + value.dump());
      }
      const int shards = plan.at("shards").get<int>();
      if (shard < 1 || shard > shards)
        throw Error(path + ": shard " + std::to_string(shard) + " of " + std::to_string(shards));
      if (seen.count(shard))
        throw Error(path + ": shard " + std::to_string(shard) + "/" + std::to_string(shards) + " is also " +
                    seen[shard]);
      seen[shard] = path;
      merged.planned_runs += j.at("planned_runs").get<std::size_t>();
      merged.wall_time_s = std::max(merged.wall_time_s, j.at("wall_time_s").get<double>());
      if (j.at("interrupted").get<bool>() && !merged.interrupted) {
        merged.interrupted = true;
        merged.interrupted_by = j.at("interrupted_by").get<std::string>() + " (shard " + std::to_string(shard) + ")";
      }
      for (const auto& r : j.at("runs")) merged.runs.push_back(run_from_json(r, path));
      for (const auto& n : j.at("not_run")) {
        BenchOutcome listed;  // an entry every shard lists (a skipped optimizer) is kept once
        listed.kind = BenchOutcome::kProblemFailed;
        listed.not_run = not_run_from_json(n);
        add_outcome(std::move(listed), merged);
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error(path + ": not a bench shard file (robotune bench --shard I/K writes one): " + e.what());
    }
  }
  const int shards = plan.at("shards").get<int>();
  std::string missing;
  for (int k = 1; k <= shards; ++k)
    if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw Error("bench --merge: shard" + std::string(missing.find(',') == std::string::npos ? " " : "s ") + missing +
                " of " + std::to_string(shards) + " missing (given: " + std::to_string(seen.size()) + ")");
  std::sort(merged.runs.begin(), merged.runs.end(),
            [](const BenchRun& a, const BenchRun& b) { return a.index < b.index; });
  for (std::size_t k = 1; k < merged.runs.size(); ++k)
    if (merged.runs[k].index == merged.runs[k - 1].index)
      throw Error("bench --merge: run " + std::to_string(merged.runs[k].index) + " is in two shards");
  sort_not_run(merged, problems);
  rank_runs(merged);
  check_bench_ran(merged, problems.size(), "bench --merge");
  return merged;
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
