#pragma once
//! Finite Fourier-series excitation in joint space (Swevers et al., 1997):
//!
//!   q_i(t) = c_i + Σ_{l=1..H} ( a_il sin(l ω t) + b_il cos(l ω t) ),   ω = 2π / period,
//!
//! periodic, with analytic q̇ and q̈. `design_fourier_excitation` draws the coefficients
//! from a seed, centres each joint in its range and scales its amplitude so that the
//! motion stays inside `range_fraction` of the joint range and the inverse-dynamics torque
//! of `model` below `effort_fraction` of the effort limits.

#include <vector>

#include "robotune/model/scara.hpp"
#include "robotune/trajectory/via_point_path.hpp"

namespace robotune {

class FourierExcitation {
 public:
  FourierExcitation() = default;
  FourierExcitation(double period, Vector<double, 4> centre, std::vector<Vector<double, 4>> a,
                    std::vector<Vector<double, 4>> b);

  PathSample<4> evaluate(double t) const;
  std::vector<double> breakpoints() const { return {}; }  // smooth everywhere
  double period() const { return period_; }
  int harmonics() const { return static_cast<int>(a_.size()); }

 private:
  double period_ = 1.0;
  Vector<double, 4> centre_ = Vector<double, 4>::Zero();
  std::vector<Vector<double, 4>> a_, b_;  //!< per harmonic l = 1..H
};

FourierExcitation design_fourier_excitation(const ScaraModel<double>& model, double period,
                                            int harmonics, unsigned seed,
                                            double range_fraction = 0.7,
                                            double effort_fraction = 0.6);

}  // namespace robotune
