#pragma once
//! The gain-tuning objective: the aggregate (mean or worst case) over a scenario set of the
//! simulation cost of simulation/metrics.hpp, plus a penalty on the controller's peak
//! command above the effort limits when the solver does not take it as a constraint:
//!
//!   J(x) = agg_s [ cost_s(x) + w Σ_i max(0, peak|u_i|_s / τmax_i − 1)² ]
//!
//! Optimizers see J / J(baseline) so that every problem is of order one. The setpoints,
//! plants and controller models are prepared once; each evaluation runs one simulation
//! per scenario, in double, or with ceres::Jet for the exact gradient (forward-mode
//! automatic differentiation through the whole simulation). A scenario whose simulation
//! fails (diverges, leaves the joint limits when asked to stop) costs a finite penalty,
//! 100 times the baseline's mean scenario cost plus its cost so far, and is noted; the
//! other scenarios of the evaluation run as usual. Each evaluation splits into one term per
//! scenario (tuning/scenario_terms.hpp), computed on threads here or wherever a scenario
//! distributor has them computed (the ranks of mpirun), and reduced here in scenario order:
//! the cost and its gradient are the same bit for bit wherever each term ran.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/problem/problem.hpp"
#include "robotune/simulation/problem_simulation.hpp"
#include "robotune/tuning/gain_space.hpp"
#include "robotune/tuning/scenario_terms.hpp"

namespace robotune {

//! One evaluation of the objective.
struct TuningEvaluationResult {
  double cost = 0.0;                       //!< J with the penalty (reported, ranks candidates)
  double value = 0.0;                      //!< what the solver minimizes: J, without the
                                           //!< penalty when it takes the constraints itself
  std::vector<double> scenario_costs;      //!< per scenario, penalties included
  Eigen::VectorXd gradient;                //!< d value / dx when asked for
  Eigen::Vector4d peak_command_ratio = Eigen::Vector4d::Zero();  //!< max_s peak|u_i| / τmax_i
  Eigen::Matrix<double, 4, Eigen::Dynamic> peak_command_gradient;  //!< d ratio / dx
  int failed = 0;                          //!< scenarios whose simulation failed
  std::string note;                        //!< the first failure's message
};

//! One line of the optimization history.
struct HistoryEntry {
  int evaluation = 0;       //!< 1-based count of simulations of the objective
  double cost = 0.0;        //!< J at this point
  double best_cost = 0.0;   //!< best J so far
  bool gradient = false;    //!< the evaluation also computed the gradient
  Eigen::VectorXd x;        //!< optimizer coordinates
};

//! Set by SIGINT handlers (see request_tuning_stop); evaluations then throw TuningStopped.
void request_tuning_stop();
void clear_tuning_stop();
bool tuning_stop_requested();

struct TuningStopped : std::exception {
  const char* what() const noexcept override { return "tuning interrupted"; }
};

class TuningObjective {
 public:
  //! The objective of `problem`'s tuning section (see tuning_problem). The solver's value
  //! includes the peak-command penalty unless set_penalty(false) (solvers that take the
  //! limits as inequalities); the reported cost always does.
  //! With a distributor, the baseline's scenarios already run through it (see
  //! set_scenario_distributor).
  explicit TuningObjective(const Problem& problem, ScenarioDistributor distributor = {});
  //! An objective that only computes scenario terms for another process's objective of the
  //! same problem (a rank of mpirun serving rank 0): its set-up runs no baseline, so its
  //! baseline_cost() is 1 and only space(), scenario_count() and scenario_terms() are of use.
  static std::unique_ptr<TuningObjective> terms_only(const Problem& problem);

  const GainSpace& space() const { return *space_; }
  const Problem& problem() const { return problem_; }
  double baseline_cost() const { return baseline_cost_; }
  int scenario_count() const { return static_cast<int>(scenarios_.size()); }
  void set_penalty(bool on) { penalty_ = on; }
  //! Threads that run the scenarios of one evaluation (default: the hardware's cores);
  //! the result does not depend on it.
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }
  bool penalty() const { return penalty_; }

  //! J at gains (no counting, no history): what `simulate --gains` prints. Always runs its
  //! scenarios here, on threads() threads.
  TuningEvaluationResult evaluate_gains(const ControllerGains<double, 4>& gains) const;
  //! J at x, counted and recorded in the history.
  TuningEvaluationResult evaluate(const Eigen::VectorXd& x);
  //! J and dJ/dx at x (exact by ceres::Jet, or central differences per the problem; their
  //! 2n + 1 points go to the distributor as one batch).
  TuningEvaluationResult evaluate_with_gradient(const Eigen::VectorXd& x);
  //! J at each point, what evaluate gives bit for bit, counted and recorded in the points'
  //! order; the batch's (point, scenario) pairs are spread as one evaluation (see
  //! ScenarioDistributor), so a population's generation of single-scenario points runs in
  //! parallel too. A stop during the batch records none of it.
  std::vector<TuningEvaluationResult> evaluate_batch(const std::vector<Eigen::VectorXd>& points);

  //! The terms of the listed scenarios (indices into the scenario set) at x (empty: the
  //! baseline's gains, without the gradient), here, each on the calling thread: the
  //! scenario's simulation cost (its cost so far when it failed, which the reduction turns
  //! into the failure cost plus it), its peak command per joint as the 4 extras (zero when it
  //! failed), and with `gradient` their exact derivatives by ceres::Jet.
  //! What a rank computes of a distributed evaluation. Throws Error on an index out of range
  //! and Interrupted when a stop was requested (SIGINT, SIGTERM).
  std::vector<ScenarioTerm> scenario_terms(const Eigen::VectorXd& x, const std::vector<int>& indices,
                                           bool gradient) const;
  //! Where evaluate, evaluate_with_gradient and evaluate_batch have the scenario terms
  //! computed from now on (empty: here, on threads() threads). A stop it reports
  //! (Interrupted) ends the evaluation as TuningStopped.
  void set_scenario_distributor(ScenarioDistributor distributor) { distributor_ = std::move(distributor); }

  int simulations() const { return simulations_; }
  int gradient_evaluations() const { return gradient_evaluations_; }
  const std::vector<HistoryEntry>& history() const { return history_; }
  const Eigen::VectorXd& best_x() const { return best_x_; }
  double best_cost() const { return best_cost_; }
  int failed_evaluations() const { return failed_evaluations_; }
  const std::string& first_failure() const { return first_failure_; }
  //! Forget counters, history and best point (for a new start).
  void reset();
  //! Called after every counted evaluation (progress display).
  std::function<void(const TuningEvaluationResult&)> on_evaluation;

 private:
  struct ScenarioSetup {
    ScaraModel<double> plant;
    SimulationSettings<4> settings;
  };
  struct TermsOnly {};
  TuningObjective(const Problem& problem, TermsOnly);
  template <typename Scalar>
  std::vector<ScenarioTerm> terms_at(const ControllerGains<Scalar, 4>& gains, const std::vector<int>& indices) const;
  //! The distributor's terms, or on threads() threads here without one.
  std::vector<ScenarioTerm> distribute(const Eigen::VectorXd& points, bool gradient, int count,
                                       const ScenarioRunner& here) const;
  //! The terms of a batch of points (one after the other in `points`), all scenarios each.
  std::vector<ScenarioTerm> batch_terms(const Eigen::VectorXd& points, bool gradient) const;
  //! The evaluation reduced from one point's terms (with the gradient when they carry it).
  TuningEvaluationResult reduce(const ScenarioTerm* terms, bool gradient) const;
  void record(const Eigen::VectorXd& x, const TuningEvaluationResult& r, bool gradient);

  Problem problem_;
  std::unique_ptr<GainSpace> space_;
  ControllerType controller_ = ControllerType::kRobust;
  ScaraModel<double> controller_model_;
  std::shared_ptr<const SetpointTable<4>> setpoints_;
  Vec4 q0_, qd0_;
  std::vector<ScenarioSetup> scenarios_;
  bool worst_case_ = false;
  bool penalty_ = true;
  double penalty_weight_ = 1.0;
  bool exact_gradient_ = true;
  int threads_ = 1;
  double baseline_cost_ = 1.0;
  double failure_cost_ = 1.0;  //!< cost of a scenario whose simulation fails, less its cost so far
  ScenarioDistributor distributor_;

  int simulations_ = 0, gradient_evaluations_ = 0, failed_evaluations_ = 0;
  std::string first_failure_;
  std::vector<HistoryEntry> history_;
  Eigen::VectorXd best_x_;
  double best_cost_ = 0.0;
};

//! The problem with its tuning section's evaluation settings applied (sample period,
//! noise, cost weights, setpoints) and the tuned controller selected.
Problem tuning_problem(const Problem& problem);

}  // namespace robotune
