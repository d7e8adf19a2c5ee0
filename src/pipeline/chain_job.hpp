#pragma once
// The stages of the main job on a robot file for one joint count N (chain_pipeline.hpp):
// private to the library, instantiated once per N in chain_job_*.cpp (a few translation
// units, so that a clean build compiles them in parallel).
#include "robotune/pipeline/chain_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <variant>

#include <ceres/jet.h>

#include "robotune/clik/chain_clik.hpp"
#include "robotune/clik/numerical_ik.hpp"
#include "robotune/control/controllers.hpp"
#include "robotune/error.hpp"
#include "robotune/identification/chain_identification.hpp"
#include "robotune/io/chain_model_file.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/model/chain_dispatch.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/simulation/simulator.hpp"
#include "robotune/trajectory/orientation_path.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/tuning/box_minimizer.hpp"
#include "robotune/tuning/chain_gain_space.hpp"
#include "robotune/tuning/evaluation_threads.hpp"

namespace robotune {
namespace pipeline_detail {


using Clock = std::chrono::steady_clock;

inline std::string at_line(const Problem& p, int line) {
  return p.source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
}

template <int N>
std::vector<double> to_std(const Vector<double, N>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

template <int N>
class ChainJob {
 public:
  using Chain = SerialChain<double, N>;
  using V = Vector<double, N>;

  ChainJob(const Problem& problem, const ChainPipelineIo& io)
      : p_(problem), c_(problem.chain), io_(io), kinematics_(problem.robot.file->chain) {
    plant_ = kinematics_.with_payload(p_.plant_payload, c_.plant_payload_com, c_.plant_payload_inertia);
    nominal_ = kinematics_.with_payload(p_.controller_model_payload, c_.model_payload_com, c_.model_payload_inertia);
    if (p_.simulation.integrator != Integrator::kRk4)
      throw Error(p_.source + ": simulation.integrator = " + choice_name(p_.simulation.integrator) +
                  ": a robot file's problem is simulated with rk4 so far (dopri5 is the SCARA's)");
    if (p_.tuning.constraint != TuningConstraint::kPenalty)
      throw Error(p_.source + ": tuning.constraint = " + choice_name(p_.tuning.constraint) +
                  ": a robot file's tuning takes the peak-command limits as the cost's penalty (tuning.constraint: "
                  "penalty); inequality constraints are the SCARA's so far");
    if (p_.tuning.gradient != GradientMethod::kExact)
      throw Error(p_.source + ": tuning.gradient = " + choice_name(p_.tuning.gradient) +
                  ": a robot file's tuning takes the exact gradient (ceres::Jet; tuning.gradient: exact); finite "
                  "differences are the SCARA's");
    if (model_from_file()) load_controller_model();
  }

  // It keeps references to the problem and the io, and pointers into itself (TuningSetup::model).
  ChainJob(const ChainJob&) = delete;
  ChainJob& operator=(const ChainJob&) = delete;

  ChainPipelineSummary run() {
    const auto start = Clock::now();
    s_.problem = p_.source;
    s_.robot = p_.robot.file->path;
    s_.dof = kinematics_.dof();
    s_.task = c_.task;
    s_.space = p_.trajectory.space;
    s_.controller_model = p_.controller.model;
    s_.setpoints = s_.space == PathSpace::kJoint ? SetpointSource::kPath : p_.controller.setpoints;
    const ChainStage last = io_.last_stage;
    const auto runs = [&](ChainStage stage) { return stage == last || (io_.all_stages && stage < last); };
    step("planning the via-point path");
    plan();
    if (last > ChainStage::kPlan) {
      step(s_.has_clik ? "CLIK on the task" : "joint-space setpoints");
      clik();
    }
    if (last > ChainStage::kClik) setpoints();
    if (runs(ChainStage::kSimulate)) {
      step("simulating the three control cases");
      simulate_cases();
    }
    if (runs(ChainStage::kIdentify)) {
      step("identifying the plant with Ceres");
      identify();
    }
    if (last == ChainStage::kTune && p_.has_tuning_section) {
      step("tuning the " + std::string(controller_type_name(p_.tuning.controller)) + " controller with " + p_.tuning.optimizer);
      tune();
    }
    s_.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    return s_;
  }

 private:
  void step(const std::string& what) const {
    if (io_.progress) io_.progress(what);
  }
  bool writes() const { return static_cast<bool>(io_.stage); }

  // ----------------------------------------------------------------- controller model
  bool model_from_file() const { return p_.controller.model != "nominal" && p_.controller.model != "exact"; }

  // What a model file of this chain holds (joints, kinematics, parameter names).
  ChainModelFile expected_model_file() const {
    return chain_model_of(p_.robot.file->chain, kinematics_.parameter_names());
  }

  // controller.model = a model file (io/chain_model_file.hpp): the nominal model becomes the
  // file's, on the problem's kinematics, drives and mount; its inertia matrix must be
  // positive definite for the controller, checked at seeded configurations in the limits.
  // Its errors name the problem too: the file is checked against the problem's robot.
  void load_controller_model() {
    ChainModelFile m;
    try {
      m = load_chain_model_file(p_.controller.model, expected_model_file());
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (controller.model of " + p_.source + ")");
    }
    nominal_ = kinematics_.with_parameters(typename Chain::Parameters(m.parameters));
    const auto& lim = kinematics_.joint_limits();
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 64; ++trial) {
      V q(kinematics_.dof());
      for (int i = 0; i < kinematics_.dof(); ++i) {
        const bool finite = std::isfinite(lim.lower[i]) && std::isfinite(lim.upper[i]);
        const double lo = finite ? lim.lower[i] : -kPi, hi = finite ? lim.upper[i] : kPi;
        q(i) = lo + u(rng) * (hi - lo);
      }
      const Matrix<double, N, N> B = nominal_.inertia_matrix(q);
      if (!B.allFinite() || B.llt().info() != Eigen::Success) {
        std::ostringstream msg;
        msg << p_.controller.model << ": the model's inertia matrix is not positive definite at q = [" << q.transpose()
            << "]: no controller can invert it (controller.model of " << p_.source << ")";
        throw Error(msg.str());
      }
    }
  }

  // ----------------------------------------------------------------- plan
  void plan() {
    if (p_.trajectory.space == PathSpace::kJoint) {
      std::vector<V> points;
      for (const Eigen::VectorXd& q : c_.joint_waypoints) points.push_back(q);
      try {
        joint_path_ = ViaPointPath<N>(points, p_.trajectory.joint_times, p_.trajectory.anticipation,
                                      p_.trajectory.acceleration_factor);
      } catch (const PathError& e) {
        throw Error(at_line(p_, p_.trajectory.joint_lines.at(static_cast<std::size_t>(e.waypoint()))) +
                    "trajectory.waypoints: " + e.what());
      }
      const auto& lim = kinematics_.joint_limits();
      for (std::size_t j = 0; j < points.size(); ++j)
        for (int i = 0; i < kinematics_.dof(); ++i)
          if (lim.margin(i, points[j](i)) < 0.0) {
            std::ostringstream m;
            m << "trajectory.waypoints[" << j << "].q" << i + 1 << " = " << points[j](i) << " is outside joint "
              << i + 1 << "'s limits [" << lim.lower[i] << ", " << lim.upper[i] << "] of " << s_.robot;
            throw Error(at_line(p_, p_.trajectory.joint_lines[j]) + m.str());
          }
      s_.arrival_time = joint_path_.arrival_time();
      q0_ = points.front();
      if (writes()) write_joint_plan();
      return;
    }
    s_.has_clik = true;
    const auto& wps = c_.waypoints;
    std::vector<Vector<double, 3>> points;
    std::vector<double> times;
    for (const PoseWaypoint& w : wps) {
      points.push_back(w.position);
      times.push_back(w.time);
    }
    ViaPointPath<3> position;
    try {
      position = ViaPointPath<3>(points, times, p_.trajectory.anticipation, p_.trajectory.acceleration_factor);
    } catch (const PathError& e) {
      throw Error(at_line(p_, wps.at(static_cast<std::size_t>(e.waypoint())).line) + "trajectory.waypoints: " + e.what());
    }
    // Orientations: held from the previous waypoint; the first, when it has none, is the
    // tool's at the IK solution of its position from q_start.
    IkSettings ik;
    ik.task = TaskKind::kPosition;
    std::vector<Eigen::Matrix3d> rotations;
    V q = c_.q_start;
    Eigen::Matrix3d held;
    if (wps.front().rotation) {
      held = *wps.front().rotation;
    } else {
      IkTarget t;
      t.position = wps.front().position;
      const IkSolution<N> sol = solve_ik(t, q, ik);
      if (!sol.converged) unreachable(0, sol);
      held = kinematics_.template tool_pose<double>(sol.q).rotation;
    }
    for (const PoseWaypoint& w : wps) {
      if (w.rotation) held = *w.rotation;
      rotations.push_back(held);
    }
    OrientationPath orientation;
    try {
      orientation = OrientationPath(rotations, position);
    } catch (const PathError& e) {
      throw Error(at_line(p_, wps.at(static_cast<std::size_t>(e.waypoint())).line) + "trajectory.waypoints: " + e.what());
    }
    path_ = PosePath(position, orientation);
    // Every waypoint reachable for the task, each IK continuing from the previous solution.
    ik.task = c_.task;
    for (std::size_t j = 0; j < wps.size(); ++j) {
      IkTarget t;
      t.position = wps[j].position;
      t.rotation = rotations[j];
      t.yaw = std::atan2(rotations[j](1, 0), rotations[j](0, 0));
      const IkSolution<N> sol = solve_ik(t, q, ik);
      if (!sol.converged) unreachable(static_cast<int>(j), sol);
      q = sol.q;
      if (j == 0) q0_ = sol.q;
    }
    s_.arrival_time = position.arrival_time();
    for (int j = 0; j < static_cast<int>(wps.size()); ++j)
      s_.closest_approach.push_back(
          closest_approach_to_waypoint(position, j, 3, 0.0, p_.trajectory.duration, p_.trajectory.sample_step).distance);
    if (writes()) write_pose_plan();
  }

  // The IK from `start` (the previous waypoint's solution: the same branch along the path),
  // with seeded random restarts when it does not converge.
  IkSolution<N> solve_ik(const IkTarget& target, const V& start, const IkSettings& settings) const {
    return solve_inverse_kinematics_with_restarts(kinematics_, target, start, settings);
  }

  [[noreturn]] void unreachable(int j, const IkSolution<N>& sol) const {
    const PoseWaypoint& w = c_.waypoints[static_cast<std::size_t>(j)];
    std::ostringstream m;
    m << "trajectory.waypoints[" << j << "] p = [" << w.position.transpose() << "] is not reachable by "
      << s_.robot << " for the " << task_kind_name(c_.task) << " task within its joint limits: the numerical IK stopped "
      << sol.position_error << " m and " << sol.orientation_error << " rad away (" << sol.message << ")";
    throw Error(at_line(p_, w.line) + m.str());
  }

  void write_pose_plan() const {
    std::vector<std::string> h{"t", "px", "py", "pz", "qw", "qx", "qy", "qz", "vx", "vy", "vz",
                               "wx", "wy", "wz", "ax", "ay", "az", "dwx", "dwy", "dwz"};
    const int n = step_count(p_.trajectory.duration, p_.trajectory.sample_step, "plan");
    write_csv(io_.stage("plan.csv"), h, [&](CsvWriter& w) {
      UnitQuaternion<double> previous{1.0, Eigen::Vector3d::Zero()};
      for (int k = 0; k <= n; ++k) {
        const double t = k * p_.trajectory.sample_step;
        const PoseSample x = path_.evaluate(t);
        UnitQuaternion<double> u = unit_quaternion<double>(x.R);
        if (k > 0) continue_hemisphere(u, previous);
        previous = u;
        w << t << x.p << u.eta << u.eps << x.v << x.w << x.a << x.wd;
        w.end_row();
      }
    });
  }

  void write_joint_plan() const {
    const int n = step_count(p_.trajectory.duration, p_.trajectory.sample_step, "plan");
    std::vector<std::string> h{"t"};
    for (const char* prefix : {"q", "qd", "qdd"})
      for (const std::string& c : numbered_columns(prefix, kinematics_.dof())) h.push_back(c);
    write_csv(io_.stage("plan.csv"), h, [&](CsvWriter& w) {
      for (int k = 0; k <= n; ++k) {
        const double t = k * p_.trajectory.sample_step;
        const PathSample<N> x = joint_path_.evaluate(t);
        w << t << x.position << x.velocity << x.acceleration;
        w.end_row();
      }
    });
  }

  // ----------------------------------------------------------------- clik, setpoints
  ChainClikSettings clik_settings() const {
    ChainClikSettings s;
    s.task = c_.task;
    s.order = p_.clik.order;
    s.gain = c_.clik_gain;
    s.kp_position = c_.clik_kp_position;
    s.kd_position = c_.clik_kd_position;
    s.kp_orientation = c_.clik_kp_orientation;
    s.kd_orientation = c_.clik_kd_orientation;
    s.step = p_.clik.step;
    s.damping = p_.clik.damping;
    s.singularity_threshold = c_.clik_singularity_threshold;
    s.null_space = c_.null_space;
    s.null_space_gain = c_.null_space_gain;
    s.null_space_damping = c_.null_space_damping;
    return s;
  }

  // The CLIK on the task at the problem's clik settings, its figures and clik.csv.
  void clik() {
    if (!s_.has_clik) return;
    const ChainClikSettings settings = clik_settings();
    const ChainClikResult<N> clik =
        run_chain_clik(nominal_, path_, settings, q0_, p_.trajectory.duration, p_.trajectory.sample_step);
    if (!clik.finite)
      throw NumericalFailure(p_.source + ": the CLIK diverged (non-finite joint state); lower clik.kp, clik.kd or clik.step");
    s_.clik_max_position_error = clik.max_position_error;
    s_.clik_max_orientation_error = clik.max_orientation_error;
    s_.min_joint_limit_margin = clik.min_joint_limit_margin;
    s_.joint_limit_margins = to_std<N>(clik.min_margin);
    s_.clik_order = settings.order;
    s_.clik_samples = static_cast<int>(clik.samples.size());
    s_.min_joint_limit_margin_without_null_space = clik.min_joint_limit_margin;
    s_.redundancy = clik.redundancy;
    s_.null_space = settings.null_space && clik.redundancy > 0;
    s_.limits_violated = clik.limits_violated;
    s_.damped_steps = clik.damped_steps;
    if (s_.null_space) {
      ChainClikSettings off = settings;
      off.null_space = false;
      s_.min_joint_limit_margin_without_null_space =
          run_chain_clik(nominal_, path_, off, q0_, p_.trajectory.duration, p_.trajectory.sample_step)
              .min_joint_limit_margin;
    }
    if (writes()) write_clik(clik);
  }

  // The simulation's setpoints: the second-order CLIK at the simulation step, or the joint path.
  void setpoints() { table_ = make_table(p_.controller.setpoints, "controller.setpoints"); }

  // The setpoints of `source` (clik or ik; the joint path itself for a joint-space path).
  std::shared_ptr<SetpointTable<N>> make_table(SetpointSource source, const std::string& key) const {
    const double step = p_.simulation.step, duration = p_.simulation.duration;
    if (!s_.has_clik) {
      if (source == SetpointSource::kIk)
        throw Error(p_.source + ": " + key + " = ik: the path is in joint space (trajectory.space: joint), so its "
                    "setpoints are the path itself; ik takes an operational path");
      return std::make_shared<SetpointTable<N>>(timed_setpoint_table<N>(
          joint_path_.breakpoints(), duration, step, [&](double t) {
            const PathSample<N> x = joint_path_.evaluate(t);
            return JointSetpoint<N>{x.position, x.velocity, x.acceleration};
          }));
    }
    ChainClikSettings second = clik_settings();
    second.order = 2;
    if (source == SetpointSource::kIk)
      return std::make_shared<SetpointTable<N>>(chain_ik_setpoint_table(nominal_, path_, second, q0_, duration, step));
    return std::make_shared<SetpointTable<N>>(
        chain_clik_setpoint_table(nominal_, path_, second, q0_, duration, step));
  }

  void write_clik(const ChainClikResult<N>& clik) const {
    std::vector<std::string> h{"t"};
    for (const char* prefix : {"q", "qd", "qdd"})
      for (const std::string& c : numbered_columns(prefix, kinematics_.dof())) h.push_back(c);
    for (const char* c : {"px", "py", "pz", "qw", "qx", "qy", "qz", "position_error", "orientation_error"}) h.push_back(c);
    write_csv(io_.stage("clik.csv"), h, [&](CsvWriter& w) {
      UnitQuaternion<double> previous{1.0, Eigen::Vector3d::Zero()};
      bool first = true;
      for (const ChainClikSample<N>& x : clik.samples) {
        const FramePose<double> pose = nominal_.template tool_pose<double>(x.q);
        UnitQuaternion<double> u = unit_quaternion<double>(pose.rotation);
        if (!first) continue_hemisphere(u, previous);
        previous = u;
        first = false;
        w << x.t << x.q << x.qd << x.qdd << pose.position << u.eta << u.eps << x.position_error << x.orientation_error;
        w.end_row();
      }
    });
  }

  // ----------------------------------------------------------------- simulation
  ControllerGains<double, N> problem_gains() const {
    ControllerGains<double, N> g;
    g.kp = c_.controller_kp;
    g.kd = c_.controller_kd;
    g.rho = p_.controller.rho;
    g.eps = p_.controller.eps;
    g.p_scale = p_.controller.p_scale;
    return g;
  }

  SimulationSettings<N> simulation_settings(double sample_period, const Eigen::VectorXd& noise_q,
                                            const Eigen::VectorXd& noise_qd, const Eigen::VectorXd& weights,
                                            double effort_weight, double chattering_weight, unsigned seed) const {
    SimulationSettings<N> s;
    s.sample_stride = sample_period > 0.0 ? static_cast<int>(std::lround(sample_period / p_.simulation.step)) : 0;
    s.saturate = p_.simulation.saturate;
    s.noise_q = noise_q;
    s.noise_qd = noise_qd;
    s.seed = seed;
    s.stop_at_joint_limit = p_.simulation.on_joint_limit == JointLimitAction::kStop;
    s.divergence_threshold = p_.simulation.divergence_threshold;
    s.cost.weights = weights;
    s.cost.effort_weight = effort_weight;
    s.cost.chattering_weight = chattering_weight;
    return s;
  }

  SimulationSettings<N> problem_settings() const {
    return simulation_settings(p_.controller.sample_period, c_.noise_q, c_.noise_qd, c_.weights,
                               p_.cost.effort_weight, p_.cost.chattering_weight, p_.simulation.seed);
  }

  // One closed loop on `table` (the problem's setpoints when null).
  SimulationResult<double, N> simulate(const Chain& plant, const Chain& model, ControllerType type,
                                       const ControllerGains<double, N>& gains, const SimulationSettings<N>& settings,
                                       const SetpointTable<N>* table = nullptr) const {
    return simulate_with<double>(plant, model, type, gains, settings, table ? *table : *table_);
  }

  // The same in Scalar (a ceres::Jet: the run's derivatives in the gains).
  template <typename Scalar>
  SimulationResult<Scalar, N> simulate_with(const Chain& plant, const Chain& model, ControllerType type,
                                            const ControllerGains<Scalar, N>& gains,
                                            const SimulationSettings<N>& settings, const SetpointTable<N>& t) const {
    using VS = Vector<Scalar, N>;
    const auto controller = make_controller<Chain, Scalar>(type, model, gains);
    const VS q0 = t.nodes.front().q.template cast<Scalar>(), qd0 = t.nodes.front().qd.template cast<Scalar>();
    return std::visit([&](const auto& c) { return simulate_rk4<Chain>(plant, c, t, settings, q0, qd0); }, controller);
  }

  ChainCaseSummary summarize(const std::string& name, const SimulationResult<double, N>& r) const {
    ChainCaseSummary out;
    out.name = name;
    out.status = simulation_status_name(r.status);
    out.message = r.message;
    out.max_abs_joint_error = to_std<N>(r.metrics.max_abs_joint_error);
    out.peak_torque = to_std<N>(r.metrics.peak_torque);
    out.cost = r.metrics.cost;
    out.max_position_error = r.metrics.max_position_error;
    out.max_orientation_error = r.metrics.max_orientation_error;
    return out;
  }

  void simulate_cases() {
    struct Case {
      const char* name;
      ControllerType type;
      bool exact;
    };
    SimulationSettings<N> settings = problem_settings();
    settings.record_log = writes();
    for (const Case& k : {Case{"inverse_dynamics_exact", ControllerType::kInverseDynamics, true},
                          Case{"inverse_dynamics_nominal", ControllerType::kInverseDynamics, false},
                          Case{"robust_nominal", ControllerType::kRobust, false}}) {
      const SimulationResult<double, N> r = simulate(plant_, k.exact ? plant_ : nominal_, k.type, problem_gains(), settings);
      if (r.status == SimulationStatus::kInterrupted) throw Interrupted(r.message);
      case_costs_.push_back({k.type, k.exact, r.metrics.cost});
      s_.cases.push_back(summarize(k.name, r));
      if (writes()) write_log(std::string("log_") + k.name + ".csv", r);
    }
  }

  void write_log(const std::string& name, const SimulationResult<double, N>& r) const {
    const int n = kinematics_.dof();
    std::vector<std::string> h{"t"};
    for (const char* prefix : {"q_d", "q", "e", "edot", "tau"})
      for (const std::string& c : numbered_columns(prefix, n)) h.push_back(c);
    write_csv(io_.stage(name), h, [&](CsvWriter& w) {
      for (const LogRow<N>& row : r.log) {
        w << row.t << row.q_d << row.q << row.e << row.ed << row.tau;
        w.end_row();
      }
    });
  }

  // The cost of the problem's gains with `type` on the exact or the nominal model: a case
  // simulate_cases ran already (the log it recorded does not change the cost), or a new run.
  double case_cost(ControllerType type, bool exact, const SimulationSettings<N>& settings) const {
    for (const CaseCost& c : case_costs_)
      if (c.type == type && c.exact == exact) return c.cost;
    return simulate(plant_, exact ? plant_ : nominal_, type, problem_gains(), settings).metrics.cost;
  }

  // ----------------------------------------------------------------- identification
  void identify() {
    const IdentificationSection& sec = p_.identification;
    ChainIdentificationSettings s;
    s.period = sec.period;
    s.harmonics = sec.harmonics;
    s.duration = sec.duration;
    s.validation_duration = sec.validation_duration;
    s.step = p_.simulation.step;
    s.noise_q = c_.id_noise_q;
    s.noise_tau = c_.id_noise_tau;
    s.seed = sec.seed;
    s.loss = sec.loss;
    s.loss_scale = sec.loss_scale;
    s.filter_cutoff = sec.filter_cutoff_given ? sec.filter_cutoff : 0.0;  // 0: from the excitation
    s.consistent = sec.consistent;
    s.prior_weight = sec.prior_weight;
    s.friction = sec.friction;
    s.torque_offset = c_.id_torque_offset;
    s.kp = sec.excitation_kp;
    s.kd = sec.excitation_kd;
    if (!sec.excitation_file.empty()) s.excitation = load_excitation_file(sec.excitation_file, kinematics_.joint_names());
    if (s.excitation && !io_.identification_log) {  // the generated data follow it
      // As excite's nominal model: the robot file with the controller model's payload.
      const SerialChain<double> design_model = SerialChain<double>(p_.robot.file->chain)
                                                   .with_payload(p_.controller_model_payload, c_.model_payload_com,
                                                                 c_.model_payload_inertia);
      check_excitation_inside_limits(design_model, *s.excitation,
                                     sec.excitation_file + " (identification.excitation_file of " + p_.source + ")");
    }
    const ChainIdentification<Chain> id = io_.identification_log ? identify_from_log(s) : identify_chain(plant_, nominal_, s);
    if (id.from_log) {
      const ChainLogReport& g = id.log;
      s_.id_from_log = true;
      s_.id_log = g.source;
      s_.id_validation_log = g.validation_source;
      s_.id_derivatives = choice_name(g.derivatives);
      s_.id_log_step = g.step;
      s_.id_log_cutoff = g.cutoff;
      s_.id_cutoff_from_spectrum = g.cutoff_from_spectrum;
      s_.id_log_resampled = g.resampled;
      s_.id_log_gaps = g.gaps;
      s_.id_log_longest_gap = g.longest_gap;
      s_.id_fit_segments = g.fit_segments;
      s_.id_validation_segments = g.validation_segments;
      s_.id_split_time = g.split_time;
      s_.id_validation_samples = static_cast<int>(id.validation.size());
    }
    s_.id_physically_consistent = id.physically_consistent;
    s_.id_friction = choice_name(id.friction);
    s_.id_offsets.assign(id.offset.data(), id.offset.data() + id.offset.size());
    s_.id_offset_std_dev.assign(id.offset_std_dev.data(), id.offset_std_dev.data() + id.offset_std_dev.size());
    s_.id_consistent = id.consistent;
    for (int l : id.linear_nonphysical_links) s_.id_linear_nonphysical_links.push_back(l + 1);
    if (id.consistent) {
      s_.id_consistent_report = id.consistent_report;
      for (int k = 0; k < id.base.rank; ++k) {
        const double shift = std::abs(id.consistent_shift(k));
        s_.id_consistent_max_shift = std::max(s_.id_consistent_max_shift, shift);
        if (shift > 3.0) s_.id_consistent_differs.push_back(id.base.names[static_cast<std::size_t>(k)]);
      }
    }
    s_.id_samples = id.samples;
    s_.id_base_parameters = id.base.rank;
    s_.id_condition_number = id.condition_number;
    s_.id_filter_cutoff = id.filter_cutoff;
    s_.id_validation_rms_torque.assign(id.validation_rms_torque.data(),
                                       id.validation_rms_torque.data() + id.validation_rms_torque.size());
    s_.id_nominal_validation_rms_torque.assign(
        id.nominal_validation_rms_torque.data(),
        id.nominal_validation_rms_torque.data() + id.nominal_validation_rms_torque.size());
    for (int k = 0; k < id.base.rank; ++k) {
      const bool poor = std::find(id.poorly_excited.begin(), id.poorly_excited.end(), k) != id.poorly_excited.end();
      // A log has no truth: NaN, which JSON writes as null.
      const double truth = id.from_log ? std::nan("") : id.truth(k);
      const double error = id.from_log ? std::nan("") : id.relative_error(k);
      if (poor) s_.id_poorly_excited.push_back(id.base.names[static_cast<std::size_t>(k)]);
      else if (!id.from_log) s_.id_max_relative_error = std::max(s_.id_max_relative_error, std::abs(error));
      s_.id_parameters.push_back({id.base.names[static_cast<std::size_t>(k)], id.estimate(k), truth, id.std_dev(k), error,
                                  poor, id.consistent ? id.consistent_estimate(k) : 0.0,
                                  relative_std_dev(id, k)});
    }
    identified_ = id.model;
    if (writes()) {
      // A log has no truth: its file has no truth and relative_error columns.
      std::vector<std::string> columns{"index", "estimate"};
      if (!id.from_log) columns.insert(columns.end(), {"truth", "std_dev", "relative_error"});
      else columns.insert(columns.end(), {"std_dev", "relative_std_dev"});
      if (id.consistent) columns.push_back("consistent_estimate");
      write_csv(io_.stage("identified_base_parameters.csv"), columns, [&](CsvWriter& w) {
        for (int k = 0; k < id.base.rank; ++k) {
          w << double(k + 1) << id.estimate(k);
          if (!id.from_log) w << id.truth(k) << id.std_dev(k) << id.relative_error(k);
          else w << id.std_dev(k) << relative_std_dev(id, k);
          if (id.consistent) w << id.consistent_estimate(k);
          w.end_row();
        }
      });
      // The held-out (or second-trajectory) torque, measured, as the identified model
      // predicts it and as the nominal model does: t, tau1..N, tau_hat1..N, tau_nominal1..N.
      std::vector<std::string> vh{"t"};
      for (const char* prefix : {"tau", "tau_hat", "tau_nominal"})
        for (const std::string& c : numbered_columns(prefix, N)) vh.push_back(c);
      write_csv(io_.stage("validation_torque.csv"), vh, [&](CsvWriter& w) {
        for (std::size_t k = 0; k < id.validation.size(); ++k) {
          V predicted = id.model.inverse_dynamics(id.validation.q[k], id.validation.qd[k], id.validation.qdd[k]);
          if (id.offset.size() == N) predicted += id.offset;
          w << id.validation.t[k] << id.validation.tau[k] << predicted
            << nominal_.inverse_dynamics(id.validation.q[k], id.validation.qd[k], id.validation.qdd[k]);
          w.end_row();
        }
      });
      if (!id.from_log) {  // the generated log as the sensors gave it, for identify --data
        std::vector<std::string> lh{"t"};
        for (const char* prefix : {"q", "tau"})
          for (const std::string& c : numbered_columns(prefix, N)) lh.push_back(c);
        write_csv(io_.stage("identification_log.csv"), lh, [&](CsvWriter& w) {
          for (std::size_t k = 0; k < id.raw_data.size(); ++k) {
            w << id.raw_data.t[k] << id.raw_data.q[k] << id.raw_data.tau[k];
            w.end_row();
          }
        });
      }
      ChainModelFile m = expected_model_file();
      m.robot_file = s_.robot;
      m.parameters = identified_.parameters();
      for (int k = 0; k < id.base.rank; ++k)
        m.base_parameters.push_back(
            {id.base.names[static_cast<std::size_t>(k)], id.model_base_parameters()(k), id.std_dev(k)});
      write_chain_model_file(io_.stage("identified.yaml"), m,
                             "identified by robotune from " + p_.source + "; use it with --model or controller.model");
    }
    if (!io_.identification_closed_loop) return;
    const SimulationSettings<N> settings = problem_settings();
    for (ControllerType type : {ControllerType::kRobust, ControllerType::kInverseDynamics}) {
      ChainClosedLoop c;
      c.controller = controller_type_name(type);
      c.identified = simulate(plant_, identified_, type, problem_gains(), settings).metrics.cost;
      c.nominal = case_cost(type, false, settings);
      c.exact = case_cost(type, true, settings);
      s_.closed_loop.push_back(c);
    }
  }

  // std dev / |estimate|; 0 for a parameter the fit held at 0 (a viscous fit's Coulomb ones).
  static double relative_std_dev(const ChainIdentification<Chain>& id, int k) {
    return id.estimate(k) != 0.0 ? id.std_dev(k) / std::abs(id.estimate(k)) : 0.0;
  }

  // The identification of a recorded log (io_.identification_log, load_problem_log).
  ChainIdentification<Chain> identify_from_log(const ChainIdentificationSettings& s) const {
    const IdentificationSection& sec = p_.identification;
    ChainLogSettings ls;
    ls.validation_fraction = sec.validation_fraction;
    ls.derivatives = sec.derivatives;
    ls.cutoff = sec.filter_cutoff_given ? sec.filter_cutoff : 0.0;
    return identify_chain_from_log(nominal_, *io_.identification_log, io_.validation_log.get(), ls, s);
  }

  // ----------------------------------------------------------------- tuning
 public:
  struct Scenario {
    Chain plant;
    SimulationSettings<N> settings;
  };

  struct Evaluation {
    double cost = 0.0;  // J with the peak-command penalty
    int failed = 0;
    std::string note;
  };

  // What every evaluation of the tuning cost shares: the gain space, the controller on its
  // model, the scenarios' plants and settings, the setpoints and the baseline's cost.
  struct TuningSetup {
    ChainGainSpace space;
    ControllerType type;
    const Chain* model;
    std::vector<Scenario> scenarios;
    std::shared_ptr<SetpointTable<N>> table;
    double baseline_cost = 0.0, failure_cost = 0.0, scale = 1.0;
  };
  // A gradient's derivative directions, four per closed-loop pass: the default free gains
  // (K_P and K_D shared, rho, eps) in one pass, more gains in passes of four. One Jet size
  // keeps one instantiation of the closed loop per joint count: the 8- and (2N+3)-direction
  // Jets this replaces cost 370 CPU-seconds of the clean build. Measured on the Panda
  // (BENCHMARKS.md): 16 gains take 0.60 s in four passes, where one pass of a 17-direction
  // Jet took 2.2 s.
  using GradientJet = ceres::Jet<double, 4>;
  static constexpr int kGradientLanes = GradientJet::DIMENSION;

  // Plan, CLIK and setpoints: what the tuning stage needs before it runs (run() does the same).
  void prepare_tuning() {
    plan();
    clik();
    setpoints();
  }

  // The tuning's set-up; with `baseline` false none runs (a terms-only cost: failure_cost 0).
  TuningSetup tuning_setup(bool baseline_run = true) const {
    const TuningSection& t = p_.tuning;
    const TuningEvaluation& ev = t.evaluation;
    ChainGains base;
    base.kp = c_.controller_kp;
    base.kd = c_.controller_kd;
    base.rho = p_.controller.rho;
    base.eps = p_.controller.eps;
    base.p_scale = p_.controller.p_scale;
    TuningSetup out{ChainGainSpace(t.free, kinematics_.dof(), base, t.controller), t.controller,
                    p_.controller.model == "exact" ? &plant_ : &nominal_, {}, table_};
    const SimulationSettings<N> settings = simulation_settings(
        ev.sample_period.value_or(p_.controller.sample_period), c_.tuning_noise_q.value_or(c_.noise_q),
        c_.tuning_noise_qd.value_or(c_.noise_qd), c_.tuning_weights.value_or(c_.weights),
        ev.effort_weight.value_or(p_.cost.effort_weight), ev.chattering_weight.value_or(p_.cost.chattering_weight),
        p_.simulation.seed);
    if (t.scenarios.empty()) {
      out.scenarios.push_back({plant_, settings});
    } else {
      for (const robotune::Scenario& sc : t.scenarios) {
        // The payload body keeps its centre of mass unless the scenario moves it; its
        // inertia about the centre of mass scales with its mass.
        const double ratio = p_.plant_payload > 0.0 ? sc.payload / p_.plant_payload : 0.0;
        Scenario s{kinematics_.with_scaled_masses(sc.mass_scale)
                       .with_payload(sc.payload, sc.payload_com.value_or(c_.plant_payload_com),
                                     Eigen::Matrix3d(ratio * c_.plant_payload_inertia)),
                   settings};
        s.settings.seed = sc.noise_seed;
        out.scenarios.push_back(s);
      }
    }
    // tuning.evaluation.setpoints, when it differs from the controller section's
    if (ev.setpoints && *ev.setpoints != p_.controller.setpoints)
      out.table = make_table(*ev.setpoints, "tuning.evaluation.setpoints");
    if (!baseline_run) return out;
    // The baseline's scenarios through the scenario distributor (under mpirun: over the
    // ranks, whose terms-only costs need no baseline of their own), or on
    // evaluation_threads() threads when it has several; the reduction in scenario order gives
    // the loop's cost bit for bit.
    Evaluation baseline;
    const int count = static_cast<int>(out.scenarios.size());
    const ScenarioDistributor distribute = distributor_for(count);
    if (distribute) {
      const std::vector<ScenarioTerm> terms =
          distribute(Eigen::VectorXd(), false, count,
                     [&](const std::vector<int>& indices) { return scenario_terms(out, Eigen::VectorXd(), indices, false); });
      if (static_cast<int>(terms.size()) != count)
        throw Error("the scenario distributor returned " + std::to_string(terms.size()) + " terms for the baseline's " +
                    std::to_string(count) + " scenarios");
      baseline = evaluation_of(out, terms, nullptr);  // out.failure_cost is 0 so far
    } else {
      evaluate_cost<double>(out, out.space.baseline().template fixed<N>(), 0.0, baseline);
    }
    if (baseline.failed > 0)
      throw NumericalFailure(p_.source + ": the tuning baseline (the controller section's gains) fails: " + baseline.note);
    out.baseline_cost = baseline.cost;
    out.failure_cost = 100.0 * baseline.cost;
    out.scale = baseline.cost > 0.0 ? 1.0 / baseline.cost : 1.0;
    return out;
  }

  // Where an evaluation of `pairs` (point, scenario) pairs runs: the distributor ChainJobCost
  // was given, else the pipeline's, else threads when there are several pairs and
  // evaluation_threads() > 1; empty: here, in order.
  ScenarioDistributor distributor_for(int pairs) const {
    if (distributor_) return distributor_;
    if (io_.scenario_distributor) return io_.scenario_distributor;
    if (pairs > 1 && evaluation_threads() > 1) return scenario_threads(evaluation_threads());
    return {};
  }

  // The tuning cost at optimizer coordinates x, and its exact gradient into *gradient when it
  // is not null: the same closed loops in ceres::Jet, in passes of four directions (jet_cost).
  // With a scenario distributor (the pipeline's, the one ChainJobCost was given, or threads
  // when there are several scenarios and evaluation_threads() > 1) the scenarios' terms come
  // from it and are reduced in scenario order: the arithmetic of the loop, bit for bit.
  double tuning_cost(const TuningSetup& t, const Eigen::VectorXd& x, Eigen::VectorXd* gradient, Evaluation& e) const {
    const ScenarioDistributor distribute = distributor_for(static_cast<int>(t.scenarios.size()));
    if (distribute) {
      const int count = static_cast<int>(t.scenarios.size());
      std::vector<ScenarioTerm> terms = distribute(
          x, gradient != nullptr, count,
          [&](const std::vector<int>& indices) { return scenario_terms(t, x, indices, gradient != nullptr); });
      if (static_cast<int>(terms.size()) != count)
        throw Error("the scenario distributor returned " + std::to_string(terms.size()) + " terms for " +
                    std::to_string(count) + " scenarios");
      e = evaluation_of(t, std::move(terms), gradient);
      return e.cost;
    }
    if (!gradient) return evaluate_cost<double>(t, t.space.to_gains(x).template fixed<N>(), t.failure_cost, e);
    return jet_cost(t, x, *gradient, e);
  }

  // The tuning cost at each of the points (a population's generation), the values tuning_cost
  // gives without the gradient: with a scenario distributor (or threads when the batch has
  // more than one (point, scenario) pair and evaluation_threads() > 1) every pair goes through
  // it at once and each point's terms are reduced in scenario order; else one point after
  // the other.
  std::vector<Evaluation> tuning_costs(const TuningSetup& t, const std::vector<Eigen::VectorXd>& points) const {
    const int count = static_cast<int>(t.scenarios.size()), batch = static_cast<int>(points.size());
    const ScenarioDistributor distribute = distributor_for(batch * count);
    std::vector<Evaluation> out(points.size());
    if (!distribute) {
      for (std::size_t b = 0; b < points.size(); ++b) tuning_cost(t, points[b], nullptr, out[b]);
      return out;
    }
    const int dim = t.space.size();
    Eigen::VectorXd stacked(static_cast<Eigen::Index>(batch) * dim);
    for (int b = 0; b < batch; ++b) stacked.segment(static_cast<Eigen::Index>(b) * dim, dim) = points[static_cast<std::size_t>(b)];
    const std::vector<ScenarioTerm> terms =
        distribute(stacked, false, batch * count, [&](const std::vector<int>& pairs) {
          return batch_scenario_terms(stacked, dim, count, pairs, [&](const Eigen::VectorXd& x, const std::vector<int>& indices) {
            return scenario_terms(t, x, indices, false);
          });
        });
    if (static_cast<int>(terms.size()) != batch * count)
      throw Error("the scenario distributor returned " + std::to_string(terms.size()) + " terms for " +
                  std::to_string(batch * count) + " (point, scenario) pairs");
    for (int b = 0; b < batch; ++b) {
      out[static_cast<std::size_t>(b)] = evaluation_of(
          t, std::vector<ScenarioTerm>(terms.begin() + static_cast<long>(b) * count, terms.begin() + static_cast<long>(b + 1) * count),
          nullptr);
    }
    return out;
  }

  // One evaluation from its scenarios' terms: the failures counted (the first one's note
  // kept), each failed term's cost raised by the failure penalty (failure_cost + what it
  // ran, as scenario_cost makes it) and the cost (and gradient) reduced in scenario order.
  Evaluation evaluation_of(const TuningSetup& t, std::vector<ScenarioTerm> terms, Eigen::VectorXd* gradient) const {
    Evaluation e;
    for (ScenarioTerm& term : terms)
      if (term.failed) {
        ++e.failed;
        if (e.note.empty()) e.note = term.note;
        term.cost = t.failure_cost + term.cost;
      }
    e.cost = reduce_scenario_terms(terms, worst_case(), gradient);
    return e;
  }

  // The terms of the listed scenarios at x (empty: the baseline's gains), each as
  // evaluate_cost computes it without the failure penalty (the gradient in passes of four
  // directions, as jet_cost).
  std::vector<ScenarioTerm> scenario_terms(const TuningSetup& t, const Eigen::VectorXd& x,
                                           const std::vector<int>& indices, bool gradient) const {
    std::vector<ScenarioTerm> out(indices.size());
    for (int i : indices)
      if (i < 0 || i >= static_cast<int>(t.scenarios.size()))
        throw Error("scenario " + std::to_string(i) + " of a set of " + std::to_string(t.scenarios.size()));
    if (x.size() == 0 && gradient) throw Error("the baseline's scenario terms come without the gradient");
    const auto fill = [&](std::size_t k, double cost, const Evaluation& e) {
      out[k].cost = cost;
      out[k].failed = e.failed > 0;
      out[k].note = e.note;
    };
    if (!gradient) {  // an empty x: the baseline (ScenarioDistributor)
      const ControllerGains<double, N> gains =
          (x.size() == 0 ? t.space.baseline() : t.space.to_gains(x)).template fixed<N>();
      for (std::size_t k = 0; k < indices.size(); ++k) {
        Evaluation e;
        fill(k, scenario_cost<double>(t, t.scenarios[static_cast<std::size_t>(indices[k])], gains, 0.0, e), e);
      }
      return out;
    }
    const int dim = t.space.size();
    for (ScenarioTerm& term : out) term.gradient = Eigen::VectorXd::Zero(dim);
    std::vector<GradientJet> xj(dim);
    const int passes = std::max(1, (dim + kGradientLanes - 1) / kGradientLanes);
    for (int pass_index = 0; pass_index < passes; ++pass_index) {
      const int first = pass_index * kGradientLanes, lanes = std::min(kGradientLanes, dim - first);
      for (int j = 0; j < dim; ++j)
        xj[j] = j >= first && j < first + kGradientLanes ? GradientJet(x(j), j - first) : GradientJet(x(j));
      const ControllerGains<GradientJet, N> gains = t.space.template to_gains<GradientJet, N>(xj.data());
      for (std::size_t k = 0; k < indices.size(); ++k) {
        Evaluation e;
        const GradientJet c =
            scenario_cost<GradientJet>(t, t.scenarios[static_cast<std::size_t>(indices[k])], gains, 0.0, e);
        if (lanes > 0) out[k].gradient.segment(first, lanes) = c.v.head(lanes);
        if (pass_index == 0) fill(k, c.a, e);
      }
    }
    return out;
  }

  bool worst_case() const { return p_.tuning.aggregate == ScenarioAggregate::kWorst; }

  // Set by ChainJobCost::set_scenario_distributor; else the pipeline's io_.scenario_distributor.
  ScenarioDistributor distributor_;

 private:
  // Pass k seeds the directions of coordinates 4k to 4k+3; every pass runs the same double
  // values (a Jet's branches follow its value), so the first pass's cost and evaluation
  // record stand for all.
  double jet_cost(const TuningSetup& t, const Eigen::VectorXd& x, Eigen::VectorXd& gradient, Evaluation& e) const {
    const int dim = t.space.size();
    gradient.resize(dim);
    double cost = 0.0;
    std::vector<GradientJet> xj(dim);
    const int passes = std::max(1, (dim + kGradientLanes - 1) / kGradientLanes);
    for (int pass_index = 0; pass_index < passes; ++pass_index) {
      const int first = pass_index * kGradientLanes;
      for (int j = 0; j < dim; ++j)
        xj[j] = j >= first && j < first + kGradientLanes ? GradientJet(x(j), j - first) : GradientJet(x(j));
      Evaluation pass;
      const GradientJet c =
          evaluate_cost<GradientJet>(t, t.space.template to_gains<GradientJet, N>(xj.data()), t.failure_cost, pass);
      const int lanes = std::min(kGradientLanes, dim - first);  // 0 only for an empty gain space
      if (lanes > 0) gradient.segment(first, lanes) = c.v.head(lanes);
      if (pass_index == 0) {
        cost = c.a;
        e = pass;
      }
    }
    return cost;
  }

  // J over the scenarios (the mean or the worst), each with the peak-command penalty; a run
  // that fails costs failure_cost plus what it ran (no gradient).
  // reduce_scenario_terms does the same arithmetic on the terms of scenario_terms.
  template <typename Scalar>
  Scalar evaluate_cost(const TuningSetup& t, const ControllerGains<Scalar, N>& gains, double failure_cost,
                       Evaluation& e) const {
    const bool worst = worst_case();
    Scalar agg(worst ? -std::numeric_limits<double>::infinity() : 0.0);
    for (const Scenario& sc : t.scenarios) {
      const Scalar j = scenario_cost<Scalar>(t, sc, gains, failure_cost, e);
      if (!worst) agg += j / static_cast<double>(t.scenarios.size());
      else if (j > agg) agg = j;
    }
    e.cost = value_of(agg);
    return agg;
  }

  // One scenario's J with the penalty; failure_cost plus what it ran when its loop failed
  // (counted in e, the first failure's message kept).
  template <typename Scalar>
  Scalar scenario_cost(const TuningSetup& t, const Scenario& sc, const ControllerGains<Scalar, N>& gains,
                       double failure_cost, Evaluation& e) const {
    const auto& effort = kinematics_.joint_limits().effort;
    const SimulationResult<Scalar, N> r = simulate_with<Scalar>(sc.plant, *t.model, t.type, gains, sc.settings, *t.table);
    if (r.status == SimulationStatus::kInterrupted) throw Interrupted(r.message);
    Scalar j = r.metrics.cost;
    for (int i = 0; i < kinematics_.dof(); ++i)
      if (std::isfinite(effort[i])) {
        const Scalar over = r.metrics.peak_command(i) / effort[i] - 1.0;
        if (over > 0.0) j += p_.tuning.penalty_weight * over * over;
      }
    if (!r.ok() || !std::isfinite(value_of(j))) {
      ++e.failed;
      if (e.note.empty()) e.note = r.message;
      const double ran = value_of(r.metrics.cost);
      j = Scalar(failure_cost + (std::isfinite(ran) ? ran : 0.0));
    }
    return j;
  }

  void tune() {
    const TuningSection& t = p_.tuning;
    check_box_algorithm(t.optimizer, p_.source + ": ");
    const bool gradient = is_gradient_algorithm(t.optimizer);
    const auto start = Clock::now();
    const TuningSetup setup = tuning_setup();
    const ChainGainSpace& space = setup.space;
    const ChainGains& base = space.baseline();

    int evaluations = 0, gradient_evaluations = 0, failed = 0;
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_x;
    std::vector<std::vector<double>> history;
    const auto finite = [&](const Eigen::VectorXd& x) {
      if (!x.allFinite())
        throw NumericalFailure("tuning.optimizer = " + t.optimizer + " asked for the cost at a non-finite point");
    };
    // Every evaluation, in the optimizer's order: counts, the best point, history.csv.
    const auto record = [&](const Eigen::VectorXd& x, const Evaluation& e, Eigen::VectorXd* g) {
      ++evaluations;
      if (g) {
        ++gradient_evaluations;
        *g *= setup.scale;
      }
      failed += e.failed > 0 ? 1 : 0;
      if (e.cost < best) {
        best = e.cost;
        best_x = x;
      }
      std::vector<double> row{double(evaluations), e.cost, best};
      row.insert(row.end(), x.data(), x.data() + x.size());
      history.push_back(std::move(row));
      s_.tune_history.push_back(e.cost);
      // A finite cost whose derivatives are not: the closed loop is unstable there (its state
      // chatters within bounds that the effort limits or the joint limits keep), and no step
      // along that gradient means anything.
      if (g && !g->allFinite())
        throw NumericalFailure("the exact gradient is not finite at evaluation " + std::to_string(evaluations) +
                               " (cost " + std::to_string(e.cost) + "): the closed loop is unstable there; a "
                               "derivative-free optimizer (LN_BOBYQA) does without it");
      return e.cost * setup.scale;
    };
    const BoxGradientObjective objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
      finite(x);
      Evaluation e;
      tuning_cost(setup, x, g, e);
      return record(x, e, g);
    };
    BoxMinimizerSettings ms;
    ms.algorithm = t.optimizer;
    ms.max_evaluations = t.max_evaluations;
    ms.seed = t.seed;
    // A generation of pagmo_pso_gen: its points' scenarios spread at once, recorded in order.
    ms.batch = [&](const std::vector<Eigen::VectorXd>& points) {
      for (const Eigen::VectorXd& x : points) finite(x);
      const std::vector<Evaluation> es = tuning_costs(setup, points);
      std::vector<double> values;
      for (std::size_t b = 0; b < points.size(); ++b) values.push_back(record(points[b], es[b], nullptr));
      return values;
    };
    const Eigen::VectorXd bx = space.to_x(base);
    const Eigen::VectorXd x0 =
        io_.tune_start_seed == 0 ? bx : random_point_in_box(space.lower(), space.upper(), io_.tune_start_seed);
    BoxMinimizerResult r;
    try {
      r = minimize_in_box(objective, space.lower(), space.upper(), x0, ms, p_.source + ": ");
    } catch (const Interrupted&) {
      r.status = TuningStatus::kInterrupted;  // Ctrl-C: the best gains so far are the result
    } catch (const NumericalFailure& e) {
      r.status = TuningStatus::kFailure;  // the best gains so far are the result
      r.message = e.what();
      r.failed = true;
    }
    if (r.failed && best_x.size() == 0)
      throw NumericalFailure(p_.source + ": tuning.optimizer = " + t.optimizer + " stopped before any evaluation: " +
                             choice_name(r.status) + (r.message.empty() ? "" : " (" + r.message + ")"));
    if (best_x.size() == 0 || setup.baseline_cost <= best) {
      // Never worse than the start: the controller section's gains as the box holds them (bx;
      // their cost is the baseline's unless they are outside the box or differ per joint where
      // x shares one gain, and then it is evaluated).
      const ChainGains at = space.to_gains(bx);
      const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::abs(b); };
      bool same = near(at.rho, base.rho) && near(at.eps, base.eps) && near(at.p_scale, base.p_scale);
      for (int i = 0; i < kinematics_.dof(); ++i) same = same && near(at.kp(i), base.kp(i)) && near(at.kd(i), base.kd(i));
      Evaluation at_start;
      const double start_cost = same ? setup.baseline_cost : tuning_cost(setup, bx, nullptr, at_start);
      if (best_x.size() == 0 || start_cost <= best) {
        best_x = bx;
        best = start_cost;
      }
    }
    const int dim = space.size();
    s_.tuned = true;
    s_.tune_controller = t.controller;
    s_.tune_optimizer = t.optimizer;
    s_.tune_status = r.status;
    s_.tune_message = r.message;
    s_.tune_baseline_cost = setup.baseline_cost;
    s_.tune_tuned_cost = best;
    s_.tune_simulations = (evaluations + 1) * static_cast<int>(setup.scenarios.size());
    s_.tune_gradient_evaluations = gradient ? gradient_evaluations : 0;
    s_.tune_scenarios = static_cast<int>(setup.scenarios.size());
    s_.tune_failed = failed;
    s_.tune_wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    for (const FreeParameter& fp : space.parameters()) s_.tune_gain_names.push_back(fp.name);
    for (int j = 0; j < dim; ++j)
      s_.tune_gains.push_back(space.parameters()[static_cast<std::size_t>(j)].log_scale ? std::pow(10.0, best_x(j))
                                                                                       : best_x(j));
    if (writes()) {
      std::vector<std::string> h{"evaluation", "cost", "best_cost"};
      for (const FreeParameter& fp : space.parameters()) h.push_back("x_" + fp.name);
      write_csv(io_.stage("history.csv"), h, [&](CsvWriter& w) {
        for (const auto& row : history) {
          for (double v : row) w << v;
          w.end_row();
        }
      });
    }
  }

  struct CaseCost {
    ControllerType type;
    bool exact;
    double cost;
  };

  const Problem& p_;
  const ChainProblem& c_;
  const ChainPipelineIo& io_;
  Chain kinematics_, plant_, nominal_, identified_;
  ViaPointPath<N> joint_path_;
  PosePath path_;
  V q0_ = V::Zero();
  std::shared_ptr<SetpointTable<N>> table_;
  std::vector<CaseCost> case_costs_;
  ChainPipelineSummary s_;
};

template <int N>
ChainPipelineSummary run_chain_job(const Problem& p, const ChainPipelineIo& io) {
  return ChainJob<N>(p, io).run();
}

// The tuning cost on its own (make_chain_tuning_cost): a job that owns its problem, prepared
// up to the setpoints.
template <int N>
class ChainJobCost final : public ChainTuningCost {
 public:
  ChainJobCost(const Problem& problem, const ChainTuningCostOptions& options) : problem_(problem), job_(problem_, io_) {
    job_.distributor_ = options.distributor;
    job_.prepare_tuning();
    setup_ = std::make_unique<typename ChainJob<N>::TuningSetup>(job_.tuning_setup(options.baseline));
  }
  std::vector<std::string> names() const override {
    std::vector<std::string> out;
    for (const FreeParameter& p : setup_->space.parameters()) out.push_back(p.name);
    return out;
  }
  Eigen::VectorXd start() const override { return setup_->space.to_x(setup_->space.baseline()); }
  Eigen::VectorXd lower() const override { return setup_->space.lower(); }
  Eigen::VectorXd upper() const override { return setup_->space.upper(); }
  double baseline_cost() const override { return setup_->baseline_cost; }
  int scenarios() const override { return static_cast<int>(setup_->scenarios.size()); }
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const override {
    check_size(x);
    typename ChainJob<N>::Evaluation e;
    return job_.tuning_cost(*setup_, x, gradient, e);
  }
  std::vector<double> evaluate_batch(const std::vector<Eigen::VectorXd>& points) const override {
    for (const Eigen::VectorXd& x : points) check_size(x);
    std::vector<double> out;
    for (const auto& e : job_.tuning_costs(*setup_, points)) out.push_back(e.cost);
    return out;
  }
  std::vector<ScenarioTerm> scenario_terms(const Eigen::VectorXd& x, const std::vector<int>& indices,
                                           bool gradient) const override {
    if (x.size() != 0) check_size(x);  // empty: the baseline
    return job_.scenario_terms(*setup_, x, indices, gradient);
  }
  bool worst_case() const override { return job_.worst_case(); }
  void set_scenario_distributor(ScenarioDistributor distributor) override { job_.distributor_ = std::move(distributor); }

 private:
  void check_size(const Eigen::VectorXd& x) const {
    if (x.size() != setup_->space.size())
      throw Error(problem_.source + ": the tuning cost takes " + std::to_string(setup_->space.size()) +
                  " coordinates, got " + std::to_string(x.size()));
  }

  Problem problem_;
  ChainPipelineIo io_;
  ChainJob<N> job_;
  std::unique_ptr<typename ChainJob<N>::TuningSetup> setup_;
};

template <int N>
std::unique_ptr<ChainTuningCost> make_chain_job_cost(const Problem& p, const ChainTuningCostOptions& options) {
  return std::make_unique<ChainJobCost<N>>(p, options);
}

// Instantiated in chain_job_*.cpp for the counts this build lists (chain_job_counts.hpp).
#define ROBOTUNE_CHAIN_JOB_EXTERN(N)                                                          \
  extern template ChainPipelineSummary run_chain_job<N>(const Problem&, const ChainPipelineIo&); \
  extern template std::unique_ptr<ChainTuningCost> make_chain_job_cost<N>(const Problem&, const ChainTuningCostOptions&);
ROBOTUNE_CHAIN_JOB_EXTERN(1)
ROBOTUNE_CHAIN_JOB_EXTERN(2)
ROBOTUNE_CHAIN_JOB_EXTERN(3)
ROBOTUNE_CHAIN_JOB_EXTERN(4)
ROBOTUNE_CHAIN_JOB_EXTERN(5)
ROBOTUNE_CHAIN_JOB_EXTERN(6)
ROBOTUNE_CHAIN_JOB_EXTERN(7)
ROBOTUNE_CHAIN_JOB_EXTERN(8)
ROBOTUNE_CHAIN_JOB_EXTERN(9)
ROBOTUNE_CHAIN_JOB_EXTERN(10)
ROBOTUNE_CHAIN_JOB_EXTERN(11)
ROBOTUNE_CHAIN_JOB_EXTERN(12)
#undef ROBOTUNE_CHAIN_JOB_EXTERN

}  // namespace pipeline_detail
}  // namespace robotune
