#pragma once
//! Optimizer backends behind one interface (NLopt's algorithms, Ipopt and pagmo2's population
//! methods through the box minimizer), each in its own leaf file. Every backend minimizes J / J(baseline) over the GainSpace's box and returns
//! a TuningResult.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/tuning/objective.hpp"
#include "robotune/tuning/tuning_status.hpp"

namespace robotune {

struct TuningSettings {
  int max_evaluations = 300;  //!< simulations of the objective (gradient ones included)
  unsigned seed = 1;          //!< randomness of the global algorithms
  Eigen::VectorXd x0;         //!< start (optimizer coordinates); empty: the baseline
  bool constraints = false;   //!< take peak|u| ≤ τmax as inequalities where the solver can
  double relative_tolerance = 1e-6;  //!< on J
};

struct TuningResult {
  std::string optimizer;
  TuningStatus status = TuningStatus::kSuccess;  //!< how the run ended (tuning_status.hpp)
  std::string message;        //!< the solver's own words
  bool improved = false;      //!< the best cost is below the baseline
  Eigen::VectorXd best_x;
  ControllerGains<double, 4> best_gains;
  double baseline_cost = 0.0, best_cost = 0.0;
  int simulations = 0, gradient_evaluations = 0, failed_evaluations = 0;
  std::string failure_note;   //!< the first failed simulation's message
  double wall_time_s = 0.0;
  std::vector<HistoryEntry> history;
  std::string brief_report() const;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;
  virtual bool uses_gradient() const = 0;
  virtual bool supports_constraints() const = 0;
  //! Minimizes the objective (whose counters it resets first).
  virtual TuningResult minimize(TuningObjective& objective, const TuningSettings& settings) = 0;
};

//! "ipopt", an NLopt algorithm name (LN_BOBYQA, …) or a pagmo2 one (pagmo_cmaes, pagmo_xnes,
//! pagmo_sade, pagmo_pso_gen); throws robotune::Error for others and for those not built in.
std::unique_ptr<Optimizer> make_optimizer(const std::string& name);
//! Every name make_optimizer accepts.
std::vector<std::string> optimizer_names();

std::unique_ptr<Optimizer> make_nlopt_optimizer(const std::string& algorithm);
std::unique_ptr<Optimizer> make_ipopt_optimizer();

//! Fills the counters, best point and timing of `result` from the objective.
void finish_result(TuningResult& result, const TuningObjective& objective, double wall_time_s);

}  // namespace robotune
