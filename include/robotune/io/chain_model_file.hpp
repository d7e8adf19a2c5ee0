#pragma once
//! Model files of a robot given as a file (issue 13 item 5): the controller model of a chain
//! as `robotune identify` writes it, so that `--model FILE` and `controller.model: FILE` run a
//! controller on an identified chain. The chain's kinematics, drives and mount come from the
//! problem's robot file; the model file holds its joints (checked against the problem's, by
//! name) and every standard parameter π in the order of SerialChain::parameters:
//!
//!   robot: serial_chain
//!   robot_file: ../robots/ur5.yaml     # the file it was identified on (a record)
//!   joints: [shoulder_pan_joint, …]
//!   kinematics:                        # per joint, checked against the problem's robot
//!     - {type: revolute, axis: [0, 0, 1], xyz: [0, 0, 0.089], quaternion: [1, 0, 0, 0]}
//!   coulomb_width: [0.001, …]          # per joint, checked against the problem's robot
//!   parameters: {m1: …, mx1: …, …, Izz6: …, Im1: …, Fv1: …, Fc+1: …, Fc-1: …, …}
//!   base_parameters:                   # β̂ = F π̂ as identified (a record; not read back)
//!     - {name: "…", estimate: …, std_dev: …}
//!
//! The kinematics are each joint's type, axis and origin (xyz and the unit quaternion
//! w, x, y, z of its rotation, in the previous frame): π holds each link's parameters in its
//! own frame, so it is a model of the chain with these kinematics only. The first joint's
//! origin is not compared (it carries the base's mount, robot.mount).
//!
//! coulomb_width is each joint's width w of the Coulomb sign tanh(q̇/w) that F_c+ and F_c−
//! were identified with (FrictionDescription::coulomb_width; robot.drives.<joint>.
//! coulomb_width). The width is the robot's, as the gear ratio is: a file whose joint has
//! F_c+ or F_c− ≠ 0 and another width than the problem's robot is an error naming both
//! (the same coefficients under another width are another friction). A file without the
//! key (written before widths were recorded) has the default kCoulombWidth on every joint.
//!
//! π of an identified model need not be a physical body per link (the base parameters are
//! what the data determine); its inertia matrix must be positive definite, which the loader
//! of the chain checks (pipeline).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/model/chain_description.hpp"

namespace robotune {

struct ChainModelFile {
  struct Joint {
    std::string type;  //!< "revolute", "continuous" or "prismatic"
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), xyz = Eigen::Vector3d::Zero();
    Eigen::Vector4d quaternion = Eigen::Vector4d(1, 0, 0, 0);  //!< w, x, y, z
    double coulomb_width = kCoulombWidth;  //!< w of tanh(q̇/w) [rad/s or m/s]
  };
  std::string path;                          //!< as given
  std::string robot_file;                    //!< the robot file it was identified on
  std::vector<std::string> joints;           //!< joint names, base to tip
  std::vector<Joint> kinematics;             //!< per joint, base to tip
  std::vector<std::string> parameter_names;  //!< π's names (SerialChain::parameter_names)
  Eigen::VectorXd parameters;                //!< π
  struct Base {
    std::string name;
    double estimate = 0.0, std_dev = 0.0;
  };
  std::vector<Base> base_parameters;  //!< written for the reader; not needed to load
};

//! The joints, kinematics, Coulomb widths and parameter names of `chain` (what a model file of it holds and
//! is checked against).
ChainModelFile chain_model_of(const ChainDescription& chain, const std::vector<std::string>& parameter_names);

//! Loads a chain model file for the chain `expected` describes (its joints, kinematics and
//! parameter_names; chain_model_of). Errors name the file, line and key: another robot's file
//! (a SCARA model file, other joint names, other kinematics), a missing, unknown or
//! non-finite parameter, a Coulomb width that is not > 0 or, on a joint with Coulomb
//! friction, not the expected one.
ChainModelFile load_chain_model_file(const std::string& path, const ChainModelFile& expected);

//! The same from the file's text; `path` names it in errors (the fuzz target's entry).
ChainModelFile parse_chain_model(const std::string& text, const std::string& path, const ChainModelFile& expected);

//! Writes `model` atomically (path, with `comment` as a header line when not empty).
void write_chain_model_file(const std::string& path, const ChainModelFile& model, const std::string& comment);

}  // namespace robotune
