#pragma once
//! The actuators' effort limits applied to a commanded torque.

#include <cmath>

#include "robotune/model/joint_limits.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! τ clamped to ±effort (derivatives vanish where it saturates).
template <typename Scalar, int N>
Vector<Scalar, N> saturate(const Vector<Scalar, N>& tau, const JointLimits<N>& lim) {
  Vector<Scalar, N> out = tau;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(lim.effort[i])) continue;
    if (out(i) > Scalar(lim.effort[i])) out(i) = Scalar(lim.effort[i]);
    if (out(i) < Scalar(-lim.effort[i])) out(i) = Scalar(-lim.effort[i]);
  }
  return out;
}

}  // namespace robotune
