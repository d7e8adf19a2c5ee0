#include "robotune/types.hpp"
#include "robotune/identification/excitation.hpp"

#include "robotune/identification/fourier_series.hpp"

#include <cmath>
#include <random>

#include "robotune/error.hpp"

namespace robotune {

FourierExcitation::FourierExcitation(double period, Vector<double, 4> centre,
                                     std::vector<Vector<double, 4>> a,
                                     std::vector<Vector<double, 4>> b)
    : period_(period), centre_(centre), a_(std::move(a)), b_(std::move(b)) {
  if (!(period > 0.0)) throw Error("Fourier excitation: the period must be > 0");
  if (a_.size() != b_.size() || a_.empty())
    throw Error("Fourier excitation: one sine and one cosine coefficient per harmonic");
}

PathSample<4> FourierExcitation::evaluate(double t) const {
  return fourier_series_sample<4>(period_, centre_, a_, b_, t);
}

FourierExcitation design_fourier_excitation(const ScaraModel<double>& model, double period,
                                            int harmonics, unsigned seed, double range_fraction,
                                            double effort_fraction) {
  if (harmonics < 1) throw Error("Fourier excitation: at least one harmonic is required");
  const auto& lim = model.joint_limits();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector<double, 4> centre, half;
  for (int i = 0; i < 4; ++i) {
    const double lo = std::isfinite(lim.lower[i]) ? lim.lower[i] : -1.0;
    const double hi = std::isfinite(lim.upper[i]) ? lim.upper[i] : 1.0;
    centre(i) = 0.5 * (lo + hi);
    half(i) = 0.5 * (hi - lo) * range_fraction;
  }
  std::vector<Vector<double, 4>> a(harmonics), b(harmonics);
  for (int l = 0; l < harmonics; ++l)
    for (int i = 0; i < 4; ++i) {
      a[l](i) = u(rng) / (l + 1);
      b[l](i) = u(rng) / (l + 1);
    }
  // Scale each joint to its share of the range, then shrink joints whose torque is high.
  const int samples = 400;
  auto scale_joint = [&](int i, double f) {
    for (int l = 0; l < harmonics; ++l) {
      a[l](i) *= f;
      b[l](i) *= f;
    }
  };
  {
    const FourierExcitation unit(period, centre, a, b);
    Vector<double, 4> peak = Vector<double, 4>::Zero();
    for (int k = 0; k < samples; ++k)
      peak = peak.cwiseMax((unit.evaluate(period * k / samples).position - centre).cwiseAbs());
    for (int i = 0; i < 4; ++i) scale_joint(i, half(i) / peak(i));
  }
  for (int iter = 0; iter < 30; ++iter) {
    const FourierExcitation ex(period, centre, a, b);
    Vector<double, 4> ratio = Vector<double, 4>::Zero();
    for (int k = 0; k < samples; ++k) {
      const PathSample<4> s = ex.evaluate(period * k / samples);
      const Vector<double, 4> tau = model.inverse_dynamics(s.position, s.velocity, s.acceleration);
      for (int i = 0; i < 4; ++i)
        if (std::isfinite(lim.effort[i]))
          ratio(i) = std::max(ratio(i), std::abs(tau(i)) / lim.effort[i]);
    }
    if (ratio.maxCoeff() <= effort_fraction) break;
    for (int i = 0; i < 4; ++i)
      if (ratio(i) > effort_fraction) scale_joint(i, 0.9 * effort_fraction / ratio(i) + 0.05);
  }
  return FourierExcitation(period, centre, a, b);
}

}  // namespace robotune
