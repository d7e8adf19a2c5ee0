#include "robotune/tuning/objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>
#include <variant>

#include <ceres/jet.h>

#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/tuning/evaluation_threads.hpp"

namespace robotune {
namespace {

std::atomic<int> g_evaluation_threads{0};  // 0: one per core

using TuningJet = ceres::Jet<double, kGainSlots>;

}  // namespace

// The process-wide stop flag (SIGINT, SIGTERM): the simulator polls it at every node.
void request_tuning_stop() { request_stop(); }
void clear_tuning_stop() { clear_stop(); }
bool tuning_stop_requested() { return stop_requested(); }

void set_evaluation_threads(int threads) {
  if (threads < 0) throw Error("threads = " + std::to_string(threads) + ": must be >= 1 (or 0: one per core)");
  g_evaluation_threads = threads;
}

int evaluation_threads() {
  const int n = g_evaluation_threads;
  return n > 0 ? n : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

Problem tuning_problem(const Problem& problem) {
  Problem p = problem;
  const TuningEvaluation& e = problem.tuning.evaluation;
  p.controller.type = problem.tuning.controller;
  if (e.sample_period) p.controller.sample_period = *e.sample_period;
  if (e.noise_q) p.simulation.noise_q = *e.noise_q;
  if (e.noise_qd) p.simulation.noise_qd = *e.noise_qd;
  if (e.weights) p.cost.weights = *e.weights;
  if (e.effort_weight) p.cost.effort_weight = *e.effort_weight;
  if (e.chattering_weight) p.cost.chattering_weight = *e.chattering_weight;
  if (e.setpoints) p.controller.setpoints = *e.setpoints;
  return p;
}

TuningObjective::TuningObjective(const Problem& problem) : problem_(tuning_problem(problem)) {
  threads_ = evaluation_threads();
  const SimulationSetup base = make_simulation_setup(problem_);
  controller_ = base.controller;
  controller_model_ = base.controller_model;
  setpoints_ = base.setpoints;
  q0_ = base.q0;
  qd0_ = base.qd0;
  space_ = std::make_unique<GainSpace>(
      problem_.tuning.free.empty() ? default_free_gains(problem_.tuning.controller)
                                   : problem_.tuning.free,
      base.gains);
  const TuningSection& t = problem_.tuning;
  worst_case_ = t.aggregate == ScenarioAggregate::kWorst;
  penalty_weight_ = t.penalty_weight;
  exact_gradient_ = t.gradient == GradientMethod::kExact;
  std::vector<Scenario> list = t.scenarios;
  if (list.empty()) list.push_back({problem_.plant_payload, 1.0, problem_.simulation.seed, std::nullopt});
  for (const Scenario& s : list) {
    ScenarioSetup sc{ScaraModel<double>::from_physical(problem_.robot.scara, s.payload, problem_.robot.limits)
                         .with_scaled_masses(s.mass_scale),
                     base.settings};
    sc.settings.seed = s.noise_seed;
    scenarios_.push_back(sc);
  }
  // The failure penalty is 100 times the mean cost of the baseline's scenarios that run
  // to the end; the baseline must have at least one.
  std::vector<double> costs;
  std::vector<Vector<double, 4>> peaks;
  std::vector<int> failed;
  std::vector<std::string> notes;
  run_scenarios<double>(space_->baseline(), costs, peaks, failed, notes);
  throw_if_stop_requested("tuning (during the baseline simulations)");
  double sum = 0.0;
  int ok = 0;
  for (std::size_t s = 0; s < costs.size(); ++s)
    if (!failed[s]) {
      sum += costs[s];
      ++ok;
    }
  if (ok == 0)
    throw NumericalFailure("tuning: no scenario runs to the end with the baseline gains (" +
                           notes.front() + "); start from gains that do");
  failure_cost_ = 100.0 * std::max(sum / ok, 1e-12);
  const TuningEvaluationResult b = evaluate_gains(space_->baseline());
  throw_if_stop_requested("tuning (during the baseline simulations)");
  baseline_cost_ = b.cost > 0 ? b.cost : 1.0;
  reset();
}

void TuningObjective::reset() {
  simulations_ = gradient_evaluations_ = failed_evaluations_ = 0;
  first_failure_.clear();
  history_.clear();
  best_x_ = space_->to_x(space_->baseline());
  best_cost_ = INFINITY;
}

template <typename Scalar>
void TuningObjective::run_scenarios(const ControllerGains<Scalar, 4>& gains,
                                    std::vector<Scalar>& costs,
                                    std::vector<Vector<Scalar, 4>>& peaks,
                                    std::vector<int>& failed,
                                    std::vector<std::string>& notes) const {
  const std::size_t n = scenarios_.size();
  costs.assign(n, Scalar(0));
  peaks.assign(n, Vector<Scalar, 4>::Zero());
  failed.assign(n, 0);
  notes.assign(n, "");
  const auto controller =
      make_controller<ScaraModel<double>, Scalar>(controller_, controller_model_, gains);
  const Vector<Scalar, 4> q0 = q0_.cast<Scalar>(), qd0 = qd0_.cast<Scalar>();
  // Scenario s runs on worker s mod T; each writes only its own slots, so the result is
  // the same for any number of threads.
  auto run_one = [&](std::size_t s) {
    const ScenarioSetup& sc = scenarios_[s];
    const SimulationResult<Scalar, 4> r = std::visit(
        [&](const auto& ctrl) {
          return simulate_rk4<ScaraModel<double>, std::decay_t<decltype(ctrl)>, Scalar>(
              sc.plant, ctrl, *setpoints_, sc.settings, q0, qd0);
        },
        controller);
    costs[s] = r.metrics.cost;
    peaks[s] = r.metrics.peak_command;
    if (!r.ok() || !std::isfinite(value_of(r.metrics.cost))) {
      failed[s] = 1;
      notes[s] = r.message.empty() ? "non-finite cost" : r.message;
      const double so_far = std::isfinite(value_of(r.metrics.cost)) ? value_of(r.metrics.cost) : 0.0;
      costs[s] = Scalar(failure_cost_ + so_far);
      peaks[s] = Vector<Scalar, 4>::Zero();
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads_), n);
  if (workers <= 1) {
    for (std::size_t s = 0; s < n; ++s) run_one(s);
    return;
  }
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::mutex error_mutex;
  for (std::size_t w = 1; w < workers; ++w)
    pool.emplace_back([&, w] {
      try {
        for (std::size_t s = w; s < n; s += workers) run_one(s);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = std::current_exception();
      }
    });
  try {
    for (std::size_t s = 0; s < n; s += workers) run_one(s);
  } catch (...) {
    std::lock_guard<std::mutex> lock(error_mutex);
    error = std::current_exception();
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

namespace {

// Aggregates of the per-scenario costs (mean or worst case) with and without the
// peak-command penalty, and the largest peak-command ratio per joint.
template <typename Scalar>
struct Aggregate {
  Scalar plain = Scalar(0), penalized = Scalar(0);
  std::vector<Scalar> per_scenario;  // penalized
  Vector<Scalar, 4> ratio = Vector<Scalar, 4>::Zero();
};

template <typename Scalar>
Aggregate<Scalar> aggregate(const std::vector<Scalar>& costs,
                            const std::vector<Vector<Scalar, 4>>& peaks,
                            const JointLimits<4>& lim, bool worst, double weight) {
  Aggregate<Scalar> a;
  const double n = static_cast<double>(costs.size());
  for (std::size_t s = 0; s < costs.size(); ++s) {
    Scalar c = costs[s];
    for (int i = 0; i < 4; ++i) {
      const Scalar r = peaks[s](i) / lim.effort[i];
      if (r > a.ratio(i)) a.ratio(i) = r;
      if (r > Scalar(1)) c += weight * (r - Scalar(1)) * (r - Scalar(1));
    }
    a.per_scenario.push_back(c);
    if (worst) {
      if (s == 0 || costs[s] > a.plain) a.plain = costs[s];
      if (s == 0 || c > a.penalized) a.penalized = c;
    } else {
      a.plain += costs[s] / n;
      a.penalized += c / n;
    }
  }
  return a;
}

}  // namespace

TuningEvaluationResult TuningObjective::evaluate_gains(const ControllerGains<double, 4>& gains) const {
  std::vector<double> costs;
  std::vector<Vector<double, 4>> peaks;
  std::vector<int> failed;
  std::vector<std::string> notes;
  run_scenarios<double>(gains, costs, peaks, failed, notes);
  TuningEvaluationResult r;
  const Aggregate<double> a =
      aggregate(costs, peaks, problem_.robot.limits, worst_case_, penalty_weight_);
  r.cost = a.penalized;
  r.value = penalty_ ? a.penalized : a.plain;
  r.scenario_costs = a.per_scenario;
  r.peak_command_ratio = a.ratio;
  for (std::size_t s = 0; s < failed.size(); ++s) {
    r.failed += failed[s];
    if (failed[s] && r.note.empty()) r.note = notes[s];
  }
  return r;
}

void TuningObjective::record(const Eigen::VectorXd& x, const TuningEvaluationResult& r,
                             bool gradient) {
  ++simulations_;
  if (gradient) ++gradient_evaluations_;
  if (r.failed > 0) {
    ++failed_evaluations_;
    if (first_failure_.empty()) first_failure_ = r.note;
  }
  if (r.cost < best_cost_) {
    best_cost_ = r.cost;
    best_x_ = x;
  }
  history_.push_back({simulations_, r.cost, best_cost_, gradient, x});
  if (on_evaluation) on_evaluation(r);
}

TuningEvaluationResult TuningObjective::evaluate(const Eigen::VectorXd& x) {
  if (tuning_stop_requested()) throw TuningStopped();
  const TuningEvaluationResult r = evaluate_gains(space_->to_gains(x.data()));
  if (tuning_stop_requested()) throw TuningStopped();  // cut short: not a cost to keep
  record(x, r, false);
  return r;
}

TuningEvaluationResult TuningObjective::evaluate_with_gradient(const Eigen::VectorXd& x) {
  if (tuning_stop_requested()) throw TuningStopped();
  const int n = space_->size();
  TuningEvaluationResult r;
  if (exact_gradient_) {
    std::vector<TuningJet> xj(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) xj[j] = TuningJet(x(j), j);
    std::vector<TuningJet> costs;
    std::vector<Vector<TuningJet, 4>> peaks;
    std::vector<int> failed;
    std::vector<std::string> notes;
    run_scenarios<TuningJet>(space_->to_gains(xj.data()), costs, peaks, failed, notes);
    const Aggregate<TuningJet> a =
        aggregate(costs, peaks, problem_.robot.limits, worst_case_, penalty_weight_);
    const TuningJet& value = penalty_ ? a.penalized : a.plain;
    r.cost = a.penalized.a;
    r.value = value.a;
    r.gradient = value.v.head(n);
    r.peak_command_gradient.resize(4, n);
    for (int i = 0; i < 4; ++i) {
      r.peak_command_ratio(i) = a.ratio(i).a;
      r.peak_command_gradient.row(i) = a.ratio(i).v.head(n).transpose();
    }
    for (const TuningJet& c : a.per_scenario) r.scenario_costs.push_back(c.a);
    for (std::size_t s = 0; s < failed.size(); ++s) {
      r.failed += failed[s];
      if (failed[s] && r.note.empty()) r.note = notes[s];
    }
  } else {
    // Central differences, step 1e-6 in the optimizer's coordinates.
    r = evaluate_gains(space_->to_gains(x.data()));
    r.gradient.resize(n);
    r.peak_command_gradient.resize(4, n);
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const TuningEvaluationResult a = evaluate_gains(space_->to_gains(xp.data()));
      const TuningEvaluationResult b = evaluate_gains(space_->to_gains(xm.data()));
      r.gradient(j) = (a.value - b.value) / (2 * h);
      r.peak_command_gradient.col(j) = (a.peak_command_ratio - b.peak_command_ratio) / (2 * h);
    }
  }
  if (tuning_stop_requested()) throw TuningStopped();  // cut short: not a cost to keep
  record(x, r, true);
  return r;
}

}  // namespace robotune
