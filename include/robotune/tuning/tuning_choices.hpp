#pragma once
//! The closed sets of a tuning problem: how the scenarios' costs combine, how the effort
//! limits enter, and how the cost's gradient is computed.

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

//! The mean of the scenarios' costs, or the worst of them.
enum class ScenarioAggregate { kMean, kWorst };

template <>
struct ChoiceNames<ScenarioAggregate> {
  static constexpr std::array<ChoiceName<ScenarioAggregate>, 2> kNames{
      {{ScenarioAggregate::kMean, "mean"}, {ScenarioAggregate::kWorst, "worst"}}};
};

//! The peak-command limit as a penalty on the cost, or as the optimizer's inequality
//! constraint (peak |u| ≤ τmax).
enum class TuningConstraint { kPenalty, kInequality };

template <>
struct ChoiceNames<TuningConstraint> {
  static constexpr std::array<ChoiceName<TuningConstraint>, 2> kNames{
      {{TuningConstraint::kPenalty, "penalty"}, {TuningConstraint::kInequality, "inequality"}}};
};

//! The exact gradient (ceres::Jet through the closed loops) or central differences.
enum class GradientMethod { kExact, kFiniteDifference };

template <>
struct ChoiceNames<GradientMethod> {
  static constexpr std::array<ChoiceName<GradientMethod>, 2> kNames{
      {{GradientMethod::kExact, "exact"}, {GradientMethod::kFiniteDifference, "finite-difference"}}};
};

}  // namespace robotune
