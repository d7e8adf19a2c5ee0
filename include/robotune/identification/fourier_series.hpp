#pragma once
//! A finite Fourier series in joint space and its analytic derivatives (Swevers et al., 1997):
//!
//!   q_i(t) = c_i + Σ_{l=1..H} ( a_il sin(l ω t) + b_il cos(l ω t) ),   ω = 2π / period,
//!
//! the excitation of the SCARA's identification (excitation.hpp) and of a chain's
//! (chain_identification.hpp).

#include <cmath>
#include <vector>

#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/types.hpp"

namespace robotune {

template <int N>
PathSample<N> fourier_series_sample(double period, const Vector<double, N>& centre,
                                    const std::vector<Vector<double, N>>& a,
                                    const std::vector<Vector<double, N>>& b, double t) {
  PathSample<N> s;
  s.position = centre;
  const double w = 2.0 * kPi / period;
  for (std::size_t l = 0; l < a.size(); ++l) {
    const double wl = w * static_cast<double>(l + 1);
    const double sn = std::sin(wl * t), cs = std::cos(wl * t);
    s.position += a[l] * sn + b[l] * cs;
    s.velocity += wl * (a[l] * cs - b[l] * sn);
    s.acceleration -= wl * wl * (a[l] * sn + b[l] * cs);
  }
  return s;
}

}  // namespace robotune
