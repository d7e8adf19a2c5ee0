#pragma once
//! The robust losses of the least-squares identification (Ceres' HuberLoss, CauchyLoss).

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

enum class RobustLoss { kNone, kHuber, kCauchy };

template <>
struct ChoiceNames<RobustLoss> {
  static constexpr std::array<ChoiceName<RobustLoss>, 3> kNames{
      {{RobustLoss::kNone, "none"}, {RobustLoss::kHuber, "huber"}, {RobustLoss::kCauchy, "cauchy"}}};
};

}  // namespace robotune
