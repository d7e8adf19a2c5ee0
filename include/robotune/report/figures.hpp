#pragma once
//! Figures of a run through gnuplot, each as `<name>.png` and `<name>.svg`, with its data
//! in `<dir>/data/`. Axes carry units, curves legends. Every function returns the figures
//! it wrote, with a caption for the HTML report.

#include <string>
#include <vector>

#include "robotune/clik/clik.hpp"
#include "robotune/identification/identify.hpp"
#include "robotune/report/figure.hpp"
#include "robotune/simulation/seed_scenario.hpp"
#include "robotune/trajectory/plan.hpp"
#include "robotune/tuning/optimizer.hpp"
#include "robotune/tuning/sweeps.hpp"

namespace robotune {

//! The 3-D path with its waypoints; position and velocity along each axis.
std::vector<Figure> plot_plan(const std::string& dir, const PlanReport& plan);

//! CLIK joint variables and operational-space errors.
std::vector<Figure> plot_clik(const std::string& dir, const ClikResult<4>& clik);

//! Joint position and velocity errors, and torques, of each control case.
std::vector<Figure> plot_control(const std::string& dir, const std::vector<SeedCase>& cases);

//! Measured against predicted torque on the validation data, and the estimated
//! parameters (relative to the truth) with their standard deviations.
std::vector<Figure> plot_identification(const std::string& dir, const IdentificationReport& id,
                                        const IdentificationData& validation);

//! Best cost against simulations for each optimizer.
std::vector<Figure> plot_tuning(const std::string& dir, const std::vector<TuningResult>& runs);

//! The 1-D cost sweeps through the optimum, one panel per gain.
std::vector<Figure> plot_sweeps(const std::string& dir, const std::vector<CostSweep>& sweeps);

}  // namespace robotune
