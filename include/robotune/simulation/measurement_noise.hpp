#pragma once
//! Seeded Gaussian measurement noise on q and q̇ of a simulated closed loop.

#include <random>

#include "robotune/types.hpp"

namespace robotune {

//! Measurement noise, one draw per grid step.
template <int N>
class MeasurementNoise {
 public:
  MeasurementNoise(const Vector<double, N>& sq, const Vector<double, N>& sqd, unsigned seed)
      : sq_(sq), sqd_(sqd), rng_(seed), active_(sq.any() || sqd.any()) {}
  void draw(Vector<double, N>& nq, Vector<double, N>& nqd) {
    if (!active_) {
      nq.setZero();
      nqd.setZero();
      return;
    }
    for (int i = 0; i < N; ++i) nq(i) = sq_(i) > 0 ? sq_(i) * normal_(rng_) : 0.0;
    for (int i = 0; i < N; ++i) nqd(i) = sqd_(i) > 0 ? sqd_(i) * normal_(rng_) : 0.0;
  }

 private:
  Vector<double, N> sq_, sqd_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool active_;
};

}  // namespace robotune
