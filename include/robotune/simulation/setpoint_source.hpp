#pragma once
//! Where a closed loop's joint setpoints come from.

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! kClik: the second-order CLIK's joint motion; kIk: exact (SCARA) or numerical (chain)
//! inverse kinematics of the path; kPath: a joint-space path itself (trajectory.space:
//! joint; not a choice in problem files, which name only clik and ik).
enum class SetpointSource { kClik, kIk, kPath };

template <>
struct ChoiceNames<SetpointSource> {
  static constexpr std::array<ChoiceName<SetpointSource>, 3> kNames{
      {{SetpointSource::kClik, "clik"}, {SetpointSource::kIk, "ik"}, {SetpointSource::kPath, "path"}}};
};

}  // namespace robotune
