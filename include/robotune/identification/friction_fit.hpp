#pragma once
//! Which friction a chain's identification fits (identification.friction, identify --friction).

#include <array>

#include <Eigen/Core>

#include "robotune/choice.hpp"
#include "robotune/model/base_parameters.hpp"

namespace robotune {

//! kModel: the chain's own friction parameters, viscous F_v and the Coulomb F_c+ (q̇ > 0) and
//! F_c− (q̇ < 0); kViscous: F_v only (the Coulomb parameters held at 0); kCoulomb: F_v, one
//! symmetric Coulomb coefficient per joint (F_c+ = F_c−) and a constant torque offset per
//! joint, τ = Y_b β + o (Gaz et al. 2019's friction model without its sigmoid's shift);
//! kOffset: kModel's F_v, F_c+ and F_c− and a constant torque offset per joint. The offset
//! and F_c+ − F_c− are told apart only where |q̇| is within the Coulomb sign's width w
//! (FrictionDescription::coulomb_width), so kOffset needs joints with a width that the
//! excitation crosses often (a published sigmoid's 2/φ2, not the sharp default).
enum class FrictionFit { kModel, kViscous, kCoulomb, kOffset };

template <>
struct ChoiceNames<FrictionFit> {
  static constexpr std::array<ChoiceName<FrictionFit>, 4> kNames{{{FrictionFit::kModel, "model"},
                                                                  {FrictionFit::kViscous, "viscous"},
                                                                  {FrictionFit::kCoulomb, "coulomb"},
                                                                  {FrictionFit::kOffset, "offset"}}};
};

//! The fit's unknowns for a friction choice: β = T θ over the base parameters (kModel: T = 1;
//! kViscous: the Coulomb base parameters Fc+ᵢ, Fc−ᵢ left out, so 0; kCoulomb: each joint's
//! two made one, a symmetric Coulomb coefficient; kOffset: T = 1), and whether N offsets follow (the
//! identification's and the excitation design's columns). An Error when a Coulomb parameter
//! is not a base parameter by itself.
struct FrictionColumns {
  Eigen::MatrixXd T;
  bool offsets = false;
};
FrictionColumns friction_columns(const BaseParameterSet& base, int joints, FrictionFit friction);

}  // namespace robotune
