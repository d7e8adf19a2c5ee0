#include "robotune/problem/load_problem.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "robotune/error.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/problem/scenario_set.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "robotune/simulation/dopri5.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/rotation.hpp"
#include "robotune/tuning/chain_gain_space.hpp"
#include "robotune/tuning/gain_space.hpp"

namespace robotune {
namespace detail {
std::string_view seed_problem_text();  // generated from problems/scara_seed.yaml
}

namespace {

const std::vector<std::string> kRobotTypes{"scara"};

//! controller.setpoints, tuning.evaluation.setpoints: clik or ik (a joint-space path's
//! setpoints are the path itself, not a choice).
SetpointSource read_setpoint_source(const YamlReader& r, SetpointSource fallback) {
  return *find_choice<SetpointSource>(r.choice_or("setpoints", choice_name(fallback), {"clik", "ik"}));
}

// The chain a problem's robot file gives, while its sections are read: per-joint keys are
// sized by it (nullptr: the SCARA, whose sections keep their Vec4 fields).
struct ChainContext {
  int n = 0;
  std::string what;  // "robot.file ur5.yaml (6 joints)" for count errors
  ChainProblem* out = nullptr;
  const ChainDescription* chain = nullptr;
};

// n values (one number or a list of n) that must be >= 0 (or > 0 when strict).
Eigen::VectorXd joint_values(const YamlReader& r, const std::string& key, const ChainContext& c,
                             double fallback, bool strict) {
  const Eigen::VectorXd v = r.vector_or(key, c.n, fallback, c.what);
  for (int i = 0; i < v.size(); ++i)
    if (!(strict ? v(i) > 0.0 : v(i) >= 0.0)) {
      std::ostringstream s;
      s << "value " << i + 1 << " (joint " << c.chain->joints[static_cast<std::size_t>(i)].name << ") is " << v(i)
        << "; it must be " << (strict ? "> 0" : ">= 0");
      r.fail(key, s.str());
    }
  return v;
}

// A waypoint's orientation (rpy, quaternion or, for position_yaw, phi), if it has one.
std::optional<Eigen::Matrix3d> read_orientation(const YamlReader& w) {
  int given = 0;
  for (const char* k : {"rpy", "quaternion", "phi"}) given += w.has(k) ? 1 : 0;
  if (given > 1) w.fail(w.has("rpy") ? "rpy" : "quaternion", "give one of rpy, quaternion and phi, not several");
  if (w.has("rpy")) {
    const auto a = w.numbers("rpy", 3);
    return rotation_from_rpy(a[0], a[1], a[2]);
  }
  if (w.has("quaternion")) {
    const auto q = w.numbers("quaternion", 4);
    const std::string problem = quaternion_problem(q[0], q[1], q[2], q[3]);
    if (!problem.empty()) w.fail("quaternion", problem);
    return rotation_from_quaternion(q[0], q[1], q[2], q[3]);
  }
  if (w.has("phi")) return rotation_from_rpy(0.0, 0.0, w.number("phi"));
  return std::nullopt;
}

void read_robot(const YamlReader& r, RobotSection& robot) {
  for (const char* k : {"mount", "gravity"})
    if (r.has(k))
      r.fail(k, "taken with robot.file only: the SCARA's base frame is the world frame, with gravity along -z "
                "(robot.parameters.g0 sets its magnitude)");
  r.check_keys({"type", "parameters", "joint_limits", "effort_limits"});
  robot.type = r.choice_or("type", robot.type, kRobotTypes);
  ScaraParameters& p = robot.scara;
  if (r.has("parameters")) {
    const YamlReader q = r.child("parameters");
    q.check_keys({"d0", "a1", "a2", "l1", "l2", "ml1", "ml2", "ml3", "ml4", "Il1", "Il2",
                  "Il4", "kr1", "kr2", "kr3", "kr4", "Im1", "Im2", "Im3", "Im4", "Fm1",
                  "Fm2", "Fm3", "Fm4", "g0"});
    // Every parameter is required: a robot described by half its numbers is a mistake.
    auto positive = [&](const char* key, double& v) {
      v = q.number(key);
      q.require_min(key, v, 0.0, true);
    };
    auto nonnegative = [&](const char* key, double& v) {
      v = q.number(key);
      q.require_min(key, v, 0.0, false);
    };
    p.d0 = q.number("d0");
    positive("a1", p.a1);
    positive("a2", p.a2);
    nonnegative("l1", p.l1);
    nonnegative("l2", p.l2);
    nonnegative("ml1", p.ml1);
    nonnegative("ml2", p.ml2);
    nonnegative("ml3", p.ml3);
    nonnegative("ml4", p.ml4);
    nonnegative("Il1", p.Il1);
    nonnegative("Il2", p.Il2);
    nonnegative("Il4", p.Il4);
    for (int i = 0; i < 4; ++i) {
      const std::string n = std::to_string(i + 1);
      positive(("kr" + n).c_str(), p.kr[i]);
      nonnegative(("Im" + n).c_str(), p.Im[i]);
      nonnegative(("Fm" + n).c_str(), p.Fm[i]);
    }
    p.g0 = q.number_or("g0", p.g0);
    q.require_min("g0", p.g0, 0.0, false);
    if (p.ml3 + p.ml4 + p.kr[2] * p.kr[2] * p.Im[2] <= 0.0)
      q.fail("ml3", "the quill has no inertia (ml3 + ml4 + kr3^2 Im3 = 0): B is singular");
    if (p.Il4 + p.kr[3] * p.kr[3] * p.Im[3] <= 0.0)
      q.fail("Il4", "joint 4 has no inertia (Il4 + kr4^2 Im4 = 0): B is singular");
  }
  auto& lim = robot.limits;
  if (r.has("joint_limits")) {
    const YamlReader j = r.child("joint_limits");
    j.check_keys({"lower", "upper"});
    const auto lo = j.numbers("lower", 4), hi = j.numbers("upper", 4);
    for (int i = 0; i < 4; ++i) {
      if (lo[i] >= hi[i]) {
        std::ostringstream s;
        s << "lower limit of joint " << i + 1 << " (" << lo[i]
          << ") must be below its upper limit (" << hi[i] << ")";
        j.fail("lower", s.str());
      }
      lim.lower[i] = lo[i];
      lim.upper[i] = hi[i];
    }
  }
  if (r.has("effort_limits")) {
    const auto e = r.numbers("effort_limits", 4);
    for (int i = 0; i < 4; ++i) {
      if (e[i] <= 0.0) {
        std::ostringstream s;
        s << "effort limit of joint " << i + 1 << " is " << e[i] << "; it must be > 0";
        r.fail("effort_limits", s.str());
      }
      lim.effort[i] = e[i];
    }
  }
}

// A chain's payload body: payload_com [m] and payload_inertia [kg m²] in the tool frame.
void read_payload_body(const YamlReader& root, const std::string& section, Vec3& com, Eigen::Matrix3d& inertia) {
  if (!root.has(section)) return;
  const YamlReader s = root.child(section);
  if (s.has("payload_com")) {
    const auto c = s.numbers("payload_com", 3);
    com = Vec3(c[0], c[1], c[2]);
  }
  if (s.has("payload_inertia")) {
    const auto v = s.numbers("payload_inertia");
    if (v.size() == 3) inertia = Vec3(v[0], v[1], v[2]).asDiagonal();
    else if (v.size() == 6) inertia << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    else s.fail("payload_inertia", std::to_string(v.size()) + " values given; write [Ixx, Iyy, Izz] or [Ixx, Ixy, Ixz, Iyy, Iyz, Izz] (kg m², about the centre of mass, tool frame)");
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
    const Vec3 l = es.eigenvalues();
    if (l(0) < -1e-12 || l(0) + l(1) < l(2) - 1e-12 * std::max(1.0, l(2)))
      s.fail("payload_inertia", "not the inertia of a body (it must be positive semi-definite with principal moments satisfying the triangle inequality)");
  }
}

double read_payload(const YamlReader& root, const std::string& section, double fallback, bool chain = false) {
  if (!root.has(section)) return fallback;
  const YamlReader s = root.child(section);
  if (chain) s.check_keys({"payload", "payload_com", "payload_inertia"});
  else s.check_keys({"payload"});
  const double m = s.number_or("payload", fallback);
  s.require_min("payload", m, 0.0, false);
  return m;
}

void read_trajectory(const YamlReader& r, TrajectorySection& t, const ChainContext* c) {
  if (c)
    r.check_keys({"space", "task", "acceleration_factor", "anticipation", "duration", "sample_step",
                  "waypoints", "q_start"});
  else
    r.check_keys({"space", "acceleration_factor", "anticipation", "duration", "sample_step",
                  "waypoints"});
  if (c) {
    c->out->task = r.choice_or("task", c->out->task);
    if (r.has("q_start")) c->out->q_start = r.vector_or("q_start", c->n, 0.0, c->what);
  }
  t.space = r.choice_or("space", t.space);
  // A task the problem writes (a default pose task is the pipeline's to refuse: `model` and
  // `ik` on such a problem's robot need no task).
  if (c && r.has("task") && t.space == PathSpace::kOperational && task_rows(c->out->task) > c->n)
    r.fail("task",
           std::string("the ") + task_kind_name(c->out->task) + " task has " + std::to_string(task_rows(c->out->task)) +
               " rows and " + c->what + ": a task needs at least as many joints as rows (position 3, "
               "position_yaw 4, pose 6; a joint-space path, trajectory.space: joint, takes any arm)");
  t.acceleration_factor = r.number_or("acceleration_factor", t.acceleration_factor);
  r.require_min("acceleration_factor", t.acceleration_factor, 1.0, false);
  if (r.has("anticipation")) {
    if (r.node()["anticipation"].IsScalar())
      t.anticipation = {r.number("anticipation")};
    else
      t.anticipation = r.numbers("anticipation");
    for (double d : t.anticipation)
      if (d < 0.0) r.fail("anticipation", "must be >= 0 (an advance in seconds)");
  }
  t.duration = r.number_or("duration", t.duration);
  r.require_min("duration", t.duration, 0.0, true);
  t.sample_step = r.number_or("sample_step", t.sample_step);
  r.require_min("sample_step", t.sample_step, 0.0, true);
  if (r.has("waypoints")) {
    t.waypoints.clear();
    t.joint_waypoints.clear();
    t.joint_times.clear();
    t.joint_lines.clear();
    if (c) {
      c->out->waypoints.clear();
      c->out->joint_waypoints.clear();
    }
    for (const YamlReader& w : r.sequence("waypoints")) {
      w.require_map();
      if (c && t.space == PathSpace::kOperational) {
        w.check_keys({"p", "t", "rpy", "quaternion", "phi"});
        const auto p = w.numbers("p", 3);
        PoseWaypoint wp;
        wp.position = Vec3(p[0], p[1], p[2]);
        wp.time = w.number("t");
        wp.line = w.node().Mark().line + 1;
        wp.rotation = read_orientation(w);
        c->out->waypoints.push_back(wp);
      } else if (c) {
        w.check_keys({"q", "t"});
        c->out->joint_waypoints.push_back(w.vector_or("q", c->n, 0.0, c->what));
        if (w.node()["q"].IsScalar()) w.fail("q", "expected a list of " + std::to_string(c->n) + " joint positions");
        t.joint_times.push_back(w.number("t"));
        t.joint_lines.push_back(w.node().Mark().line + 1);
      } else if (t.space == PathSpace::kOperational) {
        w.check_keys({"p", "t", "phi"});
        const auto p = w.numbers("p", 3);
        Waypoint wp;
        wp.position = Vec3(p[0], p[1], p[2]);
        wp.time = w.number("t");
        wp.line = w.node().Mark().line + 1;
        if (w.has("phi")) wp.phi = w.number("phi");
        t.waypoints.push_back(wp);
      } else {
        w.check_keys({"q", "t"});
        const auto q = w.numbers("q", 4);
        t.joint_waypoints.emplace_back(q[0], q[1], q[2], q[3]);
        t.joint_times.push_back(w.number("t"));
        t.joint_lines.push_back(w.node().Mark().line + 1);
      }
    }
    const std::size_t n = t.space == PathSpace::kOperational
                              ? (c ? c->out->waypoints.size() : t.waypoints.size())
                              : t.joint_times.size();
    if (n < 2) r.fail("waypoints", "at least two waypoints are required");
  }
}

void read_chain_clik(const YamlReader& r, ClikSection& c, ChainProblem& chain) {
  r.check_keys({"order", "method", "gain", "kp", "kd", "kp_orientation", "kd_orientation", "step",
                "singularity_threshold", "damping", "null_space", "null_space_gain",
                "null_space_damping"});
  c.order = r.integer_or("order", c.order);
  if (c.order != 1 && c.order != 2) r.fail("order", "must be 1 or 2");
  c.method = r.choice_or("method", c.method);
  auto positive = [&](const char* key, double& v) {
    if (r.has(key) && !r.node()[key].IsScalar())
      r.fail(key, "one number for a chain (kp and kd act on position, kp_orientation and kd_orientation on orientation)");
    v = r.number_or(key, v);
    r.require_min(key, v, 0.0, true);
  };
  positive("gain", chain.clik_gain);
  positive("kp", chain.clik_kp_position);
  positive("kd", chain.clik_kd_position);
  chain.clik_kp_orientation = chain.clik_kp_position;
  chain.clik_kd_orientation = chain.clik_kd_position;
  positive("kp_orientation", chain.clik_kp_orientation);
  positive("kd_orientation", chain.clik_kd_orientation);
  c.step = r.number_or("step", c.step);
  r.require_min("step", c.step, 0.0, true);
  chain.clik_singularity_threshold = r.number_or("singularity_threshold", chain.clik_singularity_threshold);
  r.require_min("singularity_threshold", chain.clik_singularity_threshold, 0.0, false);
  c.damping = r.number_or("damping", c.damping);
  r.require_min("damping", c.damping, 0.0, false);
  chain.null_space = r.boolean_or("null_space", chain.null_space);
  chain.null_space_gain = r.number_or("null_space_gain", chain.null_space_gain);
  r.require_min("null_space_gain", chain.null_space_gain, 0.0, false);
  chain.null_space_damping = r.number_or("null_space_damping", chain.null_space_damping);
  r.require_min("null_space_damping", chain.null_space_damping, 0.0, false);
}

void read_clik(const YamlReader& r, ClikSection& c) {
  r.check_keys({"order", "method", "gain", "kp", "kd", "step", "singularity_threshold",
                "damping"});
  c.order = r.integer_or("order", c.order);
  if (c.order != 1 && c.order != 2) r.fail("order", "must be 1 or 2");
  c.method = r.choice_or("method", c.method);
  c.gain = r.vec4_or("gain", c.gain);
  c.kp = r.vec4_or("kp", c.kp);
  c.kd = r.vec4_or("kd", c.kd);
  for (const char* k : {"gain", "kp", "kd"}) {
    const Vec4& v = std::string(k) == "gain" ? c.gain : std::string(k) == "kp" ? c.kp : c.kd;
    if ((v.array() <= 0.0).any()) r.fail(k, "gains must be > 0");
  }
  c.step = r.number_or("step", c.step);
  r.require_min("step", c.step, 0.0, true);
  c.singularity_threshold = r.number_or("singularity_threshold", c.singularity_threshold);
  r.require_min("singularity_threshold", c.singularity_threshold, 0.0, false);
  c.damping = r.number_or("damping", c.damping);
  r.require_min("damping", c.damping, 0.0, false);
}

void read_controller(const YamlReader& r, ControllerSection& c, const ChainContext* chain) {
  r.check_keys({"type", "kp", "kd", "rho", "eps", "p_scale", "model", "setpoints",
                "sample_period"});
  c.type = r.choice_or("type", c.type);
  if (chain) {
    chain->out->controller_kp = joint_values(r, "kp", *chain, c.kp(0), true);
    chain->out->controller_kd = joint_values(r, "kd", *chain, c.kd(0), true);
  } else {
    c.kp = r.vec4_or("kp", c.kp);
    c.kd = r.vec4_or("kd", c.kd);
  }
  if ((c.kp.array() <= 0.0).any()) r.fail("kp", "gains must be > 0");
  if ((c.kd.array() <= 0.0).any()) r.fail("kd", "gains must be > 0");
  c.rho = r.number_or("rho", c.rho);
  r.require_min("rho", c.rho, 0.0, false);
  c.eps = r.number_or("eps", c.eps);
  r.require_min("eps", c.eps, 0.0, true);
  c.p_scale = r.number_or("p_scale", c.p_scale);
  r.require_min("p_scale", c.p_scale, 0.0, true);
  c.model = r.string_or("model", c.model);
  c.setpoints = read_setpoint_source(r, c.setpoints);
  c.sample_period = r.number_or("sample_period", c.sample_period);
  r.require_min("sample_period", c.sample_period, 0.0, false);
}

void read_simulation(const YamlReader& r, SimulationSection& s, const ChainContext* chain) {
  r.check_keys({"integrator", "step", "duration", "rel_tol", "abs_tol", "saturate", "noise_q",
                "noise_qd", "seed", "on_joint_limit", "divergence_threshold"});
  s.integrator = r.choice_or("integrator", s.integrator);
  s.step = r.number_or("step", s.step);
  r.require_min("step", s.step, 0.0, true);
  s.duration = r.number_or("duration", s.duration);
  r.require_min("duration", s.duration, 0.0, true);
  s.rel_tol = r.number_or("rel_tol", s.rel_tol);
  r.require_min("rel_tol", s.rel_tol, kMinDopri5RelTol, false);
  s.abs_tol = r.number_or("abs_tol", s.abs_tol);
  r.require_min("abs_tol", s.abs_tol, kMinDopri5AbsTol, false);
  s.saturate = r.boolean_or("saturate", s.saturate);
  if (chain) {
    chain->out->noise_q = joint_values(r, "noise_q", *chain, 0.0, false);
    chain->out->noise_qd = joint_values(r, "noise_qd", *chain, 0.0, false);
  } else {
    s.noise_q = r.vec4_or("noise_q", s.noise_q);
    s.noise_qd = r.vec4_or("noise_qd", s.noise_qd);
  }
  if ((s.noise_q.array() < 0.0).any()) r.fail("noise_q", "standard deviations must be >= 0");
  if ((s.noise_qd.array() < 0.0).any()) r.fail("noise_qd", "standard deviations must be >= 0");
  const int seed = r.integer_or("seed", static_cast<int>(s.seed));
  if (seed < 0) r.fail("seed", "must be >= 0");
  s.seed = static_cast<unsigned>(seed);
  s.on_joint_limit = r.choice_or("on_joint_limit", s.on_joint_limit);
  s.divergence_threshold = r.number_or("divergence_threshold", s.divergence_threshold);
  r.require_min("divergence_threshold", s.divergence_threshold, 0.0, true);
}

void read_cost(const YamlReader& r, CostSection& c, const ChainContext* chain) {
  r.check_keys({"weights", "effort_weight", "chattering_weight"});
  if (chain) chain->out->weights = joint_values(r, "weights", *chain, 1.0, false);
  else c.weights = r.vec4_or("weights", c.weights);
  if ((c.weights.array() < 0.0).any()) r.fail("weights", "weights must be >= 0");
  c.effort_weight = r.number_or("effort_weight", c.effort_weight);
  r.require_min("effort_weight", c.effort_weight, 0.0, false);
  c.chattering_weight = r.number_or("chattering_weight", c.chattering_weight);
  r.require_min("chattering_weight", c.chattering_weight, 0.0, false);
}

void read_identification(const YamlReader& r, IdentificationSection& s, const ChainContext* chain) {
  r.check_keys({"excitation", "period", "harmonics", "duration", "validation_duration",
                "noise_q", "noise_tau", "seed", "loss", "loss_scale", "filter_cutoff",
                "physically_consistent", "consistent", "prior_weight", "derivatives", "validation_fraction",
                "torque_constants", "acceleration_limit", "excitation_file", "excite_evaluations", "excite_starts",
                "friction", "torque_offset", "excitation_kp", "excitation_kd"});
  s.excitation = r.choice_or("excitation", s.excitation);
  s.period = r.number_or("period", s.period);
  r.require_min("period", s.period, 0.0, true);
  s.harmonics = r.integer_or("harmonics", s.harmonics);
  if (s.harmonics < 1 || s.harmonics > 20) r.fail("harmonics", "must be in [1, 20]");
  s.duration = r.number_or("duration", s.duration);
  r.require_min("duration", s.duration, 0.0, true);
  s.validation_duration = r.number_or("validation_duration", s.validation_duration);
  r.require_min("validation_duration", s.validation_duration, 0.0, true);
  if (chain) {
    chain->out->id_noise_q = joint_values(r, "noise_q", *chain, s.noise_q(0), false);
    chain->out->id_noise_tau = joint_values(r, "noise_tau", *chain, s.noise_tau(0), false);
  } else {
    s.noise_q = r.vec4_or("noise_q", s.noise_q);
    s.noise_tau = r.vec4_or("noise_tau", s.noise_tau);
  }
  if ((s.noise_q.array() < 0.0).any()) r.fail("noise_q", "standard deviations must be >= 0");
  if ((s.noise_tau.array() < 0.0).any())
    r.fail("noise_tau", "standard deviations must be >= 0");
  const int seed = r.integer_or("seed", static_cast<int>(s.seed));
  if (seed < 0) r.fail("seed", "must be >= 0");
  s.seed = static_cast<unsigned>(seed);
  s.loss = r.choice_or("loss", s.loss);
  s.loss_scale = r.number_or("loss_scale", s.loss_scale);
  r.require_min("loss_scale", s.loss_scale, 0.0, true);
  s.filter_cutoff_given = s.filter_cutoff_given || r.has("filter_cutoff");
  s.filter_cutoff = r.number_or("filter_cutoff", s.filter_cutoff);
  r.require_min("filter_cutoff", s.filter_cutoff, 0.01, false);
  s.physically_consistent = r.boolean_or("physically_consistent", s.physically_consistent);
  s.consistent = r.boolean_or("consistent", s.consistent);
  s.prior_weight = r.number_or("prior_weight", s.prior_weight);
  r.require_min("prior_weight", s.prior_weight, 0.0, false);
  s.derivatives = r.choice_or("derivatives", s.derivatives);
  s.validation_fraction = r.number_or("validation_fraction", s.validation_fraction);
  if (!(s.validation_fraction > 0.0 && s.validation_fraction <= 0.9))
    r.fail("validation_fraction", "the held-out share of a log must lie in (0, 0.9]");
  s.excitation_file = r.string_or("excitation_file", s.excitation_file);
  s.excite_evaluations = r.integer_or("excite_evaluations", s.excite_evaluations);
  if (s.excite_evaluations < 1 || s.excite_evaluations > 1000000) r.fail("excite_evaluations", "must be in [1, 1000000]");
  s.excite_starts = r.integer_or("excite_starts", s.excite_starts);
  if (s.excite_starts < 1 || s.excite_starts > 100) r.fail("excite_starts", "must be in [1, 100]");
  s.friction = r.choice_or("friction", s.friction);
  s.excitation_kp = r.number_or("excitation_kp", s.excitation_kp);
  r.require_min("excitation_kp", s.excitation_kp, 0.0, true);
  s.excitation_kd = r.number_or("excitation_kd", s.excitation_kd);
  r.require_min("excitation_kd", s.excitation_kd, 0.0, true);
  for (const char* key : {"consistent", "prior_weight", "derivatives", "validation_fraction", "torque_constants",
                          "acceleration_limit", "excitation_file", "excite_evaluations", "excite_starts", "friction",
                          "torque_offset", "excitation_kp", "excitation_kd"})
    if (!chain && r.has(key)) {
      const std::string k = key;
      const bool excitation = k.rfind("excit", 0) == 0 || k == "acceleration_limit";
      r.fail(key, std::string("is for robot files (robot.file); ") +
                      (excitation ? "the SCARA's excitation is identification.excitation (seed or fourier)"
                                  : "the SCARA's fit is bounded by physically_consistent and its logs have "
                                    "their own format (README, identify)"));
    }
  if (chain && r.has("torque_constants"))
    chain->out->id_torque_constants = joint_values(r, "torque_constants", *chain, 0.0, true);
  if (chain && r.has("torque_offset")) {
    chain->out->id_torque_offset = r.vector_or("torque_offset", chain->n, 0.0, chain->what);
    if (!chain->out->id_torque_offset.allFinite()) r.fail("torque_offset", "must be finite");
  }
  if (chain && r.has("acceleration_limit"))
    chain->out->id_acceleration_limit = joint_values(r, "acceleration_limit", *chain, 0.0, true);
}

const std::vector<std::string> kFreeGainNames{
    "kp", "kd", "kp_shared", "kd_shared", "kp1", "kp2", "kp3", "kp4",
    "kd1", "kd2", "kd3", "kd4", "rho", "eps", "p_scale"};

const char* const kScaraPointPayload =
    "the SCARA's payload is a point mass on the quill's axis (a centre of mass is taken with robot.file only)";

// A quantity of tuning.scenario_set: one number (held fixed) or [lower, upper].
ScenarioRange read_scenario_range(const YamlReader& r, const std::string& key, ScenarioRange fallback,
                                  double lo, bool strict) {
  if (!r.has(key)) return fallback;
  ScenarioRange out;
  if (r.node()[key].IsSequence()) {
    const auto v = r.numbers(key, 2);
    out = {v[0], v[1]};
  } else {
    out.lower = out.upper = r.number(key);
  }
  if (!(out.lower <= out.upper)) r.fail(key, "the lower end is above the upper end (write [lower, upper])");
  if (std::isfinite(lo)) {
    r.require_min(key, out.lower, lo, strict);
    r.require_min(key, out.upper, lo, strict);
  }
  return out;
}

// tuning.scenario_set: a grid or seeded random samples over ranges (problem/scenario_set.hpp).
// `plant_payload`: what an unwritten payload holds (plant.payload, as a problem without a set).
std::vector<Scenario> read_scenario_set(const YamlReader& r, const ChainContext* chain, double plant_payload) {
  r.require_map();
  r.check_keys({"sampling", "payload", "mass_scale", "payload_com", "points", "noise_seeds", "samples", "seed"});
  ScenarioSetSpec spec;
  spec.sampling = r.choice_or("sampling", "grid", {"grid", "random"}) == "random" ? ScenarioSampling::kRandom
                                                                                : ScenarioSampling::kGrid;
  const bool grid = spec.sampling == ScenarioSampling::kGrid;
  if (grid && r.has("samples")) r.fail("samples", "a grid takes points (per range), not samples; or write sampling: random");
  if (grid && r.has("seed")) r.fail("seed", "a grid draws nothing; or write sampling: random");
  if (!grid && r.has("points")) r.fail("points", "random sampling takes samples, not points");
  if (!grid && !r.has("samples")) r.fail("samples", "missing value (how many scenarios to draw)");
  spec.payload = read_scenario_range(r, "payload", {plant_payload, plant_payload}, 0.0, false);
  spec.mass_scale = read_scenario_range(r, "mass_scale", spec.mass_scale, 0.0, true);
  if (r.has("payload_com")) {
    if (!chain) r.fail("payload_com", kScaraPointPayload);
    const YamlReader c = r.child("payload_com");
    c.require_map();
    c.check_keys({"x", "y", "z"});
    std::array<ScenarioRange, 3> com;
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {  // an axis not written keeps plant.payload_com's value
      const double v = chain->out->plant_payload_com(a);
      com[static_cast<std::size_t>(a)] =
          read_scenario_range(c, axes[a], {v, v}, -std::numeric_limits<double>::infinity(), false);
    }
    spec.payload_com = com;
  }
  spec.points = r.integer_or("points", spec.points);
  if (grid && spec.points < 2) r.fail("points", "must be >= 2 (the ends of each range)");
  spec.noise_seeds = r.integer_or("noise_seeds", spec.noise_seeds);
  if (spec.noise_seeds < 0) r.fail("noise_seeds", "must be >= 0");
  spec.samples = r.integer_or("samples", spec.samples);
  if (!grid && spec.samples < 1) r.fail("samples", "must be >= 1");
  const int seed = r.integer_or("seed", 1);
  if (seed < 0) r.fail("seed", "must be >= 0");
  spec.seed = static_cast<std::uint64_t>(seed);
  const std::size_t count = scenario_count(spec);
  if (count > kMaxScenarios) {
    std::ostringstream m;
    m << "generates " << count << " scenarios, above the limit of " << kMaxScenarios
      << " (each is a whole simulation per cost evaluation)";
    if (!grid) r.fail("samples", m.str());
    // The factors, and the key that makes the excess when it does alone.
    const std::size_t combinations = count / static_cast<std::size_t>(std::max(spec.noise_seeds, 1));
    m << ": " << combinations << " combinations of the ranges at " << spec.points << " points × "
      << std::max(spec.noise_seeds, 1) << " noise seeds";
    const bool seeds_alone = static_cast<std::size_t>(spec.noise_seeds) > kMaxScenarios || combinations == 1;
    r.fail(seeds_alone ? "noise_seeds" : "points", m.str());
  }
  return generate_scenarios(spec);
}

void read_tuning(const YamlReader& r, TuningSection& t, const ChainContext* chain, double plant_payload) {
  r.check_keys({"controller", "free", "optimizer", "max_evaluations", "seed", "scenarios", "scenario_set",
                "aggregate", "constraint", "penalty_weight", "gradient", "evaluation"});
  t.controller = r.choice_or("controller", t.controller);
  if (r.has("free")) {
    t.free.clear();
    for (const YamlReader& f : r.sequence("free")) {
      f.require_map();
      f.check_keys({"name", "lower", "upper", "log_scale"});
      FreeGain g;
      if (!f.has("name")) f.fail("name", "missing value (the gain's name)");
      std::vector<std::string> names = kFreeGainNames;
      if (chain) {
        names = {"kp", "kd", "kp_shared", "kd_shared", "rho", "eps", "p_scale"};
        for (int i = 1; i <= chain->n; ++i) {
          names.push_back("kp" + std::to_string(i));
          names.push_back("kd" + std::to_string(i));
        }
      }
      g.name = f.choice_or("name", "", names);
      g.lower = f.number("lower");
      g.upper = f.number("upper");
      g.log_scale = f.boolean_or("log_scale", true);
      if (g.lower >= g.upper) f.fail("lower", "must be below upper");
      if (g.log_scale && g.lower <= 0.0) f.fail("lower", "must be > 0 on a log scale");
      if (g.lower < 0.0 || (g.lower == 0.0 && g.name != "rho"))
        f.fail("lower", g.name == "rho" ? "must be >= 0" : "must be > 0 (a zero gain is singular)");
      if ((g.name == "rho" || g.name == "eps" || g.name == "p_scale") && t.controller != ControllerType::kRobust)
        f.fail("name", "a gain of the robust controller; tuning.controller is " + std::string(choice_name(t.controller)) +
                           " (it would spend a dimension on a gain that does nothing)");
      t.free.push_back(g);
    }
    try {  // overlaps (kd with kd2, kp with kp_shared): the same check as the tuner's
      if (chain)
        ChainGainSpace(t.free, chain->n, ChainGains::uniform(chain->n, 100.0, 20.0));
      else
        GainSpace(t.free, ControllerGains<double, 4>{});
    } catch (const Error& e) {
      r.fail("free", e.what());
    }
  }
  t.optimizer = r.string_or("optimizer", t.optimizer);
  t.max_evaluations = r.integer_or("max_evaluations", t.max_evaluations);
  if (t.max_evaluations < 1) r.fail("max_evaluations", "must be >= 1");
  const int seed = r.integer_or("seed", static_cast<int>(t.seed));
  if (seed < 0) r.fail("seed", "must be >= 0");
  t.seed = static_cast<unsigned>(seed);
  if (r.has("scenarios") && r.has("scenario_set"))
    r.fail("scenario_set", "give tuning.scenarios (written by hand) or tuning.scenario_set (generated), not both");
  if (r.has("scenario_set")) t.scenarios = read_scenario_set(r.child("scenario_set"), chain, plant_payload);
  if (r.has("scenarios")) {
    t.scenarios.clear();
    for (const YamlReader& s : r.sequence("scenarios")) {
      s.require_map();
      s.check_keys({"payload", "mass_scale", "noise_seed", "payload_com"});
      Scenario sc;
      sc.payload = plant_payload;  // unwritten: plant.payload, as without scenarios
      if (s.has("payload_com")) {
        if (!chain) s.fail("payload_com", kScaraPointPayload);
        const auto c = s.numbers("payload_com", 3);
        sc.payload_com = Vec3(c[0], c[1], c[2]);
      }
      sc.payload = s.number_or("payload", sc.payload);
      s.require_min("payload", sc.payload, 0.0, false);
      sc.mass_scale = s.number_or("mass_scale", sc.mass_scale);
      s.require_min("mass_scale", sc.mass_scale, 0.0, true);
      const int ns = s.integer_or("noise_seed", static_cast<int>(sc.noise_seed));
      if (ns < 0) s.fail("noise_seed", "must be >= 0");
      sc.noise_seed = static_cast<unsigned>(ns);
      t.scenarios.push_back(sc);
    }
  }
  t.aggregate = r.choice_or("aggregate", t.aggregate);
  t.constraint = r.choice_or("constraint", t.constraint);
  t.penalty_weight = r.number_or("penalty_weight", t.penalty_weight);
  r.require_min("penalty_weight", t.penalty_weight, 0.0, false);
  t.gradient = r.choice_or("gradient", t.gradient);
  if (r.has("evaluation")) {
    const YamlReader e = r.child("evaluation");
    e.check_keys({"sample_period", "noise_q", "noise_qd", "weights", "effort_weight",
                  "chattering_weight", "setpoints"});
    TuningEvaluation& v = t.evaluation;
    if (e.has("sample_period")) {
      v.sample_period = e.number("sample_period");
      e.require_min("sample_period", *v.sample_period, 0.0, false);
    }
    auto nonneg_vec = [&](const char* key, std::optional<Vec4>& out) {
      if (!e.has(key)) return;
      out = e.vec4_or(key, Vec4::Zero());
      if ((out->array() < 0.0).any()) e.fail(key, "must be >= 0");
    };
    auto chain_vec = [&](const char* key, std::optional<Eigen::VectorXd>& out) {
      if (e.has(key)) out = joint_values(e, key, *chain, 0.0, false);
    };
    if (chain) {
      chain_vec("noise_q", chain->out->tuning_noise_q);
      chain_vec("noise_qd", chain->out->tuning_noise_qd);
      chain_vec("weights", chain->out->tuning_weights);
    } else {
      nonneg_vec("noise_q", v.noise_q);
      nonneg_vec("noise_qd", v.noise_qd);
      nonneg_vec("weights", v.weights);
    }
    if (e.has("effort_weight")) {
      v.effort_weight = e.number("effort_weight");
      e.require_min("effort_weight", *v.effort_weight, 0.0, false);
    }
    if (e.has("chattering_weight")) {
      v.chattering_weight = e.number("chattering_weight");
      e.require_min("chattering_weight", *v.chattering_weight, 0.0, false);
    }
    if (e.has("setpoints")) v.setpoints = read_setpoint_source(e, SetpointSource::kClik);
  }
}

}  // namespace

namespace {

// `path` relative to the folder of the problem file `source` (unchanged when absolute or
// when the source is not a file).
std::string relative_to(const std::string& source, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || source.empty() || source[0] == '<') return path;
  return (std::filesystem::path(source).parent_path() / p).lexically_normal().string();
}

std::string read_text(const std::string& path, const char* what) {
  return read_input_file(path, what, kMaxYamlFileBytes);
}

// Deep merge into new maps: maps merge key by key, anything else in `over` replaces
// `base`. No node of either tree is written to (an alias shared by two sections of the
// base stays intact), and nodes keep their identity, so that an error can still be traced
// to its file and line (YamlOrigins).
YAML::Node merge(const YAML::Node& base, const YAML::Node& over, YamlOrigins& origins) {
  if (!base.IsMap() || !over.IsMap()) return over;
  auto find = [](const YAML::Node& map, const std::string& key) -> YAML::Node {
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
    return YAML::Node(YAML::NodeType::Undefined);
  };
  YAML::Node out(YAML::NodeType::Map);
  for (auto it = base.begin(); it != base.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const YAML::Node o = find(over, it->first.Scalar());
    if (!o.IsDefined()) out[it->first] = it->second;
    else if (o.IsMap() && it->second.IsMap()) out[it->first] = merge(it->second, o, origins);
  }
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const YAML::Node b = find(base, it->first.Scalar());
    if (b.IsDefined() && b.IsMap() && it->second.IsMap()) continue;  // merged above
    out[it->first] = it->second;
  }
  origins.merged.emplace_back(out, over);
  return out;
}

// A problem file's tree with its `extends:` chain merged under it (each file read and
// parsed once), the origins of its nodes, and the text of every file for the hash.
struct ResolvedTree {
  YAML::Node tree;
  std::shared_ptr<YamlOrigins> origins = std::make_shared<YamlOrigins>();
  std::string texts;
  //! The files whose `robot.file` and `controller.model` the tree holds (a path in either is
  //! relative to the folder of the file that writes it, not of a file that extends it).
  std::string robot_file_source, controller_model_source, excitation_file_source;
};

// Whether a problem file's own tree writes `section.key`.
bool sets_key(const YAML::Node& root, const char* section, const char* key) {
  if (!root.IsMap()) return false;
  const YAML::Node s = root[section];
  return s && s.IsMap() && s[key];
}
bool sets_robot_file(const YAML::Node& root) { return sets_key(root, "robot", "file"); }

ResolvedTree resolve(std::string_view text, const std::string& source, int depth) {
  ResolvedTree r;
  const YamlReader root = YamlReader::parse(std::string(text), source);
  r.origins->files.emplace_back(source, root.node());
  r.texts = std::string(text);
  if (sets_robot_file(root.node())) r.robot_file_source = source;
  if (sets_key(root.node(), "controller", "model")) r.controller_model_source = source;
  if (sets_key(root.node(), "identification", "excitation_file")) r.excitation_file_source = source;
  if (!root.has("extends")) {
    r.tree = root.node();
    return r;
  }
  if (depth >= 8) root.fail("extends", "more than 8 nested extends (the limit; a cycle?)");
  const std::string name = root.string_or("extends", "");
  const std::string base_path = name == "<seed>" ? name : relative_to(source, name);
  std::string base_text;
  try {
    base_text = name == "<seed>" ? std::string(detail::seed_problem_text())
                                 : read_text(base_path, "base problem file");
  } catch (const Error& e) {
    root.fail("extends", e.what());
  }
  ResolvedTree base = resolve(base_text, base_path, depth + 1);
  YAML::Node over(YAML::NodeType::Map);  // this file without its `extends:` key
  for (auto it = root.node().begin(); it != root.node().end(); ++it)
    if (!(it->first.IsScalar() && it->first.Scalar() == "extends")) over[it->first] = it->second;
  r.origins->merged.emplace_back(over, root.node());
  for (auto& f : base.origins->files) r.origins->files.push_back(f);
  for (auto& m : base.origins->merged) r.origins->merged.push_back(m);
  // A robot given by a file replaces the base's robot section whole: the SCARA parameters
  // and limits of a base problem would not describe it.
  // (Built as a new node: assigning to a YAML::Node that shares base.tree would rewrite it.)
  auto without_robot = [](const YAML::Node& tree) {
    YAML::Node out(YAML::NodeType::Map);
    for (auto it = tree.begin(); it != tree.end(); ++it)
      if (!(it->first.IsScalar() && it->first.Scalar() == "robot")) out[it->first] = it->second;
    return out;
  };
  const YAML::Node base_tree =
      sets_robot_file(over) && base.tree.IsMap() ? without_robot(base.tree) : base.tree;
  if (r.robot_file_source.empty()) r.robot_file_source = base.robot_file_source;
  if (r.controller_model_source.empty()) r.controller_model_source = base.controller_model_source;
  if (r.excitation_file_source.empty()) r.excitation_file_source = base.excitation_file_source;
  r.tree = merge(base_tree, over, *r.origins);
  r.origins->merged.emplace_back(r.tree, root.node());
  r.texts += "\n--- extends " + base_path + "\n" + base.texts;
  return r;
}

const std::vector<std::string> kDriveKeys{"gear_ratio", "rotor_inertia", "rotor_mass",
                                          "armature_only", "viscous", "coulomb", "coulomb_width"};

// The chain as seen from the world frame when its base sits at `world_from_base`: the
// first joint's origin (its frame at zero position, in the base frame) is composed with the
// mount; the joints' axes and the links stay in their own frames.
void mount_chain(ChainDescription& chain, const Eigen::Isometry3d& world_from_base) {
  if (chain.joints.empty()) return;
  JointDescription& j = chain.joints.front();
  const Eigen::Quaterniond r(world_from_base.linear());
  j.origin_xyz = world_from_base.linear() * j.origin_xyz + world_from_base.translation();
  j.origin_rotation = (r * j.origin_rotation).normalized();
}

// robot: {file, base, tip, drives, mount, gravity} (see RobotFile in problem.hpp). `file_source` is the
// problem file that sets robot.file; the text of the robot file is appended to `texts`.
void read_robot_file(const YamlReader& r, const std::string& file_source, RobotSection& robot,
                     std::string& texts) {
  for (const char* k : {"type", "parameters", "joint_limits", "effort_limits"})
    if (r.has(k))
      r.fail(k, "not with robot.file: a robot given by a file takes its parameters and limits from that file");
  r.check_keys({"file", "base", "tip", "drives", "mount", "gravity"});
  RobotFile f;
  const std::string name = r.string_or("file", "");
  if (name.empty()) r.fail("file", "an empty path (a URDF or DH table is required)");
  f.path = relative_to(file_source, name);
  f.origin = file_source;
  f.line = r.node()["file"].Mark().line + 1;
  std::string text;
  try {
    text = read_text(f.path, "robot file");
  } catch (const Error& e) {
    r.fail("file", e.what());
  }
  const bool urdf = is_urdf_path(f.path);
  if (!urdf)
    for (const char* k : {"base", "tip"})
      if (r.has(k)) r.fail(k, "selects a link of a URDF; " + f.path + " is a DH table, one chain from its base to its last frame");
  f.base = r.string_or("base", "");
  f.tip = r.string_or("tip", "");
  try {
    f.chain = urdf ? parse_urdf(text, f.path, {f.base, f.tip, "robot.base", "robot.tip"})
                   : parse_dh(text, f.path);
  } catch (const Error& e) {
    r.fail("file", e.what());
  }
  if (r.has("drives")) {
    const YamlReader drives = r.child("drives");
    std::string joints;
    for (const auto& j : f.chain.joints) joints += (joints.empty() ? "" : ", ") + j.name;
    std::vector<std::string> names;  // every key that is a name: check_keys then reports any other
    for (auto it = drives.node().begin(); it != drives.node().end(); ++it)
      if (it->first.IsScalar()) names.push_back(it->first.Scalar());
    drives.check_keys(names);
    for (const std::string& joint : names) {
      bool known = false;
      for (const auto& j : f.chain.joints) known = known || j.name == joint;
      if (!known)
        drives.fail(joint, "no moving joint of " + f.path + " has this name (its joints: " + joints + ")");
      const YamlReader d = drives.child(joint);
      d.check_keys(kDriveKeys);
      JointDriveOverride o;
      o.joint = joint;
      auto value = [&](const char* key, std::optional<double>& out) {
        if (!d.has(key)) return;
        out = d.number(key);
        d.require_min(key, *out, 0.0, false);
      };
      if (d.has("gear_ratio")) {
        o.gear_ratio = d.number("gear_ratio");
        if (*o.gear_ratio == 0.0) d.fail("gear_ratio", "must be non-zero (rotor turns per joint turn or per metre)");
      }
      value("rotor_inertia", o.rotor_inertia);
      value("rotor_mass", o.rotor_mass);
      value("viscous", o.viscous);
      if (d.has("coulomb") && d.node()["coulomb"].IsSequence()) {  // [c_pos, c_neg]
        if (d.node()["coulomb"].size() != 2)
          d.fail("coulomb", "one magnitude (a number) or the pair [c_pos, c_neg] (for qd > 0 and qd < 0), not a list of " +
                                std::to_string(d.node()["coulomb"].size()));
        const std::vector<double> c = d.numbers("coulomb", 2);
        for (int k = 0; k < 2; ++k) {
          if (c[static_cast<std::size_t>(k)] >= 0.0) continue;
          std::ostringstream m;
          m << (k == 0 ? "c_pos" : "c_neg") << " = " << c[static_cast<std::size_t>(k)] << " (limit: >= 0; both are magnitudes)";
          d.fail("coulomb", m.str());
        }
        o.coulomb = c[0];
        o.coulomb_negative = c[1];
      } else {
        value("coulomb", o.coulomb);
      }
      if (d.has("coulomb_width")) {
        o.coulomb_width = d.number("coulomb_width");
        d.require_min("coulomb_width", *o.coulomb_width, 0.0, true);
      }
      if (d.has("armature_only")) o.armature_only = d.boolean_or("armature_only", true);
      f.drives.push_back(o);
    }
    apply_drive_overrides(f.chain, f.drives, file_source);  // values checked above
  }
  if (r.has("mount")) {
    const YamlReader m = r.child("mount");
    m.require_map();
    m.check_keys({"xyz", "rpy", "quaternion"});
    if (m.has("xyz")) {
      const auto p = m.numbers("xyz", 3);
      f.mount.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    if (const auto rotation = read_orientation(m)) f.mount.linear() = *rotation;
    mount_chain(f.chain, f.mount);
  }
  if (r.has("gravity")) {
    const auto g = r.numbers("gravity", 3);
    f.chain.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
    if (f.chain.gravity.norm() > 1000.0)
      r.fail("gravity", "|g| = " + std::to_string(f.chain.gravity.norm()) + " m/s^2, above the limit of 1000 m/s^2");
  }
  texts += "\n--- robot file " + f.path + "\n" + text;
  robot.type = "chain";
  robot.file = std::move(f);
}

Problem parse_problem_at_depth(std::string_view text, const std::string& source, int depth);
}  // namespace

std::string content_hash_of(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Problem parse_problem(std::string_view text, const std::string& source) {
  return with_yaml_errors(source, [&] { return parse_problem_at_depth(text, source, 0); });
}

namespace {

Problem parse_problem_at_depth(std::string_view text, const std::string& source, int depth) {
  const ResolvedTree resolved = resolve(text, source, depth);
  const YamlReader root(resolved.tree, source, "", resolved.origins);
  root.check_keys({"name", "extends", "robot", "plant", "controller_model", "trajectory", "clik",
                   "controller", "simulation", "cost", "identification", "tuning"});
  Problem p;
  p.source = source;
  p.name = root.string_or("name", p.name);
  if (!root.has("robot")) root.fail("robot", "missing section (the robot must be described)");
  std::string texts = resolved.texts;  // with the robot file's text, for the hash
  if (root.child("robot").has("file"))
    read_robot_file(root.child("robot"), resolved.robot_file_source, p.robot, texts);
  else
    read_robot(root.child("robot"), p.robot);
  p.content_hash = content_hash_of(texts);
  // The seed's 5 kg belongs to the seed's scenario: a robot file carries no payload unless
  // the problem (or one it extends) writes plant.payload.
  const bool chain = p.robot.file.has_value();
  p.plant_payload = read_payload(root, "plant", chain ? 0.0 : p.plant_payload, chain);
  p.controller_model_payload = read_payload(root, "controller_model", p.controller_model_payload, chain);
  ChainContext context;
  if (chain) {
    const ChainDescription& d = p.robot.file->chain;
    ChainProblem& c = p.chain;
    c.dof = static_cast<int>(d.joints.size());
    context = {c.dof, "robot.file " + p.robot.file->path + " (" + std::to_string(c.dof) + " joints)", &c, &d};
    read_payload_body(root, "plant", c.plant_payload_com, c.plant_payload_inertia);
    read_payload_body(root, "controller_model", c.model_payload_com, c.model_payload_inertia);
    // Defaults sized by the chain: the SCARA sections' scalar defaults on every joint.
    c.controller_kp = Eigen::VectorXd::Constant(c.dof, p.controller.kp(0));
    c.controller_kd = Eigen::VectorXd::Constant(c.dof, p.controller.kd(0));
    c.noise_q = c.noise_qd = Eigen::VectorXd::Zero(c.dof);
    c.weights = Eigen::VectorXd::Ones(c.dof);
    c.id_noise_q = Eigen::VectorXd::Constant(c.dof, p.identification.noise_q(0));
    c.id_noise_tau = Eigen::VectorXd::Constant(c.dof, p.identification.noise_tau(0));
    c.q_start = Eigen::VectorXd::Zero(c.dof);
    for (int i = 0; i < c.dof; ++i) {
      const JointDescription& j = d.joints[static_cast<std::size_t>(i)];
      if (std::isfinite(j.lower) && std::isfinite(j.upper)) c.q_start(i) = 0.5 * (j.lower + j.upper);
    }
  }
  const ChainContext* cc = chain ? &context : nullptr;
  if (root.has("trajectory")) read_trajectory(root.child("trajectory"), p.trajectory, cc);
  if (root.has("clik")) {
    if (chain) read_chain_clik(root.child("clik"), p.clik, p.chain);
    else read_clik(root.child("clik"), p.clik);
  }
  if (root.has("controller")) read_controller(root.child("controller"), p.controller, cc);
  if (root.has("simulation")) read_simulation(root.child("simulation"), p.simulation, cc);
  if (root.has("cost")) read_cost(root.child("cost"), p.cost, cc);
  if (root.has("identification"))
    read_identification(root.child("identification"), p.identification, cc);
  if (root.has("tuning")) read_tuning(root.child("tuning"), p.tuning, cc, p.plant_payload);
  p.has_tuning_section = root.has("tuning");
  // Bounds that keep a run's memory and time finite (samples are stored per step).
  // The message names both keys, with the line of the one the file sets.
  auto limit_steps = [&](const char* section, const char* key, double duration,
                         const char* step_key, double step) {
    if (duration / step > kMaxSteps) {
      std::ostringstream s;
      s << "at " << step_key << " = " << step << " s this is " << duration / step
        << " steps; at most " << kMaxSteps << " are allowed (shorten " << section << "."
        << key << " or lengthen " << step_key << ")";
      if (root.has(section) && root.child(section).has(key)) root.child(section).fail(key, s.str());
      std::ostringstream m;
      m << source << ": " << section << "." << key << " = " << duration << " s (default) " << s.str();
      throw Error(m.str());
    }
  };
  limit_steps("trajectory", "duration", p.trajectory.duration, "trajectory.sample_step",
              p.trajectory.sample_step);
  limit_steps("trajectory", "duration", p.trajectory.duration, "clik.step", p.clik.step);
  limit_steps("simulation", "duration", p.simulation.duration, "simulation.step",
              p.simulation.step);
  limit_steps("identification", "duration", p.identification.duration, "simulation.step",
              p.simulation.step);
  limit_steps("identification", "validation_duration", p.identification.validation_duration,
              "simulation.step", p.simulation.step);
  // Whole multiples, checked here so that the message has the file and the line (of the
  // key that sets the finer grid when the file sets it).
  auto whole_multiple = [&](const char* what, double period, const char* section,
                            const char* key, double step) {
    const double n = period / step;
    if (std::abs(n - std::round(n)) <= 1e-9 && std::round(n) >= 1) return;
    std::ostringstream s;
    s << what << " = " << period << " s must be a whole multiple (at least 1) of simulation.step = "
      << step << " s (it is " << n << " steps)";
    if (root.has(section) && root.child(section).has(key)) root.child(section).fail(key, s.str());
    throw Error(source + ": " + s.str());
  };
  const bool sets_step = root.has("simulation") && root.child("simulation").has("step");
  whole_multiple("simulation.duration", p.simulation.duration, "simulation",
                 sets_step ? "step" : "duration", p.simulation.step);
  if (p.controller.sample_period > 0)
    whole_multiple("controller.sample_period", p.controller.sample_period, "controller",
                   "sample_period", p.simulation.step);
  if (p.controller.model != "nominal" && p.controller.model != "exact")
    p.controller.model = relative_to(resolved.controller_model_source.empty() ? source : resolved.controller_model_source,
                                     p.controller.model);
  if (!p.identification.excitation_file.empty())
    p.identification.excitation_file =
        relative_to(resolved.excitation_file_source.empty() ? source : resolved.excitation_file_source,
                    p.identification.excitation_file);
  return p;
}

}  // namespace

Problem load_problem(const std::string& path) {
  return parse_problem(read_text(path, "problem file"), path);
}

std::string_view seed_problem_text() { return detail::seed_problem_text(); }

Problem seed_problem() { return parse_problem(seed_problem_text(), "<seed>"); }

void require_scara_robot(const Problem& problem) {
  if (!problem.robot.file) return;
  std::ostringstream s;
  s << problem.robot.file->origin << ":" << problem.robot.file->line << ": robot.file = '" << problem.robot.file->path
    << "': this command does not take a robot file yet; `robotune run --problem "
    << problem.source << "` runs the whole pipeline on it and `robotune model --problem "
    << problem.source << " --q ...` evaluates its model";
  throw Error(s.str());
}

ScaraModel<double> plant_model(const Problem& problem) {
  require_scara_robot(problem);
  return ScaraModel<double>::from_physical(problem.robot.scara, problem.plant_payload,
                                           problem.robot.limits);
}

ScaraModel<double> nominal_model(const Problem& problem) {
  require_scara_robot(problem);
  return ScaraModel<double>::from_physical(problem.robot.scara,
                                           problem.controller_model_payload,
                                           problem.robot.limits);
}

}  // namespace robotune
