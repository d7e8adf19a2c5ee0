// robotune model --robot FILE [--base LINK] [--tip LINK] --q … [--qd …] [--qdd …] [--payload KG]

#include "cmd_model_robot.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include <Eigen/Geometry>

#include "common.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/error.hpp"
#include "robotune/clik/numerical_ik.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/trajectory/rotation.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"

namespace robotune::cli {
namespace {

using Chain = SerialChain<double, Eigen::Dynamic>;

//! "V1,V2,…" given to `option` → its finite numbers (an Error naming the item otherwise).
std::vector<double> parse_numbers(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v = 0.0;
    if (!parse_number(item, v) || !std::isfinite(v))
      throw Error(option + " " + text + ": '" + item + "' is not a finite number");
    values.push_back(v);
  }
  return values;
}

//! "V1,V2,…" given to `option` → exactly `n` finite numbers, one per joint.
Eigen::VectorXd parse_joint_vector(const std::string& option, const std::string& text, int n) {
  const std::vector<double> values = parse_numbers(option, text);
  if (static_cast<int>(values.size()) != n)
    throw Error(option + " " + text + ": " + std::to_string(values.size()) +
                " values given, the robot has " + std::to_string(n) + " joints (expected " +
                std::to_string(n) + " comma-separated numbers)");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

ChainDescription load_robot(const RobotModelOptions& o) {
  if (is_urdf_path(o.robot)) return load_urdf(o.robot, {o.base, o.tip});
  if (!o.base.empty() || !o.tip.empty())
    throw Error(o.robot + ": --base and --tip select links of a URDF; a DH file is one chain");
  return load_dh_file(o.robot);
}

void add_robot_model_options(CLI::App* sub, RobotModelOptions& o) {
  CLI::Option* robot = sub->add_option(
      "--robot", o.robot,
      "evaluate the serial chain of a robot file (URDF, or a DH table in YAML)\n"
      "instead of the problem's robot; prints pose, J, Jdot_qd, B, C, g, F, n, tau");
  for (const char* other : {"--model", "--problem"})
    if (CLI::Option* opt = sub->get_option_no_throw(other)) robot->excludes(opt);
  sub->add_option("--base", o.base, "with --robot FILE.urdf: the chain's base link (default: the root)");
  sub->add_option("--tip", o.tip, "with --robot FILE.urdf: the chain's tip link (default: the only leaf)");
  sub->add_flag("--rigid-body", o.rigid_body,
                "for a robot file: leave out motors and friction (the rigid-body model that\n"
                "KDL and DART compute); the problem's or file's drives are ignored");
}

void run_model_robot(const RobotModelOptions& o, const std::string& q_text, const std::string& qd_text,
                     const std::string& qdd_text, double payload) {
  ChainDescription d = load_robot(o);
  if (o.rigid_body) strip_motors_and_friction(d);
  print_chain_model(d, o.robot, q_text, qd_text, qdd_text, payload);
}

void print_chain_model(const ChainDescription& d, const std::string& robot, const std::string& q_text,
                       const std::string& qd_text, const std::string& qdd_text, double payload) {
  for (const std::string& w : d.warnings) std::cerr << "robotune model: warning: " << w << std::endl;
  Chain chain(d);
  if (payload > 0.0) chain = chain.with_payload(payload, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  const int n = chain.dof();
  const Eigen::VectorXd q = parse_joint_vector("--q", q_text, n);
  const Eigen::VectorXd qd = qd_text.empty() ? Eigen::VectorXd::Zero(n) : parse_joint_vector("--qd", qd_text, n);
  const Eigen::VectorXd qdd = qdd_text.empty() ? Eigen::VectorXd::Zero(n) : parse_joint_vector("--qdd", qdd_text, n);

  const auto pose = chain.tool_pose(q);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = pose.rotation;
  T.topRightCorner<3, 1>() = pose.position;
  nlohmann::json j;
  j["robot"] = robot;
  j["base"] = d.base_link;
  j["tip"] = d.tip_link;
  j["joints"] = chain.joint_names();
  j["payload"] = payload > 0.0 ? payload : 0.0;
  j["q"] = vector_json(q);
  j["qd"] = vector_json(qd);
  j["qdd"] = vector_json(qdd);
  j["pose"] = matrix_to_json(T);
  j["J"] = matrix_to_json(chain.geometric_jacobian(q));
  j["Jdot_qd"] = vector_json(chain.jacobian_derivative_times_qd(q, qd));
  j["B"] = matrix_to_json(chain.inertia_matrix(q));
  j["C"] = matrix_to_json(chain.coriolis_matrix(q, qd));
  j["g"] = vector_json(chain.gravity_torque(q));
  j["F"] = matrix_to_json(chain.friction_matrix());
  j["n"] = vector_json(chain.nonlinear_terms(q, qd));
  j["tau"] = vector_json(chain.inverse_dynamics(q, qd, qdd));
  j["warnings"] = d.warnings;
  print_json(j);
}

//! `option`'s value as exactly `n` finite numbers written as `form` (e.g. "X,Y,Z").
Eigen::VectorXd parse_target(const std::string& option, const std::string& text, int n, const char* form) {
  const std::vector<double> values = parse_numbers(option, text);
  if (static_cast<int>(values.size()) != n)
    throw Error(option + " " + text + ": " + std::to_string(values.size()) + " values given; expected " + form);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

int run_chain_ik(const ChainDescription& d, const std::string& robot, const std::string& pose, const std::string& x,
                 const std::string& position, const std::string& q_start, const Eigen::VectorXd& default_start) {
  for (const std::string& w : d.warnings) std::cerr << "robotune ik: warning: " << w << std::endl;
  if (int(!pose.empty()) + int(!x.empty()) + int(!position.empty()) != 1)
    throw Error("ik: give exactly one target: --pose X,Y,Z,QW,QX,QY,QZ, --x X,Y,Z,PHI or --position X,Y,Z");
  const Chain chain(d);
  const int n = chain.dof();
  IkTarget target;
  IkSettings settings;
  std::string option, text;
  Eigen::VectorXd given;  // the target's numbers as written
  if (!pose.empty()) {
    option = "--pose", text = pose;
    settings.task = TaskKind::kPose;
    const Eigen::VectorXd v = given = parse_target("--pose", pose, 7, "X,Y,Z,QW,QX,QY,QZ");
    const Eigen::Quaterniond u(v(3), v(4), v(5), v(6));
    // The tolerance of a problem file's waypoint quaternion (load_problem.cpp).
    if (std::abs(u.norm() - 1.0) > 1e-6)
      throw Error("--pose " + pose + ": the quaternion QW,QX,QY,QZ has norm " + std::to_string(u.norm()) +
                  "; a rotation's is 1 (within 1e-6)");
    target.position = v.head<3>();
    target.rotation = u.normalized().toRotationMatrix();
  } else if (!x.empty()) {
    option = "--x", text = x;
    settings.task = TaskKind::kPositionYaw;
    const Eigen::VectorXd v = given = parse_target("--x", x, 4, "X,Y,Z,PHI");
    target.position = v.head<3>();
    target.yaw = v(3);
  } else {
    option = "--position", text = position;
    settings.task = TaskKind::kPosition;
    target.position = given = parse_target("--position", position, 3, "X,Y,Z");
  }
  if (n < task_rows(settings.task))
    throw Error("ik: " + option + ": the " + task_kind_name(settings.task) + " task has " + std::to_string(task_rows(settings.task)) +
                " rows; " + robot + " has " + std::to_string(n) + " joints");
  const auto& lim = chain.joint_limits();
  Eigen::VectorXd start(n);
  if (!q_start.empty()) {
    start = parse_joint_vector("--q-start", q_start, n);
    for (int i = 0; i < n; ++i)
      if (lim.margin(i, start(i)) < 0.0) {
        std::ostringstream m;
        m << "--q-start " << q_start << ": q" << i + 1 << " = " << start(i) << " is outside joint " << i + 1
          << "'s limits [" << lim.lower[i] << ", " << lim.upper[i] << "] of " << robot;
        throw Error(m.str());
      }
  } else if (default_start.size() == n) {
    start = default_start;
  } else {
    for (int i = 0; i < n; ++i)
      start(i) = std::isfinite(lim.lower[i]) && std::isfinite(lim.upper[i]) ? 0.5 * (lim.lower[i] + lim.upper[i]) : 0.0;
  }
  const IkSolution<Eigen::Dynamic> s = solve_inverse_kinematics_with_restarts(chain, target, start, settings);
  if (!s.converged) {
    std::cerr << "robotune ik: " << option << " " << text << " is not reached by " << robot
              << " within its joint limits from the start and 32 seeded restarts: " << s.message << std::endl;
    return kExitUsage;
  }
  Eigen::VectorXd margins(n);
  for (int i = 0; i < n; ++i) margins(i) = lim.margin(i, s.q(i));
  nlohmann::json j;
  j["robot"] = robot;
  j["task"] = task_kind_name(settings.task);
  j["target"] = vector_json(given);
  j["q_start"] = vector_json(start);
  j["solutions"] = nlohmann::json::array({vector_json(s.q)});
  j["position_error"] = s.position_error;
  // For the pose task the angle of R_dᵀR [rad] (the solver's own measure is |e_O| ≈ half of it).
  const Eigen::Matrix3d R = chain.tool_pose(s.q).rotation;
  j["orientation_error"] = settings.task == TaskKind::kPose
                               ? Eigen::AngleAxisd(target.rotation.transpose() * R).angle()
                               : s.orientation_error;
  j["iterations"] = s.iterations;
  j["joint_limit_margins"] = vector_json(margins);
  j["joints"] = chain.joint_names();
  print_json(j);
  return kExitOk;
}

}  // namespace robotune::cli
