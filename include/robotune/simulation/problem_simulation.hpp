#pragma once
//! Simulations of a problem: the plant with its payload, the controller on its model
//! (nominal, exact, or an identified model file), setpoints from the CLIK or the exact IK.

#include <memory>
#include <string>

#include "robotune/control/controllers.hpp"
#include "robotune/problem/problem.hpp"
#include "robotune/simulation/integrator.hpp"
#include "robotune/simulation/setpoint_source.hpp"
#include "robotune/simulation/simulator.hpp"

namespace robotune {

//! Everything a run of the problem needs, prepared once (setpoints included) and reused
//! for many evaluations (tuning, scenario sets).
struct SimulationSetup {
  ScaraModel<double> plant;
  ScaraModel<double> controller_model;
  ControllerType controller = ControllerType::kRobust;
  ControllerGains<double, 4> gains;
  std::shared_ptr<const SetpointTable<4>> setpoints;
  SimulationSettings<4> settings;
  Integrator integrator = Integrator::kRk4;
  double rel_tol = 1e-9, abs_tol = 1e-11;
  Vec4 q0 = Vec4::Zero();   //!< initial plant position: the first setpoint
  Vec4 qd0 = Vec4::Zero();  //!< initial plant velocity: the first setpoint's
  std::string model_name;   //!< "nominal", "exact" or the model file
  SetpointSource setpoint_source = SetpointSource::kClik;  //!< clik or ik
  std::shared_ptr<const Problem> problem;  //!< the problem it was made from
};

//! The controller's model named by `name`: "nominal", "exact" or a model file.
ScaraModel<double> controller_model(const Problem& problem, const std::string& name);

//! The setpoint table of the problem's trajectory for a simulation step and duration.
std::shared_ptr<const SetpointTable<4>> problem_setpoints(const Problem& problem,
                                                          SetpointSource source,
                                                          double step, double duration);

//! A setup from the problem's controller and simulation sections.
SimulationSetup make_simulation_setup(const Problem& problem);

//! Runs a setup (RK4 or Dormand–Prince as its integrator says).
SimulationResult<double, 4> run_simulation(const SimulationSetup& setup, bool record_log);

//! Writes log.csv: t, q_d1..4, q1..4, e1..4, edot1..4, tau1..4, x_d1..4, x1..4
//! (e = q̃ = q_d − q, edot = q̃̇).
void write_log_csv(const std::string& path, const SimulationResult<double, 4>& result);

}  // namespace robotune
