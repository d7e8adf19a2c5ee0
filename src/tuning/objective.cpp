#include "robotune/tuning/objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <type_traits>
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

TuningObjective::TuningObjective(const Problem& problem, TermsOnly) : problem_(tuning_problem(problem)) {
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
  reset();
}

TuningObjective::TuningObjective(const Problem& problem, ScenarioDistributor distributor)
    : TuningObjective(problem, TermsOnly{}) {
  distributor_ = std::move(distributor);
  // The baseline's scenarios, run once (through the distributor: an empty point): the failure
  // penalty is 100 times the mean cost of those that run to the end (there must be at least
  // one), and the baseline's J counts the others at that penalty.
  const ControllerGains<double, 4> gains = space_->baseline();
  const ScenarioRunner here = [&](const std::vector<int>& at) { return terms_at<double>(gains, at); };
  const std::vector<ScenarioTerm> terms = distribute(Eigen::VectorXd(), false, scenario_count(), here);
  throw_if_stop_requested("tuning (during the baseline simulations)");
  if (static_cast<int>(terms.size()) != scenario_count())
    throw Error("tuning: " + std::to_string(terms.size()) + " scenario terms came back for the baseline's " +
                std::to_string(scenario_count()) + " scenarios");
  double sum = 0.0;
  int ok = 0;
  for (const ScenarioTerm& term : terms)
    if (!term.failed) {
      sum += term.cost;
      ++ok;
    }
  if (ok == 0)
    throw NumericalFailure("tuning: no scenario runs to the end with the baseline gains (" +
                           terms.front().note + "); start from gains that do");
  failure_cost_ = 100.0 * std::max(sum / ok, 1e-12);
  const TuningEvaluationResult b = reduce(terms.data(), false);
  baseline_cost_ = b.cost > 0 ? b.cost : 1.0;
}

std::unique_ptr<TuningObjective> TuningObjective::terms_only(const Problem& problem) {
  return std::unique_ptr<TuningObjective>(new TuningObjective(problem, TermsOnly{}));
}

void TuningObjective::reset() {
  simulations_ = gradient_evaluations_ = failed_evaluations_ = 0;
  first_failure_.clear();
  history_.clear();
  best_x_ = space_->to_x(space_->baseline());
  best_cost_ = INFINITY;
}

template <typename Scalar>
std::vector<ScenarioTerm> TuningObjective::terms_at(const ControllerGains<Scalar, 4>& gains,
                                                    const std::vector<int>& indices) const {
  const int n = space_->size();
  const auto controller =
      make_controller<ScaraModel<double>, Scalar>(controller_, controller_model_, gains);
  const Vector<Scalar, 4> q0 = q0_.cast<Scalar>(), qd0 = qd0_.cast<Scalar>();
  std::vector<ScenarioTerm> out;
  out.reserve(indices.size());
  for (const int s : indices) {
    if (s < 0 || s >= scenario_count())
      throw Error("tuning: scenario " + std::to_string(s) + " asked for; the problem has " +
                  std::to_string(scenario_count()));
    const ScenarioSetup& sc = scenarios_[static_cast<std::size_t>(s)];
    const SimulationResult<Scalar, 4> r = std::visit(
        [&](const auto& ctrl) {
          return simulate_rk4<ScaraModel<double>, std::decay_t<decltype(ctrl)>, Scalar>(
              sc.plant, ctrl, *setpoints_, sc.settings, q0, qd0);
        },
        controller);
    ScenarioTerm term;
    const double cost = value_of(r.metrics.cost);
    term.failed = !r.ok() || !std::isfinite(cost);
    term.extras = Eigen::VectorXd::Zero(4);
    if (term.failed) {
      term.note = r.message.empty() ? "non-finite cost" : r.message;
      term.cost = std::isfinite(cost) ? cost : 0.0;  // the reduction adds the failure cost
    } else {
      term.cost = cost;
      for (int i = 0; i < 4; ++i) term.extras(i) = value_of(r.metrics.peak_command(i));
    }
    if constexpr (!std::is_same_v<Scalar, double>) {  // a failed term's derivatives are zero
      term.gradient = term.failed ? Eigen::VectorXd::Zero(n) : Eigen::VectorXd(r.metrics.cost.v.head(n));
      term.extras_gradient = Eigen::MatrixXd::Zero(4, n);
      if (!term.failed)
        for (int i = 0; i < 4; ++i) term.extras_gradient.row(i) = r.metrics.peak_command(i).v.head(n).transpose();
    }
    out.push_back(std::move(term));
  }
  return out;
}

std::vector<ScenarioTerm> TuningObjective::scenario_terms(const Eigen::VectorXd& x, const std::vector<int>& indices,
                                                          bool gradient) const {
  const int n = space_->size();
  if (x.size() != n && x.size() != 0)
    throw Error("tuning: a point of " + std::to_string(x.size()) + " coordinates for " + std::to_string(n) +
                " free gains");
  if (x.size() == 0 && gradient) throw Error("tuning: the baseline's scenario terms come without the gradient");
  std::vector<ScenarioTerm> out;
  if (x.size() == 0) {  // the baseline (ScenarioDistributor)
    out = terms_at<double>(space_->baseline(), indices);
  } else if (gradient) {
    std::vector<TuningJet> xj(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) xj[static_cast<std::size_t>(j)] = TuningJet(x(j), j);
    out = terms_at<TuningJet>(space_->to_gains(xj.data()), indices);
  } else {
    out = terms_at<double>(space_->to_gains(x.data()), indices);
  }
  // A stopped simulation ends early as a failure: not a term to reduce.
  throw_if_stop_requested("tuning");
  return out;
}

std::vector<ScenarioTerm> TuningObjective::distribute(const Eigen::VectorXd& points, bool gradient, int count,
                                                      const ScenarioRunner& here) const {
  return distributor_ ? distributor_(points, gradient, count, here)
                      : scenario_threads(threads_)(points, gradient, count, here);
}

std::vector<ScenarioTerm> TuningObjective::batch_terms(const Eigen::VectorXd& points, bool gradient) const {
  const int n = space_->size(), scenarios = scenario_count();
  const int pairs = static_cast<int>(points.size() / n) * scenarios;
  const ScenarioRunner here = [&](const std::vector<int>& at) {
    return batch_scenario_terms(points, n, scenarios, at, [&](const Eigen::VectorXd& x, const std::vector<int>& indices) {
      return scenario_terms(x, indices, gradient);
    });
  };
  std::vector<ScenarioTerm> terms;
  try {
    terms = distribute(points, gradient, pairs, here);
  } catch (const Interrupted&) {  // here or on another rank
    throw TuningStopped();
  }
  if (static_cast<int>(terms.size()) != pairs)
    throw Error("tuning: " + std::to_string(terms.size()) + " scenario terms came back for " + std::to_string(pairs) +
                " (point, scenario) pairs");
  return terms;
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

TuningEvaluationResult TuningObjective::reduce(const ScenarioTerm* terms, bool gradient) const {
  const std::size_t count = scenarios_.size();
  const int n = space_->size();
  for (std::size_t s = 0; s < count; ++s) {
    const ScenarioTerm& t = terms[s];
    if (t.extras.size() != 4 ||
        (gradient && (t.gradient.size() != n || t.extras_gradient.rows() != 4 || t.extras_gradient.cols() != n)))
      throw Error("tuning: scenario " + std::to_string(s) + "'s term has " + std::to_string(t.extras.size()) +
                  " peak commands and a gradient of " + std::to_string(t.gradient.size()) + "; expected 4" +
                  (gradient ? " and " + std::to_string(n) : std::string()));
  }
  // A failed scenario costs the failure penalty plus what it ran, its peak commands zero.
  auto cost_of = [&](const ScenarioTerm& t) { return t.failed ? failure_cost_ + t.cost : t.cost; };
  TuningEvaluationResult r;
  if (!gradient) {
    std::vector<double> costs(count);
    std::vector<Vector<double, 4>> peaks(count);
    for (std::size_t s = 0; s < count; ++s) {
      costs[s] = cost_of(terms[s]);
      peaks[s] = terms[s].extras;
    }
    const Aggregate<double> a = aggregate(costs, peaks, problem_.robot.limits, worst_case_, penalty_weight_);
    r.cost = a.penalized;
    r.value = penalty_ ? a.penalized : a.plain;
    r.scenario_costs = a.per_scenario;
    r.peak_command_ratio = a.ratio;
  } else {
    // The Jets the simulation had (their derivatives beyond the free gains are zero), so the
    // reduction is the one-process Jet arithmetic.
    std::vector<TuningJet> costs(count);
    std::vector<Vector<TuningJet, 4>> peaks(count);
    for (std::size_t s = 0; s < count; ++s) {
      const ScenarioTerm& t = terms[s];
      costs[s] = TuningJet(cost_of(t));
      costs[s].v.head(n) = t.gradient;
      for (int i = 0; i < 4; ++i) {
        peaks[s](i) = TuningJet(t.extras(i));
        peaks[s](i).v.head(n) = t.extras_gradient.row(i).transpose();
      }
    }
    const Aggregate<TuningJet> a = aggregate(costs, peaks, problem_.robot.limits, worst_case_, penalty_weight_);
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
  }
  for (std::size_t s = 0; s < count; ++s) {
    r.failed += terms[s].failed ? 1 : 0;
    if (terms[s].failed && r.note.empty()) r.note = terms[s].note;
  }
  return r;
}

TuningEvaluationResult TuningObjective::evaluate_gains(const ControllerGains<double, 4>& gains) const {
  const std::vector<ScenarioTerm> terms = scenario_threads(threads_)(
      Eigen::VectorXd(), false, scenario_count(), [&](const std::vector<int>& at) { return terms_at<double>(gains, at); });
  return reduce(terms.data(), false);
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
  const TuningEvaluationResult r = reduce(batch_terms(x, false).data(), false);
  if (tuning_stop_requested()) throw TuningStopped();  // cut short: not a cost to keep
  record(x, r, false);
  return r;
}

std::vector<TuningEvaluationResult> TuningObjective::evaluate_batch(const std::vector<Eigen::VectorXd>& points) {
  if (tuning_stop_requested()) throw TuningStopped();
  const Eigen::Index n = space_->size();
  Eigen::VectorXd stacked(n * static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (points[k].size() != n)
      throw Error("tuning: point " + std::to_string(k) + " of a batch has " + std::to_string(points[k].size()) +
                  " coordinates for " + std::to_string(n) + " free gains");
    stacked.segment(static_cast<Eigen::Index>(k) * n, n) = points[k];
  }
  std::vector<TuningEvaluationResult> out;
  if (points.empty()) return out;
  const std::vector<ScenarioTerm> terms = batch_terms(stacked, false);
  for (std::size_t k = 0; k < points.size(); ++k) out.push_back(reduce(&terms[k * scenarios_.size()], false));
  if (tuning_stop_requested()) throw TuningStopped();  // cut short: none of it is kept
  for (std::size_t k = 0; k < points.size(); ++k) record(points[k], out[k], false);
  return out;
}

TuningEvaluationResult TuningObjective::evaluate_with_gradient(const Eigen::VectorXd& x) {
  if (tuning_stop_requested()) throw TuningStopped();
  const int n = space_->size();
  TuningEvaluationResult r;
  if (exact_gradient_) {
    r = reduce(batch_terms(x, true).data(), true);
  } else {
    // Central differences, step 1e-6 in the optimizer's coordinates: x and the 2n points
    // around it as one batch.
    Eigen::VectorXd points(static_cast<Eigen::Index>(2 * n + 1) * n);
    std::vector<double> step(static_cast<std::size_t>(n));
    points.head(n) = x;
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
      step[static_cast<std::size_t>(j)] = h;
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      points.segment(static_cast<Eigen::Index>(1 + 2 * j) * n, n) = xp;
      points.segment(static_cast<Eigen::Index>(2 + 2 * j) * n, n) = xm;
    }
    const std::vector<ScenarioTerm> terms = batch_terms(points, false);
    const std::size_t s = scenarios_.size();
    r = reduce(terms.data(), false);
    r.gradient.resize(n);
    r.peak_command_gradient.resize(4, n);
    for (int j = 0; j < n; ++j) {
      const TuningEvaluationResult a = reduce(&terms[static_cast<std::size_t>(1 + 2 * j) * s], false);
      const TuningEvaluationResult b = reduce(&terms[static_cast<std::size_t>(2 + 2 * j) * s], false);
      const double h = step[static_cast<std::size_t>(j)];
      r.gradient(j) = (a.value - b.value) / (2 * h);
      r.peak_command_gradient.col(j) = (a.peak_command_ratio - b.peak_command_ratio) / (2 * h);
    }
  }
  if (tuning_stop_requested()) throw TuningStopped();  // cut short: not a cost to keep
  record(x, r, true);
  return r;
}

}  // namespace robotune
