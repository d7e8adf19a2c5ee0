#pragma once
// robotune model --robot FILE: the model of any serial chain read from a URDF or a DH file.

#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "robotune/model/chain_description.hpp"

namespace robotune::cli {

struct RobotModelOptions {
  std::string robot, base, tip;  //!< --robot FILE, --base LINK, --tip LINK
  bool rigid_body = false;       //!< --rigid-body: motors and friction left out
};

//! Adds --robot, --base, --tip and --rigid-body to the `model` subcommand.
void add_robot_model_options(CLI::App* sub, RobotModelOptions& o);

//! Evaluates the chain of `o.robot` at (q, q̇, q̈) given as comma-separated lists (q̇, q̈
//! empty: zero) with a point payload of `payload` kg on the tool frame (< 0: none), and
//! prints one JSON object: pose (4×4), J (6×N), Jdot_qd, B, C, g, F, n, tau.
void run_model_robot(const RobotModelOptions& o, const std::string& q, const std::string& qd,
                     const std::string& qdd, double payload);

//! The same for a chain already loaded (a problem file's `robot.file` with its drives);
//! `robot` is what the JSON's "robot" key names.
void print_chain_model(const ChainDescription& d, const std::string& robot, const std::string& q,
                       const std::string& qd, const std::string& qdd, double payload);

//! robotune ik on a serial chain: the numerical IK (with seeded random restarts) of one target,
//! given as `pose` X,Y,Z,QW,QX,QY,QZ (pose task), `x` X,Y,Z,PHI (position and yaw about the base
//! z axis) or `position` X,Y,Z (exactly one non-empty), from `q_start` (comma-separated; empty:
//! `default_start`, or the middle of each joint's range when that is empty too). Prints a JSON
//! object and returns 0, or prints why the target is unreachable and returns 2.
int run_chain_ik(const ChainDescription& d, const std::string& robot, const std::string& pose, const std::string& x,
                 const std::string& position, const std::string& q_start, const Eigen::VectorXd& default_start);

//! The chain of --robot FILE [--base] [--tip].
ChainDescription load_robot(const RobotModelOptions& o);

}  // namespace robotune::cli
