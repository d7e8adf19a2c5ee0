#pragma once
// robotune model --robot FILE: the model of any serial chain read from a URDF or a DH file.

#include <string>

#include <CLI/CLI.hpp>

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

}  // namespace robotune::cli
