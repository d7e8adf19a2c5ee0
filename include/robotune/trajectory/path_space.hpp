#pragma once
//! The space a via-point path is written in (trajectory.space).

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! kOperational: waypoints are tool positions (and orientations, as the task has them);
//! kJoint: waypoints are joint vectors.
enum class PathSpace { kOperational, kJoint };

template <>
struct ChoiceNames<PathSpace> {
  static constexpr std::array<ChoiceName<PathSpace>, 2> kNames{
      {{PathSpace::kOperational, "operational"}, {PathSpace::kJoint, "joint"}}};
};

}  // namespace robotune
