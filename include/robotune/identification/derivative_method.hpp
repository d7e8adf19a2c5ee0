#pragma once
//! How q̇ and q̈ are estimated from a recorded log's positions (identification.derivatives).

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! kFilter: zero-phase low-pass, then central differences; kSavitzkyGolay: the least-squares
//! polynomial of degree 4 over a window (identification/joint_log.hpp).
enum class DerivativeMethod { kFilter, kSavitzkyGolay };

template <>
struct ChoiceNames<DerivativeMethod> {
  static constexpr std::array<ChoiceName<DerivativeMethod>, 2> kNames{
      {{DerivativeMethod::kFilter, "filter"}, {DerivativeMethod::kSavitzkyGolay, "savitzky_golay"}}};
};

}  // namespace robotune
