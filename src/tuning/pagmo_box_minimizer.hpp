#pragma once
// pagmo2's population methods on a box (box_minimizer.cpp's "pagmo_<algorithm>"); defined in
// pagmo_box_minimizer.cpp, which is compiled only with ROBOTUNE_WITH_PAGMO and is the one
// translation unit that includes pagmo's headers.

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/tuning/box_minimizer.hpp"

namespace robotune {

#if ROBOTUNE_WITH_PAGMO
//! Evolutions of a population of pagmo_population_size: the start x0 and random points of
//! the box, then as many whole generations as the budget holds (each evaluates the
//! population once; pso_gen hands its first population and each generation to
//! settings.batch when it is set, else evaluates them in order through f). An evolution that stops early at the algorithm's own tolerances is restarted
//! from the best point so far with new random points while the budget holds a population
//! and a generation (status converged when the last one stopped so with budget left, else
//! max_evaluations). Deterministic for a seed. What f throws (Interrupted, an Error) stops
//! the search and is rethrown; pagmo's own errors come back as a failed result.
BoxMinimizerResult minimize_in_box_pagmo(const BoxGradientObjective& f, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper, const Eigen::VectorXd& x0,
                                         const BoxMinimizerSettings& settings);
#else
inline BoxMinimizerResult minimize_in_box_pagmo(const BoxGradientObjective&, const Eigen::VectorXd&,
                                                const Eigen::VectorXd&, const Eigen::VectorXd&,
                                                const BoxMinimizerSettings& settings) {
  throw Error("tuning.optimizer = " + settings.algorithm +
              ": this robotune was built without pagmo2 (ROBOTUNE_WITH_PAGMO=OFF)");
}
#endif

}  // namespace robotune
