#pragma once
//! URDF → ChainDescription (issue 12, item 3), through urdfdom.
//!
//! The chain runs from `base_link` to `tip_link`; without them, from the root link to the
//! only leaf (an Error lists the leaves when there are several). Revolute, continuous and
//! prismatic joints become chain joints with the file's limits; fixed joints are merged:
//! a fixed child's inertial joins its parent link's (parallel-axis theorem), a fixed joint
//! between two moving joints is folded into the next joint's origin, and the fixed joints
//! after the last moving joint become the tool frame. Fixed subtrees hanging off a chain
//! link are merged into that link (they move with it); moving side branches are left out,
//! with a warning naming them. A joint's `<dynamics damping friction>` fill its viscous and
//! Coulomb friction; motor data come from the problem file (see motor_overrides.hpp).
//!
//! Errors (robotune::Error) name the file, the line of the element (urdfdom gives none, so
//! the loader finds it in the text), the link or joint and what is wrong. Links that are
//! possible as numbers but not as bodies (triangle inequality broken, pseudo-inertia not
//! positive definite, zero mass with a non-zero inertia) load with a warning in
//! ChainDescription::warnings.

#include <string>
#include <vector>

#include "robotune/model/chain_description.hpp"

namespace robotune {

//! Which part of the URDF tree becomes the chain. Empty names: the defaults above.
struct UrdfChainSelection {
  std::string base_link;  //!< empty: the root link
  std::string tip_link;   //!< empty: the only leaf
  //! How messages name where the two names came from (a CLI option, a problem-file key).
  std::string base_option = "--base";
  std::string tip_option = "--tip";
};

//! Reads the URDF file at `path`.
ChainDescription load_urdf(const std::string& path, const UrdfChainSelection& selection = {});

//! Parses URDF text; `source` names it in messages (a file name or "<string>").
ChainDescription parse_urdf(const std::string& xml, const std::string& source,
                            const UrdfChainSelection& selection = {});

//! True when `path` looks like a URDF file (ends in .urdf, or its text has a <robot> root).
bool is_urdf_path(const std::string& path);

}  // namespace robotune
