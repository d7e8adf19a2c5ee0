#pragma once
//! The excitation of a generated identification log (identification.excitation).

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! kSeed: the seed problem's own path (spec §8); kFourier: Fourier-series joint trajectories
//! (identification/fourier_series.hpp).
enum class ExcitationKind { kSeed, kFourier };

template <>
struct ChoiceNames<ExcitationKind> {
  static constexpr std::array<ChoiceName<ExcitationKind>, 2> kNames{
      {{ExcitationKind::kSeed, "seed"}, {ExcitationKind::kFourier, "fourier"}}};
};

}  // namespace robotune
