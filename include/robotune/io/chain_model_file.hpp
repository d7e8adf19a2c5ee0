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
//!   parameters: {m1: …, mx1: …, …, Izz6: …, Im1: …, Fv1: …, Fc+1: …, Fc-1: …, …}
//!   base_parameters:                   # β̂ = F π̂ as identified (a record; not read back)
//!     - {name: "…", estimate: …, std_dev: …}
//!
//! π of an identified model need not be a physical body per link (the base parameters are
//! what the data determine); its inertia matrix must be positive definite, which the loader
//! of the chain checks (pipeline).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace robotune {

struct ChainModelFile {
  std::string path;                          //!< as given
  std::string robot_file;                    //!< the robot file it was identified on
  std::vector<std::string> joints;           //!< joint names, base to tip
  std::vector<std::string> parameter_names;  //!< π's names (SerialChain::parameter_names)
  Eigen::VectorXd parameters;                //!< π
  struct Base {
    std::string name;
    double estimate = 0.0, std_dev = 0.0;
  };
  std::vector<Base> base_parameters;  //!< written for the reader; not needed to load
};

//! Loads a chain model file for a chain with joints `joints` and parameter names
//! `parameter_names`. Errors name the file, line and key: another robot's file (a SCARA
//! model file, other joints), a missing, unknown or non-finite parameter.
ChainModelFile load_chain_model_file(const std::string& path, const std::vector<std::string>& joints,
                                     const std::vector<std::string>& parameter_names);

//! The same from the file's text; `path` names it in errors (the fuzz target's entry).
ChainModelFile parse_chain_model(const std::string& text, const std::string& path,
                                 const std::vector<std::string>& joints,
                                 const std::vector<std::string>& parameter_names);

//! Writes `model` atomically (path, with `comment` as a header line when not empty).
void write_chain_model_file(const std::string& path, const ChainModelFile& model, const std::string& comment);

}  // namespace robotune
