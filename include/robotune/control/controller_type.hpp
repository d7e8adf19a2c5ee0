#pragma once
//! The controllers of spec §7, as problem files (controller.type, tuning.controller), gains
//! files and the options name them.

#include <array>
#include <string>

#include "robotune/choice.hpp"

namespace robotune {

enum class ControllerType { kPdGravity, kInverseDynamics, kRobust };

template <>
struct ChoiceNames<ControllerType> {
  static constexpr std::array<ChoiceName<ControllerType>, 3> kNames{{{ControllerType::kPdGravity, "pd-gravity"},
                                                                     {ControllerType::kInverseDynamics, "inverse-dynamics"},
                                                                     {ControllerType::kRobust, "robust"}}};
};

//! "pd-gravity", "inverse-dynamics" or "robust"; an Error naming the choices otherwise.
inline ControllerType parse_controller_type(const std::string& name) {
  return parse_choice<ControllerType>(name, "controller");
}
inline const char* controller_type_name(ControllerType type) { return choice_name(type); }

}  // namespace robotune
