#include "robotune/simulation/problem_simulation.hpp"

#include <cmath>
#include <sstream>

#include "robotune/clik/problem_clik.hpp"
#include "robotune/error.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/problem/settings.hpp"
#include "robotune/step_count.hpp"
#include "robotune/simulation/dopri5.hpp"
#include "robotune/trajectory/problem_path.hpp"

namespace robotune {

const char* simulation_status_name(SimulationStatus s) {
  switch (s) {
    case SimulationStatus::kOk: return "ok";
    case SimulationStatus::kDiverged: return "diverged";
    case SimulationStatus::kJointLimit: return "joint_limit";
    case SimulationStatus::kInterrupted: return "interrupted";
  }
  return "unknown";
}

ScaraModel<double> controller_model(const Problem& problem, const std::string& name) {
  if (name == "nominal") return nominal_model(problem);
  if (name == "exact") return plant_model(problem);
  try {  // its errors name the problem too, as the chain's (pipeline/chain_job.hpp)
    return load_model_file(name, problem.robot.limits);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (controller.model of " + problem.source + ")");
  }
}

namespace {

// Steps of `period` as a whole number of grid steps `step`.
int whole_multiple(double period, double step, const std::string& what) {
  const double r = period / step;
  const int m = step_count(period, step, what.c_str());
  if (m < 1 || std::abs(r - m) > 1e-9) {
    std::ostringstream s;
    s << what << " = " << period << " s must be a whole multiple of the simulation step "
      << step << " s";
    throw Error(s.str());
  }
  return m;
}

}  // namespace

std::shared_ptr<const SetpointTable<4>> problem_setpoints(const Problem& problem,
                                                          SetpointSource source,
                                                          double step, double duration) {
  whole_multiple(duration, step, "simulation.duration");
  const ScaraModel<double> model = nominal_model(problem);
  if (problem.trajectory.space == PathSpace::kJoint) {
    const ViaPointPath<4> path = joint_path(problem);
    return std::make_shared<SetpointTable<4>>(timed_setpoint_table<4>(
        path.breakpoints(), duration, step, [&](double t) {
          const PathSample<4> s = path.evaluate(t);
          return JointSetpoint<4>{s.position, s.velocity, s.acceleration};
        }));
  }
  const ViaPointPath<4> path = operational_path(problem, model);
  const Vec4 q0 = clik_start(problem);
  if (source == SetpointSource::kIk)
    return std::make_shared<SetpointTable<4>>(ik_setpoint_table(model, path, q0, duration, step));
  if (source != SetpointSource::kClik)
    throw Error(std::string("the setpoint source '") + choice_name(source) + "' needs a joint-space path (expected clik or ik)");
  return std::make_shared<SetpointTable<4>>(
      clik_setpoint_table(model, path, clik_settings(problem.clik), q0, duration, step));
}

SimulationSetup make_simulation_setup(const Problem& problem) {
  const ControllerSection& c = problem.controller;
  const SimulationSection& s = problem.simulation;
  SimulationSetup setup;
  setup.plant = plant_model(problem);
  setup.controller_model = controller_model(problem, c.model);
  setup.model_name = c.model;
  setup.setpoint_source = c.setpoints;
  setup.controller = c.type;
  setup.gains.kp = c.kp;
  setup.gains.kd = c.kd;
  setup.gains.rho = c.rho;
  setup.gains.eps = c.eps;
  setup.gains.p_scale = c.p_scale;
  if (!(s.step > 0.0)) throw Error("simulation.step must be > 0");
  setup.settings.sample_stride =
      c.sample_period > 0.0 ? whole_multiple(c.sample_period, s.step, "controller.sample_period")
                            : 0;
  setup.settings.saturate = s.saturate;
  setup.settings.noise_q = s.noise_q;
  setup.settings.noise_qd = s.noise_qd;
  setup.settings.seed = s.seed;
  setup.settings.stop_at_joint_limit = s.on_joint_limit == JointLimitAction::kStop;
  setup.settings.divergence_threshold = s.divergence_threshold;
  setup.settings.cost.weights = problem.cost.weights;
  setup.settings.cost.effort_weight = problem.cost.effort_weight;
  setup.settings.cost.chattering_weight = problem.cost.chattering_weight;
  setup.integrator = s.integrator;
  setup.rel_tol = s.rel_tol;
  setup.abs_tol = s.abs_tol;
  setup.setpoints = problem_setpoints(problem, c.setpoints, s.step, s.duration);
  setup.q0 = setup.setpoints->nodes.front().q;
  setup.qd0 = setup.setpoints->nodes.front().qd;
  setup.problem = std::make_shared<Problem>(problem);
  return setup;
}

namespace {

// The adaptive integrator's reference: the CLIK integrated with the plant, the exact IK,
// or the joint path, all evaluated at any t.
ReferenceOde<4> reference_of(const SimulationSetup& setup) {
  const Problem& problem = *setup.problem;
  ReferenceOde<4> ref;
  const ScaraModel<double> model = nominal_model(problem);
  if (problem.trajectory.space == PathSpace::kJoint) {
    auto path = std::make_shared<ViaPointPath<4>>(joint_path(problem));
    ref.breakpoints = path->breakpoints();
    ref.setpoint = [path](double t, const Vector<double, 8>&) {
      const PathSample<4> s = path->evaluate(t);
      return JointSetpoint<4>{s.position, s.velocity, s.acceleration};
    };
    ref.task = [path, model](double t) { return model.forward_kinematics(path->evaluate(t).position); };
    return ref;
  }
  auto path = std::make_shared<ViaPointPath<4>>(operational_path(problem, model));
  ref.breakpoints = path->breakpoints();
  ref.task = [path](double t) { return path->evaluate(t).position; };
  if (setup.setpoint_source == SetpointSource::kIk) {
    auto reference = std::make_shared<Vec4>(setup.q0);
    ref.setpoint = [path, model, reference](double t, const Vector<double, 8>&) {
      const JointSetpoint<4> s = ik_setpoint(model, *path, t, *reference);
      *reference = s.q;
      return s;
    };
    return ref;
  }
  ref.has_state = true;
  ref.initial.head<4>() = setup.q0;
  const ClikSettings<4> settings = clik_settings(problem.clik);
  ref.setpoint = [path, model, settings](double t, const Vector<double, 8>& r) {
    const Vec4 q = r.head<4>(), qd = r.tail<4>();
    ClikSettings<4> s2 = settings;
    s2.order = 2;
    return JointSetpoint<4>{q, qd, clik_rate(model, *path, s2, t, q, qd)};
  };
  return ref;
}

}  // namespace

SimulationResult<double, 4> run_simulation(const SimulationSetup& setup, bool record_log) {
  SimulationSettings<4> settings = setup.settings;
  settings.record_log = record_log;
  const auto controller =
      make_controller<ScaraModel<double>, double>(setup.controller, setup.controller_model, setup.gains);
  const SetpointTable<4>& table = *setup.setpoints;
  return std::visit(
      [&](const auto& ctrl) {
        if (setup.integrator == Integrator::kDopri5)
          return simulate_dopri5(setup.plant, ctrl, reference_of(setup), settings, table.step,
                                 table.steps * table.step, setup.q0, setup.qd0, setup.rel_tol,
                                 setup.abs_tol);
        return simulate_rk4<ScaraModel<double>, std::decay_t<decltype(ctrl)>, double>(
            setup.plant, ctrl, table, settings, setup.q0, setup.qd0);
      },
      controller);
}

void write_log_csv(const std::string& path, const SimulationResult<double, 4>& result) {
  std::vector<std::string> header{"t"};
  for (const char* p : {"q_d", "q", "e", "edot", "tau", "x_d", "x"})
    for (const auto& c : numbered_columns(p, 4)) header.push_back(c);
  write_csv(path, header, [&](CsvWriter& w) {
    for (const auto& r : result.log) {
      w << r.t << r.q_d << r.q << r.e << r.ed << r.tau << r.x_d << r.x;
      w.end_row();
    }
  });
}

}  // namespace robotune
