#include "robotune/problem/load_problem.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "robotune/simulation/dopri5.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/step_count.hpp"
#include "robotune/tuning/gain_space.hpp"

namespace robotune {
namespace detail {
std::string_view seed_problem_text();  // generated from problems/scara_seed.yaml
}

namespace {

const std::vector<std::string> kRobotTypes{"scara"};

void read_robot(const YamlReader& r, RobotSection& robot) {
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

double read_payload(const YamlReader& root, const std::string& section, double fallback) {
  if (!root.has(section)) return fallback;
  const YamlReader s = root.child(section);
  s.check_keys({"payload"});
  const double m = s.number_or("payload", fallback);
  s.require_min("payload", m, 0.0, false);
  return m;
}

void read_trajectory(const YamlReader& r, TrajectorySection& t) {
  r.check_keys({"space", "acceleration_factor", "anticipation", "duration", "sample_step",
                "waypoints"});
  t.space = r.choice_or("space", t.space, {"operational", "joint"});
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
    for (const YamlReader& w : r.sequence("waypoints")) {
      w.require_map();
      if (t.space == "operational") {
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
    const std::size_t n = t.space == "operational" ? t.waypoints.size() : t.joint_times.size();
    if (n < 2) r.fail("waypoints", "at least two waypoints are required");
  }
}

void read_clik(const YamlReader& r, ClikSection& c) {
  r.check_keys({"order", "method", "gain", "kp", "kd", "step", "singularity_threshold",
                "damping"});
  c.order = r.integer_or("order", c.order);
  if (c.order != 1 && c.order != 2) r.fail("order", "must be 1 or 2");
  c.method = r.choice_or("method", c.method, {"inverse", "transpose"});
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

void read_controller(const YamlReader& r, ControllerSection& c) {
  r.check_keys({"type", "kp", "kd", "rho", "eps", "p_scale", "model", "setpoints",
                "sample_period"});
  c.type = r.choice_or("type", c.type, {"pd-gravity", "inverse-dynamics", "robust"});
  c.kp = r.vec4_or("kp", c.kp);
  c.kd = r.vec4_or("kd", c.kd);
  if ((c.kp.array() <= 0.0).any()) r.fail("kp", "gains must be > 0");
  if ((c.kd.array() <= 0.0).any()) r.fail("kd", "gains must be > 0");
  c.rho = r.number_or("rho", c.rho);
  r.require_min("rho", c.rho, 0.0, false);
  c.eps = r.number_or("eps", c.eps);
  r.require_min("eps", c.eps, 0.0, true);
  c.p_scale = r.number_or("p_scale", c.p_scale);
  r.require_min("p_scale", c.p_scale, 0.0, true);
  c.model = r.string_or("model", c.model);
  c.setpoints = r.choice_or("setpoints", c.setpoints, {"clik", "ik"});
  c.sample_period = r.number_or("sample_period", c.sample_period);
  r.require_min("sample_period", c.sample_period, 0.0, false);
}

void read_simulation(const YamlReader& r, SimulationSection& s) {
  r.check_keys({"integrator", "step", "duration", "rel_tol", "abs_tol", "saturate", "noise_q",
                "noise_qd", "seed", "on_joint_limit", "divergence_threshold"});
  s.integrator = r.choice_or("integrator", s.integrator, {"rk4", "dopri5"});
  s.step = r.number_or("step", s.step);
  r.require_min("step", s.step, 0.0, true);
  s.duration = r.number_or("duration", s.duration);
  r.require_min("duration", s.duration, 0.0, true);
  s.rel_tol = r.number_or("rel_tol", s.rel_tol);
  r.require_min("rel_tol", s.rel_tol, kMinDopri5RelTol, false);
  s.abs_tol = r.number_or("abs_tol", s.abs_tol);
  r.require_min("abs_tol", s.abs_tol, kMinDopri5AbsTol, false);
  s.saturate = r.boolean_or("saturate", s.saturate);
  s.noise_q = r.vec4_or("noise_q", s.noise_q);
  s.noise_qd = r.vec4_or("noise_qd", s.noise_qd);
  if ((s.noise_q.array() < 0.0).any()) r.fail("noise_q", "standard deviations must be >= 0");
  if ((s.noise_qd.array() < 0.0).any()) r.fail("noise_qd", "standard deviations must be >= 0");
  const int seed = r.integer_or("seed", static_cast<int>(s.seed));
  if (seed < 0) r.fail("seed", "must be >= 0");
  s.seed = static_cast<unsigned>(seed);
  s.on_joint_limit = r.choice_or("on_joint_limit", s.on_joint_limit, {"stop", "record"});
  s.divergence_threshold = r.number_or("divergence_threshold", s.divergence_threshold);
  r.require_min("divergence_threshold", s.divergence_threshold, 0.0, true);
}

void read_cost(const YamlReader& r, CostSection& c) {
  r.check_keys({"weights", "effort_weight", "chattering_weight"});
  c.weights = r.vec4_or("weights", c.weights);
  if ((c.weights.array() < 0.0).any()) r.fail("weights", "weights must be >= 0");
  c.effort_weight = r.number_or("effort_weight", c.effort_weight);
  r.require_min("effort_weight", c.effort_weight, 0.0, false);
  c.chattering_weight = r.number_or("chattering_weight", c.chattering_weight);
  r.require_min("chattering_weight", c.chattering_weight, 0.0, false);
}

void read_identification(const YamlReader& r, IdentificationSection& s) {
  r.check_keys({"excitation", "period", "harmonics", "duration", "validation_duration",
                "noise_q", "noise_tau", "seed", "loss", "loss_scale", "filter_cutoff",
                "physically_consistent"});
  s.excitation = r.choice_or("excitation", s.excitation, {"seed", "fourier"});
  s.period = r.number_or("period", s.period);
  r.require_min("period", s.period, 0.0, true);
  s.harmonics = r.integer_or("harmonics", s.harmonics);
  if (s.harmonics < 1 || s.harmonics > 20) r.fail("harmonics", "must be in [1, 20]");
  s.duration = r.number_or("duration", s.duration);
  r.require_min("duration", s.duration, 0.0, true);
  s.validation_duration = r.number_or("validation_duration", s.validation_duration);
  r.require_min("validation_duration", s.validation_duration, 0.0, true);
  s.noise_q = r.vec4_or("noise_q", s.noise_q);
  s.noise_tau = r.vec4_or("noise_tau", s.noise_tau);
  if ((s.noise_q.array() < 0.0).any()) r.fail("noise_q", "standard deviations must be >= 0");
  if ((s.noise_tau.array() < 0.0).any())
    r.fail("noise_tau", "standard deviations must be >= 0");
  const int seed = r.integer_or("seed", static_cast<int>(s.seed));
  if (seed < 0) r.fail("seed", "must be >= 0");
  s.seed = static_cast<unsigned>(seed);
  s.loss = r.choice_or("loss", s.loss, {"none", "huber", "cauchy"});
  s.loss_scale = r.number_or("loss_scale", s.loss_scale);
  r.require_min("loss_scale", s.loss_scale, 0.0, true);
  s.filter_cutoff = r.number_or("filter_cutoff", s.filter_cutoff);
  r.require_min("filter_cutoff", s.filter_cutoff, 0.01, false);
  s.physically_consistent = r.boolean_or("physically_consistent", s.physically_consistent);
}

const std::vector<std::string> kFreeGainNames{
    "kp", "kd", "kp_shared", "kd_shared", "kp1", "kp2", "kp3", "kp4",
    "kd1", "kd2", "kd3", "kd4", "rho", "eps", "p_scale"};

void read_tuning(const YamlReader& r, TuningSection& t) {
  r.check_keys({"controller", "free", "optimizer", "max_evaluations", "seed", "scenarios",
                "aggregate", "constraint", "penalty_weight", "gradient", "evaluation"});
  t.controller = r.choice_or("controller", t.controller, {"pd-gravity", "inverse-dynamics", "robust"});
  if (r.has("free")) {
    t.free.clear();
    for (const YamlReader& f : r.sequence("free")) {
      f.require_map();
      f.check_keys({"name", "lower", "upper", "log_scale"});
      FreeGain g;
      if (!f.has("name")) f.fail("name", "missing value (the gain's name)");
      g.name = f.choice_or("name", "", kFreeGainNames);
      g.lower = f.number("lower");
      g.upper = f.number("upper");
      g.log_scale = f.boolean_or("log_scale", true);
      if (g.lower >= g.upper) f.fail("lower", "must be below upper");
      if (g.log_scale && g.lower <= 0.0) f.fail("lower", "must be > 0 on a log scale");
      if (g.lower < 0.0 || (g.lower == 0.0 && g.name != "rho"))
        f.fail("lower", g.name == "rho" ? "must be >= 0" : "must be > 0 (a zero gain is singular)");
      if ((g.name == "rho" || g.name == "eps" || g.name == "p_scale") && t.controller != "robust")
        f.fail("name", "a gain of the robust controller; tuning.controller is " + t.controller +
                           " (it would spend a dimension on a gain that does nothing)");
      t.free.push_back(g);
    }
    try {  // overlaps (kd with kd2, kp with kp_shared): the same check as the tuner's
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
  if (r.has("scenarios")) {
    t.scenarios.clear();
    for (const YamlReader& s : r.sequence("scenarios")) {
      s.require_map();
      s.check_keys({"payload", "mass_scale", "noise_seed"});
      Scenario sc;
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
  t.aggregate = r.choice_or("aggregate", t.aggregate, {"mean", "worst"});
  t.constraint = r.choice_or("constraint", t.constraint, {"penalty", "inequality"});
  t.penalty_weight = r.number_or("penalty_weight", t.penalty_weight);
  r.require_min("penalty_weight", t.penalty_weight, 0.0, false);
  t.gradient = r.choice_or("gradient", t.gradient, {"exact", "finite-difference"});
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
    nonneg_vec("noise_q", v.noise_q);
    nonneg_vec("noise_qd", v.noise_qd);
    nonneg_vec("weights", v.weights);
    if (e.has("effort_weight")) {
      v.effort_weight = e.number("effort_weight");
      e.require_min("effort_weight", *v.effort_weight, 0.0, false);
    }
    if (e.has("chattering_weight")) {
      v.chattering_weight = e.number("chattering_weight");
      e.require_min("chattering_weight", *v.chattering_weight, 0.0, false);
    }
    if (e.has("setpoints")) v.setpoints = e.choice_or("setpoints", "clik", {"clik", "ik"});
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
  //! The file whose `robot.file` the tree holds (the path is relative to its folder).
  std::string robot_file_source;
};

// Whether a problem file's own tree gives its robot as a file.
bool sets_robot_file(const YAML::Node& root) {
  if (!root.IsMap()) return false;
  const YAML::Node robot = root["robot"];
  return robot && robot.IsMap() && robot["file"];
}

ResolvedTree resolve(std::string_view text, const std::string& source, int depth) {
  ResolvedTree r;
  const YamlReader root = YamlReader::parse(std::string(text), source);
  r.origins->files.emplace_back(source, root.node());
  r.texts = std::string(text);
  if (sets_robot_file(root.node())) r.robot_file_source = source;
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
  r.tree = merge(base_tree, over, *r.origins);
  r.origins->merged.emplace_back(r.tree, root.node());
  r.texts += "\n--- extends " + base_path + "\n" + base.texts;
  return r;
}

const std::vector<std::string> kDriveKeys{"gear_ratio", "rotor_inertia", "rotor_mass",
                                          "armature_only", "viscous", "coulomb"};

// robot: {file, base, tip, drives} (see RobotFile in problem.hpp). `file_source` is the
// problem file that sets robot.file; the text of the robot file is appended to `texts`.
void read_robot_file(const YamlReader& r, const std::string& file_source, RobotSection& robot,
                     std::string& texts) {
  for (const char* k : {"type", "parameters", "joint_limits", "effort_limits"})
    if (r.has(k))
      r.fail(k, "not with robot.file: a robot given by a file takes its parameters and limits from that file");
  r.check_keys({"file", "base", "tip", "drives"});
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
      value("coulomb", o.coulomb);
      if (d.has("armature_only")) o.armature_only = d.boolean_or("armature_only", true);
      f.drives.push_back(o);
    }
    apply_drive_overrides(f.chain, f.drives, file_source);  // values checked above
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
  p.plant_payload = read_payload(root, "plant", p.robot.file ? 0.0 : p.plant_payload);
  p.controller_model_payload = read_payload(root, "controller_model", p.controller_model_payload);
  if (root.has("trajectory")) read_trajectory(root.child("trajectory"), p.trajectory);
  if (root.has("clik")) read_clik(root.child("clik"), p.clik);
  if (root.has("controller")) read_controller(root.child("controller"), p.controller);
  if (root.has("simulation")) read_simulation(root.child("simulation"), p.simulation);
  if (root.has("cost")) read_cost(root.child("cost"), p.cost);
  if (root.has("identification"))
    read_identification(root.child("identification"), p.identification);
  if (root.has("tuning")) read_tuning(root.child("tuning"), p.tuning);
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
    p.controller.model = relative_to(source, p.controller.model);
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
    << "': commands other than `model` do not yet take a robot file (issue 13 carries the "
       "pipeline onto any chain); `robotune model --problem "
    << problem.source << " --q ...` evaluates it";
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
