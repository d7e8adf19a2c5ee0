#pragma once
//! The integrators of a simulated closed loop, and what leaving the joint limits does.

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! RK4 with a fixed step, or Dormand–Prince 5(4) with an adaptive step (simulation/dopri5.hpp).
enum class Integrator { kRk4, kDopri5 };

template <>
struct ChoiceNames<Integrator> {
  static constexpr std::array<ChoiceName<Integrator>, 2> kNames{
      {{Integrator::kRk4, "rk4"}, {Integrator::kDopri5, "dopri5"}}};
};

//! kStop ends the run with a status at the first excursion; kRecord notes it and goes on.
enum class JointLimitAction { kStop, kRecord };

template <>
struct ChoiceNames<JointLimitAction> {
  static constexpr std::array<ChoiceName<JointLimitAction>, 2> kNames{
      {{JointLimitAction::kStop, "stop"}, {JointLimitAction::kRecord, "record"}}};
};

}  // namespace robotune
