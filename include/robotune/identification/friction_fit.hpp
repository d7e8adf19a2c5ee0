#pragma once
//! Which friction a chain's identification fits (identification.friction, identify --friction).

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! kModel: the chain's own friction parameters, viscous F_v and the Coulomb F_c+ (q̇ > 0) and
//! F_c− (q̇ < 0); kViscous: F_v only (the Coulomb parameters held at 0); kCoulomb: F_v, one
//! symmetric Coulomb coefficient per joint (F_c+ = F_c−) and a constant torque offset per
//! joint, τ = Y_b β + o (Gaz et al. 2019's friction model without its sigmoid's shift).
enum class FrictionFit { kModel, kViscous, kCoulomb };

template <>
struct ChoiceNames<FrictionFit> {
  static constexpr std::array<ChoiceName<FrictionFit>, 3> kNames{
      {{FrictionFit::kModel, "model"}, {FrictionFit::kViscous, "viscous"}, {FrictionFit::kCoulomb, "coulomb"}}};
};

}  // namespace robotune
