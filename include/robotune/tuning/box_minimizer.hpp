#pragma once
//! Minimization over a box: NLopt's derivative-free local and global methods, pagmo2's
//! population methods (pagmo_cmaes, pagmo_xnes, pagmo_sade, pagmo_pso_gen), NLopt's
//! gradient-based ones and Ipopt (on the exact gradient the objective supplies). The engine of
//! a robot file's tuning (src/pipeline/chain_job.hpp). Compiled once, here, so that the code
//! instantiated per joint count neither includes NLopt or Ipopt nor depends on whether they
//! are built in.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/tuning/tuning_status.hpp"

namespace robotune {

//! A batch of points → the objective's values at them, in order: where a method that
//! evaluates a whole generation at once (pagmo_pso_gen) has them computed (threads, ranks).
//! Its values must be the objective's; every point counts as one call of the budget. It may
//! throw what the objective throws.
using BoxBatchObjective = std::function<std::vector<double>(const std::vector<Eigen::VectorXd>& points)>;

struct BoxMinimizerSettings {
  std::string algorithm = "LN_BOBYQA";  //!< one of derivative_free_algorithms() or gradient_algorithms()
  int max_evaluations = 100;            //!< calls of the objective (with or without a gradient)
  unsigned seed = 1;                    //!< randomness of the global methods
  double relative_tolerance = 1e-6;     //!< on the objective
  //! Optional: pagmo_pso_gen's first population and generations go through it (the other
  //! methods evaluate one point at a time, through the objective); empty: one point after
  //! the other.
  BoxBatchObjective batch;
};

struct BoxMinimizerResult {
  //! How the search ended, in the SCARA tuning's words (NLopt's and Ipopt's statuses mapped
  //! alike); `message` holds the solver's or the cost's own words where it failed.
  TuningStatus status = TuningStatus::kConverged;
  std::string message;
  bool failed = false;  //!< the solver stopped with an error (tuning_failed(status))
};

//! The objective: x (inside the box) → value. It may throw Interrupted, which stops the
//! search and propagates from minimize_in_box.
using BoxObjective = std::function<double(const Eigen::VectorXd& x)>;

//! The objective with its gradient: x → value, and ∂value/∂x into *gradient when it is not
//! null (the derivative-free methods pass null). What it throws (Interrupted, an Error) stops
//! the search and propagates from minimize_in_box.
using BoxGradientObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;

//! A point drawn uniformly in [lower, upper] from `seed` (std::mt19937, one draw per
//! coordinate in order): the random starts of `robotune bench`, the same on both robot kinds.
Eigen::VectorXd random_point_in_box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, unsigned seed);

//! The derivative-free algorithms minimize_in_box takes: NLopt's, then pagmo2's (each when
//! built in).
std::vector<std::string> derivative_free_algorithms();

//! Throws robotune::Error "<where>tuning.optimizer = NAME: …" naming the choices when `name` is
//! not one of derivative_free_algorithms(), or saying so when robotune was built without NLopt.
void check_derivative_free_algorithm(const std::string& name, const std::string& where);

//! The pagmo2 algorithms minimize_in_box takes, by robotune's names: pagmo_cmaes,
//! pagmo_xnes, pagmo_sade and pagmo_pso_gen (empty when built without pagmo2).
std::vector<std::string> pagmo_algorithms();

//! The population one run of `algorithm` evolves within `max_evaluations` calls of the
//! objective over a box of `dimension` coordinates: 4 + ⌊3 ln n⌋ (CMA-ES's default λ), at
//! least the algorithm's minimum (5, or 7 for sade), at most half the budget so that one
//! generation follows the first population. Throws robotune::Error when the budget is below
//! two such minimal populations.
int pagmo_population_size(const std::string& algorithm, long dimension, int max_evaluations);

//! The gradient-based algorithms minimize_in_box takes with a BoxGradientObjective: NLopt's
//! LD_LBFGS, LD_MMA, LD_SLSQP and "ipopt" (L-BFGS Hessian), each when built in.
std::vector<std::string> gradient_algorithms();

//! True when `name` is one of gradient_algorithms().
bool is_gradient_algorithm(const std::string& name);

//! Throws robotune::Error "<where>tuning.optimizer = NAME: …" naming the choices when `name`
//! is neither derivative-free nor gradient-based, or is not built in.
void check_box_algorithm(const std::string& name, const std::string& where);

//! Minimizes f over [lower, upper] from x0 (checked with check_derivative_free_algorithm).
//! The caller keeps the best point itself (the objective sees every evaluation); NLopt's own
//! failures come back in the result, Interrupted is rethrown after NLopt has stopped.
BoxMinimizerResult minimize_in_box(const BoxObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   const Eigen::VectorXd& x0, const BoxMinimizerSettings& settings,
                                   const std::string& where);

//! The same with any algorithm of check_box_algorithm; the gradient-based ones ask f for
//! ∂f/∂x. The budget counts every call of f.
BoxMinimizerResult minimize_in_box(const BoxGradientObjective& f, const Eigen::VectorXd& lower,
                                   const Eigen::VectorXd& upper, const Eigen::VectorXd& x0,
                                   const BoxMinimizerSettings& settings, const std::string& where);

}  // namespace robotune
