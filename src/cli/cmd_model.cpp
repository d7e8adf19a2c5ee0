// robotune model / robotune ik: evaluate the robot model and its inverse kinematics.

#include <iostream>
#include <memory>

#include "cmd_model_robot.hpp"
#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune::cli {
namespace {

struct ModelOptions {
  std::string q, qd, qdd, problem, model;
  double payload = -1.0;
  RobotModelOptions robot;  // --robot FILE: any serial chain (cmd_model_robot.cpp)
};

void run_model(const ModelOptions& o) {
  if (!o.robot.robot.empty()) return run_model_robot(o.robot, o.q, o.qd, o.qdd, o.payload);
  // Not load_problem_option: `model` is the one command that takes a problem whose robot is
  // a file (robot.file, with its drives); it prints the chain's keys, as --robot does.
  const Problem problem = o.problem.empty() ? seed_problem() : load_problem(o.problem);
  if (o.payload < -0.0 && o.payload != -1.0) throw Error("--payload must be >= 0");
  if (problem.robot.file) {
    if (!o.model.empty())
      throw Error("--model " + o.model + ": `model` evaluates a robot file's own parameters (" +
                  problem.robot.file->path + ", the robot of " + problem.source +
                  "); an identified model of it runs in `simulate --model` and controller.model");
    const double payload = o.payload >= 0.0 ? o.payload : problem.plant_payload;
    ChainDescription chain = problem.robot.file->chain;
    if (o.robot.rigid_body) strip_motors_and_friction(chain);
    return print_chain_model(chain, problem.robot.file->path, o.q, o.qd, o.qdd, payload);
  }
  if (o.robot.rigid_body)
    throw Error("--rigid-body applies to a robot file (--robot, or a problem with robot.file); the SCARA of " +
                problem.source + " is its closed-form model");
  const double payload = o.payload >= 0.0 ? o.payload : problem.plant_payload;
  if (!o.model.empty() && o.payload >= 0.0)
    throw Error("--payload and --model exclude each other (a model file has its own payload)");
  const ScaraModel<double> model =
      o.model.empty() ? ScaraModel<double>::from_physical(problem.robot.scara, payload,
                                                           problem.robot.limits)
                      : load_model_file(o.model, problem.robot.limits);
  const Vec4 q = parse_vec4("--q", o.q, false);
  const Vec4 qd = o.qd.empty() ? Vec4::Zero() : parse_vec4("--qd", o.qd, false);
  const Vec4 qdd = o.qdd.empty() ? Vec4::Zero() : parse_vec4("--qdd", o.qdd, false);
  nlohmann::json j;
  j["robot"] = problem.robot.type;
  if (o.model.empty()) j["payload"] = payload;
  else j["model"] = o.model;
  j["q"] = to_json(q);
  j["qd"] = to_json(qd);
  j["qdd"] = to_json(qdd);
  j["x"] = to_json(model.forward_kinematics(q));
  j["J"] = matrix_to_json(model.analytic_jacobian(q));
  j["Jdot"] = matrix_to_json(model.jacobian_derivative(q, qd));
  j["B"] = matrix_to_json(model.inertia_matrix(q));
  j["C"] = matrix_to_json(model.coriolis_matrix(q, qd));
  j["g"] = to_json(model.gravity_torque(q));
  j["F"] = matrix_to_json(model.friction_matrix());
  j["n"] = to_json(model.nonlinear_terms(q, qd));
  j["tau"] = to_json(model.inverse_dynamics(q, qd, qdd));
  print_json(j);
}

struct IkOptions {
  std::string x, pose, position, q_start, problem;
  RobotModelOptions robot;  // --robot FILE: any serial chain
};

int run_ik(const IkOptions& o) {
  if (!o.robot.robot.empty())
    return run_chain_ik(load_robot(o.robot), o.robot.robot, o.pose, o.x, o.position, o.q_start, Eigen::VectorXd());
  const Problem problem = load_problem_option(o.problem, true);
  if (!o.robot.base.empty() || !o.robot.tip.empty())
    throw Error("ik: --base and --tip select the links of --robot FILE.urdf; a problem's robot file names them itself");
  if (problem.robot.file)
    return run_chain_ik(problem.robot.file->chain, problem.robot.file->path, o.pose, o.x, o.position, o.q_start,
                        problem.chain.q_start);
  if (!o.pose.empty() || !o.position.empty() || !o.q_start.empty())
    throw Error("ik: --pose, --position and --q-start are for a serial chain (--robot FILE, or a problem "
                "with robot.file); the SCARA of " + problem.source + " has a closed form: give --x X,Y,Z,PHI");
  if (o.x.empty()) throw Error("ik: --x X,Y,Z,PHI is required for the SCARA");
  const ScaraModel<double> model = nominal_model(problem);
  const Vec4 x = parse_vec4("--x", o.x, false);
  const IkResult ik = inverse_kinematics(model, x);
  if (!ik.ok()) {
    std::cerr << "robotune ik: target x = [" << x.transpose()
              << "] is unreachable: " << ik.message << std::endl;
    return kExitUsage;
  }
  nlohmann::json j;
  j["x"] = to_json(x);
  j["solutions"] = nlohmann::json::array();
  for (int i = 0; i < ik.count; ++i) j["solutions"].push_back(to_json(ik.solutions[i]));
  print_json(j);
  return kExitOk;
}

}  // namespace

void register_model(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* sub = app.add_subcommand(
      "model",
      "Evaluate the robot model at one state and print one JSON object with x, J, Jdot, B,\n"
      "C, g, F, n and tau (vectors as arrays, matrices as arrays of rows).");
  sub->add_option("--q", o->q, "joint positions Q1,Q2,Q3,Q4 [rad, rad, m, rad]")->required();
  sub->add_option("--qd", o->qd, "joint velocities [rad/s, m/s] (default 0)");
  sub->add_option("--qdd", o->qdd, "joint accelerations [rad/s^2, m/s^2] (default 0)");
  sub->add_option("--payload", o->payload,
                  "payload at the end effector [kg] (default: the problem's plant payload)")
      ->check(finite_number(0.0));
  sub->add_option("--model", o->model,
                  "evaluate a model file (identified.yaml) instead of the problem's robot");
  sub->add_option("--problem", o->problem,
                  "problem file (default: the embedded seed); when its robot section is\n"
                  "`file: ROBOT` (a URDF or DH table, with drives), prints that chain's keys as --robot does");
  add_robot_model_options(sub, o->robot);
  sub->callback([o] { run_model(*o); });
}

void register_ik(CLI::App& app) {
  auto o = std::make_shared<IkOptions>();
  CLI::App* sub = app.add_subcommand(
      "ik",
      "Inverse kinematics: for the SCARA its closed form (every joint solution inside the\n"
      "joint limits); for a serial chain (--robot FILE, or a problem with robot.file) the\n"
      "numerical IK from --q-start, with seeded restarts. Prints JSON with the solutions, or\n"
      "an error (exit 2) that says why the target is not reached.");
  sub->add_option("--x", o->x, "target X,Y,Z,PHI [m, m, m, rad] (a chain: the position + yaw task)");
  sub->add_option("--pose", o->pose,
                  "a chain's target pose X,Y,Z,QW,QX,QY,QZ: position [m] and unit quaternion (w first)");
  sub->add_option("--position", o->position, "a chain's target position X,Y,Z [m] (the position task)");
  sub->add_option("--q-start", o->q_start,
                  "a chain's IK start Q1,..,Qn (default: the problem's trajectory.q_start, else the\n"
                  "middle of each joint's range)");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  CLI::Option* robot = sub->add_option("--robot", o->robot.robot, "a robot file (URDF or DH table) instead of a problem");
  robot->excludes(sub->get_option("--problem"));
  sub->add_option("--base", o->robot.base, "with --robot FILE.urdf: the chain's base link (default: the root)");
  sub->add_option("--tip", o->robot.tip, "with --robot FILE.urdf: the chain's tip link (default: the only leaf)");
  sub->callback([o] {
    const int rc = run_ik(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
